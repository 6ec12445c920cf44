// The studies of an experiment: what `idcal run` evaluates, one class per kind, one file each.
//
//   splits          (study_splits.cc)          every model and learner over the split protocol
//   learning_curve  (study_learning_curve.cc)  the splits study at each training-set size
//   transfer        (study_transfer.cc)        fit on data.train, re-register on another session
//   ablation        (study_ablation.cc)        a grid of config overrides for one learner
//
// A config runs one primary study (transfer when transfer.target is set, else a learning curve
// when learning_curve.train_sizes is, else splits) followed by the ablation when it has axes.
// Each study owns its cross-key checks:
//   Validate(config)        when the config is read (`idcal config --check` too): keys only
//   Prepare(config, inputs) before anything is written: what needs the data (its splits)
//   Run(context, results)   the evaluation
//   Write(results, run)     its tables; returns the Markdown the terminal shows ("" for none)
// Internal to the experiment library.
#ifndef IDCAL_SRC_EXPERIMENT_STUDY_H_
#define IDCAL_SRC_EXPERIMENT_STUDY_H_

#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "experiment_results.h"
#include "idcal/calibration/geometric_fit.h"
#include "idcal/core/fields.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/dataset.h"
#include "idcal/data/split.h"
#include "idcal/evaluation/protocol.h"
#include "idcal/experiment/experiment_config.h"

namespace idcal {
namespace internal {

enum class StudyKind { kSplits, kLearningCurve, kTransfer, kAblation };

// The data and its splits; data-dependent problems are reported at the config key behind them.
struct StudyInputs {
  PoseDataset data;        // data.train, followed by data.test for the hold-out protocol
  int num_train = 0;       // rows of data.train
  std::vector<TrainTestSplit> splits;
  std::string protocol_kind;
  std::optional<PoseDataset> transfer_target;
  std::vector<std::string> warnings;  // of the loading (ExperimentTables::warnings)
};

// What the studies of one run share.
struct StudyContext {
  const ExperimentConfig* config = nullptr;
  const StudyInputs* inputs = nullptr;
  ProtocolOptions protocol;  // threads, progress and seed of the run
  std::ostream* progress = nullptr;
  // Stage 1 of the first model on each split of the primary study (reused by the ablation).
  std::vector<GeometricFit> first_geometries;
};

// "splits", "learning curve", "transfer", "ablation" (the stage names of timings).
std::string StudyKindName(StudyKind kind);

class Study {
 public:
  virtual ~Study() = default;
  virtual StudyKind kind() const = 0;
  // The study's checks across keys. Throws InputError at the key.
  virtual void Validate(const ExperimentConfig& config) const = 0;
  // Its checks on the data, and what it derives from them (its splits). Throws InputError.
  virtual void Prepare(const ExperimentConfig& config, const StudyInputs& inputs) = 0;
  virtual void Run(StudyContext* context, ExperimentResults* results) = 0;
  virtual std::string Write(const ExperimentResults& results, RunDirectory* run) const = 0;
};

// The study of a kind (a switch over the enum).
std::unique_ptr<Study> MakeStudy(StudyKind kind);
// The studies `config` runs, in order.
std::vector<std::unique_ptr<Study>> StudiesOf(const ExperimentConfig& config);
// Validate of every study `config` runs (the ablation's only with `with_ablation`: an ablation
// cell is checked without it).
void ValidateStudies(const ExperimentConfig& config, bool with_ablation);

// Shared by the studies (study_splits.cc).
//
// The pipelines of the splits: calibrations without covariance (no standard deviation is
// reported per split).
PipelineConfig SplitPipeline(const ExperimentConfig& config, int model, int learner);
// Every model (stage 1 once per split, shared by every learner and variant) and learner of
// `config` on `inputs`' splits; with `full_fit` also each model fitted on every training row.
// The first model's split geometries go to *first_geometries.
void EvaluateSplits(const ExperimentConfig& config, const StudyInputs& inputs, bool full_fit,
                    ProtocolOptions protocol, ExperimentResults* out,
                    std::vector<GeometricFit>* first_geometries);
// ID-DE draws diffusion.samples of 2 m g candidates: an InputError at diffusion.samples when
// they exceed the candidates of the smallest training part of these splits (inner folds when
// tuning).
void CheckDiffusionSamples(const ExperimentConfig& config,
                           const std::vector<const std::vector<TrainTestSplit>*>& split_sets);

// The tables of each study (report_writer.cc); each returns its main table as Markdown.
std::string WriteSplitsTables(const ExperimentResults& results, RunDirectory* run);
void WriteAblationTables(const ExperimentResults& results, RunDirectory* run);
std::string WriteTransferTables(const ExperimentResults& results, RunDirectory* run);
std::string WriteLearningCurveTables(const ExperimentResults& results, RunDirectory* run);

}  // namespace internal
}  // namespace idcal

#endif  // IDCAL_SRC_EXPERIMENT_STUDY_H_
