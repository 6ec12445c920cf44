// What an experiment run computed, handed from the runner to the table and figure writers.
// Internal to the experiment library.
#ifndef IDCAL_SRC_EXPERIMENT_EXPERIMENT_RESULTS_H_
#define IDCAL_SRC_EXPERIMENT_EXPERIMENT_RESULTS_H_

#include <memory>
#include <string>
#include <vector>

#include "idcal/core/stopwatch.h"
#include "idcal/calibration/calibrator.h"
#include "idcal/calibration/joint_map.h"
#include "idcal/core/error_stats.h"
#include "idcal/core/run_directory.h"
#include "idcal/evaluation/protocol.h"
#include "idcal/evaluation/transfer.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/experiment/experiment_config.h"
#include "idcal/calibration/term_selection.h"

namespace idcal {
namespace internal {

// One kinematic error model: calibrated on every training pose, and on each split's training part.
struct ModelResult {
  std::string model;
  int num_parameters = 0;
  CalibrationSummary full;          // calibrated on all rows of data.train
  JsonValue identifiability;        // of `full`, with the parameter names
  JsonValue registration;           // of the full fit (null without one)
  std::vector<std::string> warnings;  // of the full fit
  JsonValue fit_summary;            // GeometricFit::ToJson of the full fit (null when nominal)
  ErrorStats nominal_all;           // the model's nominal parameters on those rows
  ErrorStats in_sample;             // the calibrated model on those rows
  std::vector<ErrorStats> nominal;  // per split: the uncompensated robot on the test rows
  std::vector<ErrorStats> model_nominal;  // per split: the model's nominal parameters
  std::vector<ErrorStats> held_out;       // per split: the calibrated model on the test rows
  std::vector<int> iterations;
  std::vector<std::vector<long long>> test_ids;
  // With calibration.selection: each split's choice (nested: on its training part only), the
  // choice on every training row, and that one choice fixed and evaluated on every split
  // (non-nested: it has seen the splits' test poses).
  std::vector<PoseOutlier> outliers;   // of the fit on every training row
  std::vector<int> rejected;           // per split: poses calibration.reject_outliers dropped
  std::vector<std::shared_ptr<const TermSelectionResult>> selections;
  std::shared_ptr<const TermSelectionResult> full_selection;
  std::vector<ErrorStats> non_nested_held_out;
  // With calibration.map: each split's map (nested) and the map on every training row.
  std::vector<std::shared_ptr<const JointMapResult>> maps;
  std::shared_ptr<const JointMapResult> full_map;
  // The residual spectrum of the geometry on every training row (before a map); empty
  // (max_order 0) for the nominal model.
  ResidualSpectrum spectrum;
  // Per split: the share of test poses outside the training poses' joint ranges (support.h).
  std::vector<double> test_outside;
  std::vector<double> test_far;  // share of the test poses far from every training pose (support.h)
  JointSupport support;                  // of the fit on every training row
  std::shared_ptr<const TermReach> reach;  // of that fit; null without error terms
  // Wall time [s] of the geometric fits of every split (selection and map included) and of the
  // fit on every training row with its summaries (EvaluateModel).
  double split_fit_seconds = 0, full_fit_seconds = 0;
  double split_fit_cpu_seconds = 0, full_fit_cpu_seconds = 0;  // process CPU time meanwhile
};

// How a run trains a learner: without ID-DE, with ID-DE, tuned on inner CV, or the leaky
// ablation (ID-DE and geometry on every pose before the split).
enum class Variant { kNone, kIdde, kTuned, kLeaky };
// "none", "idde", "tuned", "leaky": the names in metrics.json, per_split.csv, predictions.csv.
const EnumNames<Variant>& VariantNames();
const std::string& VariantName(Variant variant);

// One learner under one variant of the pipeline, on one model.
struct VariantResult {
  std::string model;
  std::string learner;
  Variant variant = Variant::kNone;
  bool diffusion = false;
  ProtocolResult result;
};

// One cell of the ablation grid, evaluated.
struct AblationResult {
  std::vector<ConfigOverride> settings;  // axis path -> value
  ProtocolResult result;
};

// One point of a learning curve: every model and learner at one training-set size.
struct LearningCurvePoint {
  int train_size = 0;
  std::string selection = "random";  // the rule that chose the training poses
  std::vector<ModelResult> models;
  std::vector<VariantResult> variants;
};

// A transfer study of one model and learner.
struct TransferEntry {
  std::string model;
  std::string learner;
  TransferResult result;
};

struct ExperimentResults {
  ExperimentConfig config;
  std::string protocol_kind;
  int num_splits = 0;
  std::vector<ModelResult> models;      // config order
  std::vector<VariantResult> variants;  // model, then learner order; none, idde, tuned, leaky
  std::vector<AblationResult> ablation; // in grid order (last axis fastest)
  std::string ablation_learner;
  ProtocolResult ablation_baseline;     // the ablation learner without diffusion
  std::vector<TransferEntry> transfer;
  std::vector<LearningCurvePoint> learning_curve;  // in train_sizes order (models, variants: the
                                                   // last point's)
  double seconds = 0;
  // Wall and CPU time of the run's stages in order: "load and check", each study ("splits",
  // "learning curve", "transfer", "ablation"), "tables and figures".
  std::vector<std::pair<std::string, StageTime>> stages;

  bool MultipleModels() const { return models.size() > 1; }
  // "gbdt", or "mcpc gbdt" when several models are compared.
  std::string Label(const VariantResult& v) const;
};

// The result that stands for each (model, learner entry), in order: tuned when tuned, else
// ID-DE when it ran, else without diffusion (never the leaky ablation).
std::vector<const VariantResult*> EntryResults(const ExperimentResults& results);

// The first result with this model, learner and variant, or null.
const VariantResult* FindVariant(const ExperimentResults& results, const std::string& model,
                                 const std::string& learner, Variant variant);

// How often the splits' term selections chose each (terms, prior weight), ordered by
// "terms | prior w" (terms as TermsLabel); and each split's inner-CV error of its choice.
struct SelectionChoice {
  std::string terms;
  double prior_weight = 0;
  int count = 0;
};
std::vector<SelectionChoice> SelectionChoices(const ModelResult& m);
std::vector<double> SelectionInnerCv(const ModelResult& m);
// "terms | prior w".
std::string SelectionKey(const std::string& terms, double prior_weight);

// selection.csv: every evaluation of every split's term selection (empty without selection).
std::string SelectionCsv(const ExperimentResults& results);

// Writes figures/ (PNG through gnuplot, with the CSV and script behind each).
void WriteFigures(const ExperimentResults& results, RunDirectory* run);


}  // namespace internal
}  // namespace idcal

#endif  // IDCAL_SRC_EXPERIMENT_EXPERIMENT_RESULTS_H_
