// An experiment: what `idcal run CONFIG.yaml` executes. Its fields are the library's own option
// structs (SplitOptions, GeometryOptions with the CalibratorOptions, DiffusionStage, LearnerSpec,
// TuningOptions); ExperimentConfig::DeclareFields ties them to the YAML sections, and every key's
// default, bounds and description come from the declaration of the struct that holds it.
#ifndef IDCAL_EXPERIMENT_EXPERIMENT_CONFIG_H_
#define IDCAL_EXPERIMENT_EXPERIMENT_CONFIG_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "idcal/core/config_node.h"
#include "idcal/core/fields.h"
#include "idcal/data/split.h"
#include "idcal/evaluation/protocol.h"
#include "idcal/evaluation/transfer.h"
#include "idcal/pipeline/pipeline_config.h"

namespace idcal {

// A dotted key path and a YAML value, e.g. {"diffusion.mu", "[0.98]"}: a --set override, or one
// value of an ablation axis. `origin` is how messages name it ("" = "--set PATH").
struct ConfigOverride {
  ConfigOverride(std::string path_, std::string value_, std::string origin_ = "")
      : path(std::move(path_)), value(std::move(value_)), origin(std::move(origin_)) {}
  std::string path;
  std::string value;
  std::string origin;
};

// YAML section `data`.
struct DataOptions {
  std::string train = "data/ur10/ur10_laser_tracker.csv";
  std::string test;  // empty (YAML null) = use `split`; else the hold-out protocol
  std::string dialect;  // empty = idcal's pose CSV; else a data dialect (YAML) for both tables
  // Measurement sessions (PoseDataset::session): a numeric column of the tables (session =
  // its value), or further training tables, each one session as data.train is one.
  std::string session;
  std::vector<std::string> sessions;
  // A CSV with an `id` column (select-poses output): only those poses of data.train are used.
  std::string ids;
  // A test pose whose joints equal a training pose's (the same pose in both parts): error or
  // warning.
  std::string repeated_poses = "error";
  PoseFrameOptions poses;  // data.frame

  void DeclareFields(FieldVisitor* v);
};

// YAML section `ablation`: a grid of config overrides, each combination run for one learner.
struct AblationOptions {
  std::string learner = "gbdt";
  bool tuned = false;  // tune the learner in every cell as `tuning` says (inner CV per split)
  ValueLists axes;  // config path -> values (every undeclared key of the section)

  void DeclareFields(FieldVisitor* v);
};

// YAML section `learning_curve`: the whole experiment (every model and learner) repeated for each
// training-set size, on the one fixed test set of split.test_size rows.
struct LearningCurveOptions {
  std::vector<int> train_sizes;  // empty = no learning curve
  // How each size's training poses are chosen from the pool (the poses not tested on):
  // "random", or a pose-selection criterion (d, e, o1..o4, maximin: pose_selection.h) on the
  // pool's joint angles alone. One curve per rule.
  std::vector<std::string> selection = {"random"};
  // Each repeat draws its own test set (else one test set for all repeats); with a
  // deterministic rule the repeats then differ by their pools.
  bool resample_test = false;
  // A measurement campaign: per repeat the first size's poses at random from the pool, then each
  // later size adds its difference by the rule, chosen with the geometry fitted on the poses
  // measured so far (the first poses change which come next); false = each size chosen afresh.
  bool campaign = false;
  // The pipeline rule (campaign_selection.h): instrument noise, the residual's std-dev before
  // anything is measured (later: from the fit), the length scale in joint ranges.
  double noise_mm = 0.05;
  double residual_std_mm = 0.1;
  double length_scale = 0.3;

  void DeclareFields(FieldVisitor* v);
};

// YAML section `transfer`: fit on every pose of data.train (one session), then test on another
// session after re-registering only its frame and tool on a few of its poses (transfer.h).
struct TransferConfig {
  std::string target;  // empty = no transfer study; read with data.dialect, in data.frame
  std::vector<int> poses = {5, 10, 20};
  int repeats = 20;
  TransferRegistration registration = TransferRegistration::kFrame;
  double huber_mm = 1.0;

  void DeclareFields(FieldVisitor* v);
};

// YAML section `outputs`.
struct OutputOptions {
  bool leaky_ablation = false;  // also run the named leaky ablation (diffusion before split)
  bool figures = true;          // PNG figures via gnuplot
  bool report = true;           // report.html (idcal report's page) in the output directory

  void DeclareFields(FieldVisitor* v);
};

struct ExperimentConfig {
  std::string source;  // the config file
  std::string experiment = "ur10_paper";
  uint64_t seed = 0;
  int threads = 0;  // 0 = all cores

  DataOptions data;
  SplitOptions split;  // split.seed is `seed`
  // calibration.model: one model, or several compared on the same splits.
  std::vector<std::string> models = {"mcpc"};
  GeometryOptions calibration;  // its `model` is models[0]
  ResidualSource residuals = ResidualSource::kCalibration;
  DiffusionStage diffusion;
  // Empty = a calibration-only experiment.
  std::vector<LearnerSpec> learners = {LearnerSpec()};
  TuningOptions tuning;
  AblationOptions ablation;
  LearningCurveOptions learning_curve;
  TransferConfig transfer;
  OutputOptions outputs;

  // The parsed tree (after --set overrides), for ablation cells and messages.
  ConfigNode tree;
  // Where each key was read from (line or override), for checks that need the data.
  KeyLocations locations;

  void DeclareFields(FieldVisitor* v);

  // The single pipeline of models[model] and learners[learner] (learner -1: the default learner,
  // for calibration-only experiments).
  PipelineConfig Pipeline(int model, int learner) const;
  // Whether this entry of `learners` is tuned (tuning.learners names it by label or learner
  // name, or is empty).
  bool TunesLearner(const LearnerSpec& learner) const;
  // Throws the InputError of a problem with the value of `path` (its line, or its override).
  [[noreturn]] void Fail(const std::string& path, const std::string& message) const;
};

}  // namespace idcal

#endif  // IDCAL_EXPERIMENT_EXPERIMENT_CONFIG_H_
