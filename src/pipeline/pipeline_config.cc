#include "idcal/pipeline/pipeline_config.h"

#include "idcal/core/error.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/pipeline/feature_transform.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {

const EnumNames<PoseFrame>& PoseFrameNames() {
  static const EnumNames<PoseFrame> names = {{PoseFrame::kBase, "base"},
                                             {PoseFrame::kInstrument, "instrument"}};
  return names;
}

void PoseFrameOptions::DeclareFields(FieldVisitor* v) {
  VisitEnum(v, Field("frame", "frame of the measured poses: base (the robot's) or instrument (a "
                              "tracker's: each fit first registers instrument <- base and the "
                              "tool on its training poses)"),
            PoseFrameNames(), &frame);
}

RobotGeometry GeometryOptions::Description() const {
  if (resolved_robot != nullptr) return *resolved_robot;
  if (robot.find('/') != std::string::npos || robot.find('.') != std::string::npos) {
    throw InputError("robot file '" + robot + "' was not loaded (LoadRobot reads robot files)");
  }
  return RobotPreset(robot);
}

RobotGeometry GeometryOptions::Robot() const {
  RobotGeometry geometry = Description();
  if (!tool_point.empty()) geometry.tool_point = Eigen::Vector3d(tool_point[0], tool_point[1], tool_point[2]);
  return geometry;
}

std::unique_ptr<KinematicModel> GeometryOptions::CreateModel(const MeasurementLayout& layout) const {
  return CreateModel(Robot(), layout);
}

std::unique_ptr<KinematicModel> GeometryOptions::CreateModel(const RobotGeometry& robot,
                                                             const MeasurementLayout& layout) const {
  // The nominal robot is predicted by the standard DH model at its nominal parameters (every
  // model gives the same positions there, up to the MCPC preset's rounded twist).
  std::unique_ptr<KinematicModel> base = CreateKinematicModel(IsNominal() ? "dh" : model, robot, layout);
  if (IsNominal() || terms.empty()) return base;
  std::vector<std::unique_ptr<JointErrorTerm>> made;
  for (const ErrorTermSpec& spec : terms) made.push_back(CreateErrorTerm(spec, robot));
  return WithErrorTerms(std::move(base), std::move(made));
}

FieldSpec GeometryOptions::ModelSpec() {
  std::vector<std::string> names = KinematicModelNames();
  names.push_back(kNominalModelName);
  return Field("model", "kinematic error model (none = nominal kinematics)").Choices(names);
}

void GeometryOptions::DeclareFields(FieldVisitor* v, bool with_model) {
  if (with_model) v->Visit(ModelSpec(), &model);
  v->Visit(Field("robot", "nominal robot: a preset (" + JoinNames(RobotPresetNames()) +
                              ") or a robot file (*.yaml, *.urdf)"),
           &robot);
  v->Visit(Field("base_link", "URDF robot files: the link the chain starts at"), &base_link);
  v->Visit(Field("tip_link", "URDF robot files: the link the chain ends at"), &tip_link);
  v->Visit(Field("tool_point", "measured point [mm] in the flange frame, replacing the robot "
                               "file's (empty = the robot's)")
               .Items(3)
               .OrEmpty()
               .Nullable(),
           &tool_point);
  v->Visit(Field("max_nominal_error", "a mean nominal error [mm] above this (after registration) "
                                      "is refused as a wrong robot, tool point, frame or unit")
               .Above(0),
           &max_nominal_error);
  v->Visit(Field("max_pose_error", "one pose farther than this [mm] from the nominal prediction "
                                   "(after registration) is refused (pose_check: error) or "
                                   "reported (warning)")
               .Above(0),
           &max_pose_error);
  v->Visit(Field("pose_check", "what a pose beyond max_pose_error is: an input error or a warning")
               .Choices({"error", "warning"}),
           &pose_check);
  v->Visit(Field("rank_check", "what a calibration is with fewer residuals than the parameters "
                               "generic poses of the robot identify (too few poses): an input "
                               "error naming the counts, or a warning in every output")
               .Choices({"error", "warning"}),
           &rank_check);
  v->Visit(Field("outlier_threshold", "poses whose residual norm is more than this many robust "
                                      "standard deviations (1.4826 MAD) above the median are "
                                      "reported as outliers after the calibration")
               .Above(0),
           &outlier_threshold);
  v->Visit(Field("reject_outliers", "> 0: fit, drop the poses beyond this many robust standard "
                                    "deviations, refit until none is dropped (ids recorded); "
                                    "0 = keep every pose")
               .Min(0),
           &reject_outliers);
  VisitSectionList(v, Field("terms", "physical error terms appended to the model: compliance, "
                                     "gravity_shape, harmonics (empty = geometry only)"),
                   &terms);
  v->Section(Field("selection", "greedy forward selection of further terms (and of "
                                "calibration.prior.weight) by inner CV on each training part"),
             FieldsOf(&selection));
  calibrator.DeclareFields(v);
}

const EnumNames<ResidualSource>& ResidualSourceNames() {
  static const EnumNames<ResidualSource> names = {{ResidualSource::kCalibration, "calibration"},
                                                  {ResidualSource::kColumns, "columns"}};
  return names;
}

const char* ResidualSourceToString(ResidualSource source) {
  return EnumToName(ResidualSourceNames(), source).c_str();
}

void DeclareResidualFields(FieldVisitor* v, ResidualSource* source) {
  VisitEnum(v,
            Field("source", "calibration = p_meas - calibrated FK (leak-free); columns = the "
                            "data's residual_* columns (paper mode, fitted on all poses)"),
            ResidualSourceNames(), source);
}

void DiffusionStage::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("enabled", "add ID-DE virtual samples before training the learner"), &enabled);
  options.DeclareFields(v);
}

void LearnerSpec::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("name", "learner name; see the learner parameters below")
               .Choices(RegressorNames())
               .Required(),
           &name);
  v->Visit(Field("features", "input features of the learner, concatenated in this order: q (the "
                             "joint angles), extra:COLUMN (an extra numeric column of the poses, "
                             "e.g. extra:temperature)")
               .Check(CheckFeatureName, "q, extra:<column>")
               .MinItems(1),
           &features);
  v->Rest(Field("<parameter>", "every other key is a parameter of the learner (see below)"),
          &params);
}

std::string LearnerSpec::Check() const {
  try {
    CreateRegressor(name, params);
  } catch (const InputError& e) {
    return e.message();
  }
  return "";
}

FieldSpec PipelineConfig::CalibrationSection() {
  return Field("calibration", "geometric calibration fitted on each training part");
}

FieldSpec PipelineConfig::ResidualsSection() {
  return Field("residuals", "where the learners' target residuals come from");
}

FieldSpec PipelineConfig::DiffusionSection() {
  return Field("diffusion", "information-diffusion data enhancement (ID-DE) of each training part");
}

void PipelineConfig::DeclareFields(FieldVisitor* v) {
  v->Section(Field("data", "the frame of the poses"), FieldsOf(&data));
  v->Section(CalibrationSection(), [this](FieldVisitor* s) { calibration.DeclareFields(s, true); });
  v->Section(ResidualsSection(), [this](FieldVisitor* s) { DeclareResidualFields(s, &residuals); });
  v->Section(DiffusionSection(), FieldsOf(&diffusion));
  v->Section(Field("learner", "the residual learner (one copy per axis)"), FieldsOf(&learner),
             [this] { return learner.Check(); });
  v->Visit(Field("seed", "seed of the ID-DE subset (the experiment's master seed)"), &seed);
}

void PipelineConfig::Validate() const {
  PipelineConfig copy = *this;
  const std::string error = ValidateFields(FieldsOf(&copy));
  if (!error.empty()) throw InputError("pipeline: " + error);
  if (residuals == ResidualSource::kCalibration) {
    calibration.CreateModel();
    for (const ErrorTermSpec& spec : calibration.selection.candidates) {
      CreateErrorTerm(spec, calibration.Robot());
    }
  }
}

ConfigNode PipelineConfig::ToTree() const {
  PipelineConfig copy = *this;
  return WriteTree(FieldsOf(&copy));
}

PipelineConfig PipelineConfig::FromTree(const ConfigNode& tree, const std::string& file) {
  PipelineConfig config;
  TreeReadOptions options;
  options.file = file;
  ReadTree(tree, FieldsOf(&config), options);
  return config;
}

PipelineConfig PipelineConfig::With(const ParamMap& settings) const {
  if (settings.empty()) return *this;
  ConfigNode tree = ToTree();
  for (const auto& item : settings.values()) {
    ConfigNode value = ConfigNode::FromParam(item.second);
    value.SetOrigin("tuned key " + item.first, item.first);
    SetPath(&tree, item.first, std::move(value));
  }
  PipelineConfig out = *this;
  TreeReadOptions options;
  ReadTree(tree, FieldsOf(&out), options);
  return out;
}

bool PipelineConfig::SameGeometry(const PipelineConfig& other) const {
  if (residuals != other.residuals || data.frame != other.data.frame) return false;
  GeometryOptions a = calibration, b = other.calibration;
  return ToJsonText(WriteTree(FieldsOf(&a)), 0) == ToJsonText(WriteTree(FieldsOf(&b)), 0);
}

}  // namespace idcal
