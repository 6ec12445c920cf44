// Leak-free evaluation of a residual pipeline over train/test splits, with optional tuning on
// each training part, and the named "leaky" ablation that exists only to show what diffusing
// before the split does.
//
// Leak-free (default): for every split, FittedPipeline::Fit sees the training rows only
// (geometric calibration, ID-DE statistics and virtual samples, learner); the test rows are
// predicted and scored. Tuning, when configured, runs inner k-fold CV inside the training part:
// each inner fold calibrates on its own inner-training rows and diffuses them only.
//
// Leaky ablation ("leaky: true"): geometric calibration on ALL rows, ID-DE statistics and virtual
// samples from ALL rows; each split then trains on its real training rows plus every virtual row
// (those made from its test rows included) and is scored on its real test rows. Every output of
// a leaky run says so.
#ifndef IDCAL_EVALUATION_PROTOCOL_H_
#define IDCAL_EVALUATION_PROTOCOL_H_

#include <ostream>
#include <string>
#include <vector>

#include "idcal/core/error_stats.h"
#include "idcal/core/json_writer.h"
#include "idcal/core/statistics.h"
#include "idcal/data/split.h"
#include "idcal/pipeline/fitted_pipeline.h"
#include "idcal/regression/metrics.h"
#include "idcal/tuning/nlopt_tuner.h"
#include "idcal/tuning/search_space.h"

namespace idcal {

// Tuning on each outer training part (YAML section `tuning`). Keys address the pipeline
// (PipelineConfig): "learner.<parameter>", "diffusion.mu" (one value), "diffusion.samples",
// "diffusion.membership", "calibration.loss", ... — any key of the pipeline's declaration. The
// objective is the inner-CV mean squared error of the residual prediction, averaged over the
// three axes (joint) or per axis.
enum class TuningMethod { kNone, kGrid, kNlopt };
const EnumNames<TuningMethod>& TuningMethodNames();

struct TuningOptions {
  TuningMethod method = TuningMethod::kNone;
  // Joint (default): one setting for all axes, chosen on the mean over axes — three times the
  // data per decision, which matters on 42 samples. Per-axis: each axis picks its own learner
  // setting (learner keys only, grid only).
  bool per_axis = false;
  int inner_folds = 5;
  CvRule cv = CvRule::kRandom;  // how the inner folds are drawn (cv_folds.h)
  // Learners of an experiment to tune (empty = every configured learner).
  std::vector<std::string> learners;
  ValueLists grid;                       // method grid: tuned key -> values
  std::vector<SearchDimension> space;    // method nlopt
  NloptTunerOptions nlopt;               // method nlopt (its seed: the protocol's)
  int num_threads = 1;                   // grid points scored concurrently (not a config key)

  // The config keys of the `tuning` section.
  void DeclareFields(FieldVisitor* v);
  // The grid as a ParamGrid (its values as typed scalars); throws InputError on a non-scalar.
  ParamGrid Grid() const;
  SearchSpace Space() const { return SearchSpace(space); }
};

struct TunedPipeline {
  PipelineConfig config;   // with the best setting applied
  TuningSummary summary;   // joint tuning log (per-axis: the joint log of the same grid)
  std::vector<ParamMap> axis_best;  // per-axis choices (per_axis only)
};

// Tunes on `train` only (inner CV). Throws InputError on an invalid tuning configuration.
TunedPipeline TunePipeline(const PipelineConfig& config, const TuningOptions& tuning,
                           const PoseDataset& train, uint64_t seed);

struct ProtocolOptions {
  bool leaky = false;
  // Geometric stages already fitted on each split's training rows (FitSplitGeometries), reused
  // instead of calibrating again; must match `splits` and the configuration's geometry keys.
  const std::vector<GeometricFit>* geometries = nullptr;
  // Leaky ablation: the geometric stages already fitted on each split's training and test rows
  // (FitLeakyGeometries, the same for every learner of a model), reused instead of fitting them
  // again for each learner; null = fitted here.
  const std::vector<GeometricFit>* leaky_geometries = nullptr;
  TuningOptions tuning;
  int num_threads = 0;             // splits evaluated concurrently (0 = all cores)
  std::ostream* progress = nullptr;
  uint64_t seed = 0;               // inner-CV fold seeds derive from it and the split index
};

struct SplitOutcome {
  int index = 0;
  std::vector<long long> test_ids;
  int training_rows = 0;  // rows the learner saw (real + virtual)
  ErrorStats nominal, geometric, compensated;  // position errors on the test poses [mm]
  RegressionMetrics residual;                  // residual prediction on the test poses
  PipelinePrediction prediction;
  Eigen::MatrixXd measured;
  Eigen::MatrixXd nominal_positions;  // n x 3, the uncompensated robot (NominalPositions)
  ParamMap tuned;  // the tuned setting of this split (empty when not tuned)
  TuningSummary tuning;  // every evaluation of this split's inner tuning (empty when not tuned)
  StackingGate stacking;  // learner.stacking: auto's decision (not evaluated otherwise)
};

struct ProtocolResult {
  bool leaky = false;
  std::string tuning_method = "none";
  std::vector<SplitOutcome> splits;
  double seconds = 0;      // wall time of the protocol [s]
  double cpu_seconds = 0;  // process CPU time meanwhile [s] (every thread)

  std::vector<double> Values(const std::string& metric) const;  // per split, see MetricNames()
};

// "compensated_mean_mm", "compensated_max_mm", "compensated_rms_mm", "geometric_mean_mm",
// "geometric_max_mm", "nominal_mean_mm", "nominal_max_mm", "residual_mae", "residual_mse", "residual_r2".
std::vector<std::string> MetricNames();

// The leaky ablation's rows of a split: its training and test rows together, in data order (ID-DE
// and the geometry made on them before they are split: near-copies of the test poses reach the
// training set). Rows in neither part (a pool larger than train + test) stay out, so that the
// ablation shows the leak, not the gain of more data.
std::vector<int> LeakyRows(const TrainTestSplit& split);
// Stage 1 of every split fitted on its leaky rows, in parallel.
std::vector<GeometricFit> FitLeakyGeometries(const PoseDataset& data,
                                             const std::vector<TrainTestSplit>& splits,
                                             const PipelineConfig& config, int num_threads);

// Stage 1 of every split, fitted on its training rows, in parallel.
std::vector<GeometricFit> FitSplitGeometries(const PoseDataset& data,
                                               const std::vector<TrainTestSplit>& splits,
                                               const PipelineConfig& config, int num_threads);

// Runs the protocol. Each split is independent and seeded from its index, so results do not
// depend on the thread count.
ProtocolResult RunProtocol(const PoseDataset& data, const std::vector<TrainTestSplit>& splits,
                           const PipelineConfig& config, const ProtocolOptions& options);

// Mean, std (n-1), median, min, max of every metric over the splits.
JsonValue SummarizeProtocol(const ProtocolResult& result);
// Paired comparison of two protocols over the same splits, for one metric (lower is better for
// errors; for r2 the sign is flipped so that "wins" still means better).
PairedComparison CompareProtocols(const ProtocolResult& a, const ProtocolResult& b,
                                  const std::string& metric);
JsonValue ToJson(const PairedComparison& comparison);

}  // namespace idcal

#endif  // IDCAL_EVALUATION_PROTOCOL_H_
