// The configuration of one compensation pipeline:
//   geometry (a calibrated kinematic error model, the nominal model, or the data's columns)
//   -> features of each pose -> ID-DE on the training part -> one residual learner per axis.
// It is what `idcal run` evaluates (one per model and learner of an experiment), what `idcal fit`
// fits and saves into a bundle, and what a bundle re-creates when loaded; its keys are the keys a
// tuner addresses ("learner.max_depth", "diffusion.mu", "calibration.loss").
#ifndef IDCAL_PIPELINE_PIPELINE_CONFIG_H_
#define IDCAL_PIPELINE_PIPELINE_CONFIG_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "idcal/calibration/calibrator.h"
#include "idcal/core/fields.h"
#include "idcal/core/params.h"
#include "idcal/diffusion/diffusion_enhancer.h"
#include "idcal/kinematics/kinematic_model.h"
#include "idcal/kinematics/error_terms.h"
#include "idcal/kinematics/robot_geometry.h"
#include "idcal/pipeline/term_selection.h"

namespace idcal {

// The model name that stands for the nominal kinematics (no calibration).
constexpr const char kNominalModelName[] = "none";

// The frame the measured poses are given in: the robot's base frame, or an instrument's (a laser
// tracker's), in which case each fit first registers instrument <- base (registration.h).
enum class PoseFrame { kBase, kInstrument };
const EnumNames<PoseFrame>& PoseFrameNames();

// The key `data.frame` (of a config's and of a pipeline's `data` section).
struct PoseFrameOptions {
  PoseFrame frame = PoseFrame::kBase;

  void DeclareFields(FieldVisitor* v);
};

// YAML section `calibration`: the kinematic error model fitted on each training part.
struct GeometryOptions {
  std::string model = "mcpc";  // a KinematicModelNames() entry, or "none"
  // A robot preset (RobotPresetNames()) or a robot file (*.yaml, *.urdf).
  std::string robot = "ur10";
  // The chain of a URDF robot file.
  std::string base_link = "base_link";
  std::string tip_link = "tool0";
  // Measured point [mm] in the flange frame, replacing the robot's; empty = the robot's.
  std::vector<double> tool_point;
  // A mean nominal error [mm] above this (after the registration, with instrument-frame data) is
  // refused as a wrong robot, tool point, frame or unit rather than calibrated.
  double max_nominal_error = 50.0;
  // One pose whose measured point is farther than this [mm] from the nominal prediction (after
  // the registration) is an input error naming its line, or a warning with pose_check: warning.
  double max_pose_error = 100.0;
  std::string pose_check = "error";  // error | warning
  // A calibration with fewer residuals than the parameters generic poses of the robot identify
  // (too few poses): an input error naming the counts, or a warning in every output with
  // rank_check: warning.
  std::string rank_check = "error";  // error | warning
  // After every calibration: poses whose residual norm lies more than this many robust standard
  // deviations (1.4826 MAD) above the median are reported as outliers.
  double outlier_threshold = 5.0;
  // > 0: fit, drop the poses beyond this many robust standard deviations, refit, until none is
  // dropped (at most 10 rounds); the dropped ids are recorded. 0 = keep every pose.
  double reject_outliers = 0.0;
  // Physical error terms appended to the model (error_terms.h); empty = geometry only.
  std::vector<ErrorTermSpec> terms;
  // Greedy choice of further terms (and of the prior's weight) by inner CV on each training
  // part (term_selection.h).
  TermSelectionOptions selection;
  CalibratorOptions calibrator;
  // The robot description `robot` names, once loaded (robot files are read where configs are
  // read; a bundle stores it). Not a config key.
  std::shared_ptr<const RobotGeometry> resolved_robot;

  bool IsNominal() const { return model == kNominalModelName; }
  // The robot description `robot` names: the resolved one, else the preset. Throws InputError on
  // an unknown preset or a robot file that was not loaded.
  RobotGeometry Description() const;
  // Description() with the tool point override applied.
  RobotGeometry Robot() const;
  // The model whose positions this geometry predicts: the named one with `terms` appended, or the
  // standard DH model of the nominal robot when IsNominal(), for measurements of `layout`; of
  // `robot` when given (a registered one), else of Robot(). Throws InputError on a bad name,
  // robot or term.
  std::unique_ptr<KinematicModel> CreateModel(const MeasurementLayout& layout = {}) const;
  std::unique_ptr<KinematicModel> CreateModel(const RobotGeometry& robot,
                                              const MeasurementLayout& layout) const;

  // The declaration of `model`, shared with an experiment's list of models.
  static FieldSpec ModelSpec();
  // model (when with_model), robot, then the calibrator's keys.
  void DeclareFields(FieldVisitor* v, bool with_model);
  void DeclareFields(FieldVisitor* v) { DeclareFields(v, true); }
};

// YAML section `residuals`.
enum class ResidualSource {
  kCalibration,  // e = p_meas - FK_calibrated(q), calibrated on the training part
  kColumns       // the data set's residual_* / calibrated_* columns ("paper mode"; the authors
                 // fitted them on all 80 poses, so test poses took part in that fit)
};
const EnumNames<ResidualSource>& ResidualSourceNames();
const char* ResidualSourceToString(ResidualSource source);
void DeclareResidualFields(FieldVisitor* v, ResidualSource* source);

// YAML section `diffusion`: ID-DE of each training part.
struct DiffusionStage {
  bool enabled = true;
  DiffusionOptions options;

  void DeclareFields(FieldVisitor* v);
};

// One residual learner: a factory name, its input features and its own parameters (every other
// key of the entry). YAML: an entry of `learners`, or the pipeline's `learner` section.
struct LearnerSpec {
  std::string name = "gbdt";
  std::vector<std::string> features = {"q"};
  ParamMap params;

  void DeclareFields(FieldVisitor* v);
  // "" when CreateRegressor(name, params) accepts the parameters, else its message.
  std::string Check() const;
};

struct PipelineConfig {
  PoseFrameOptions data;
  GeometryOptions calibration;
  ResidualSource residuals = ResidualSource::kCalibration;
  DiffusionStage diffusion;
  LearnerSpec learner;
  // Seed of the ID-DE subset (an experiment's master seed).
  uint64_t seed = 0;
  // Per-axis learner parameters chosen by per-axis tuning (one map per residual axis, replacing
  // learner.params); empty otherwise. Not a config key: only a tuner sets it.
  std::vector<ParamMap> axis_params;

  // Sections data, calibration, residuals, diffusion, learner and the key seed.
  void DeclareFields(FieldVisitor* v);
  // The specs of the sections an experiment shares with a pipeline.
  static FieldSpec CalibrationSection();
  static FieldSpec ResidualsSection();
  static FieldSpec DiffusionSection();

  // Throws InputError on anything a pipeline cannot be built from: bad values, an unknown model,
  // robot, learner or feature, learner parameters the learner rejects.
  void Validate() const;

  // This configuration with tuned settings applied; each key is a dotted key of the pipeline
  // ("learner.max_depth", "diffusion.mu", "calibration.loss", ...) and goes through the same
  // declarations as a config file. Throws InputError naming the key on an unknown key or a
  // value its declaration rejects.
  PipelineConfig With(const ParamMap& settings) const;
  // Whether `other` computes the same geometric stage (frame, calibration and residual source).
  bool SameGeometry(const PipelineConfig& other) const;
  // The effective configuration as a tree (bundles store it as JSON).
  ConfigNode ToTree() const;
  // Reads a tree written by ToTree (or by hand); throws InputError located in `file`.
  static PipelineConfig FromTree(const ConfigNode& tree, const std::string& file);
};

}  // namespace idcal

#endif  // IDCAL_PIPELINE_PIPELINE_CONFIG_H_
