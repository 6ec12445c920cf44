#include "idcal/pipeline/fitted_pipeline.h"

#include <cmath>

#include <algorithm>

#include <cstdio>
#include <stdexcept>

#include "idcal/calibration/identifiability.h"
#include "idcal/core/error.h"
#include "idcal/core/statistics.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/pipeline/feature_transform.h"
#include "idcal/regression/pipeline.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {
namespace {

void CheckJoints(const PoseDataset& data, const GeometryOptions& geometry,
                 const RobotGeometry& robot) {
  if (data.NumJoints() != robot.NumJoints()) {
    throw InputError(data.source, 1, "q" + std::to_string(data.NumJoints()),
                     "data have " + std::to_string(data.NumJoints()) + " joints, robot '" +
                         geometry.robot + "' has " + std::to_string(robot.NumJoints()));
  }
  for (int i = 0; i < data.NumPoses(); ++i) {
    const Eigen::VectorXd q = data.q.row(i).transpose();
    const int j = robot.JointOutsideLimits(q);
    if (j >= 0) {
      throw InputError(data.source, i < static_cast<int>(data.lines.size()) ? data.lines[i] : 0,
                       "q" + std::to_string(j + 1), robot.JointLimitMessage(j, q(j)));
    }
  }
}

}  // namespace

std::unique_ptr<Regressor> MakePipelineLearner(const PipelineConfig& config, int num_axes) {
  const LearnerSpec& learner = config.learner;
  if (config.axis_params.empty()) return CreatePerAxisRegressor(learner.name, learner.params);
  if (static_cast<int>(config.axis_params.size()) != num_axes) {
    throw InputError("learner '" + learner.name + "': " +
                     std::to_string(config.axis_params.size()) + " per-axis settings for " +
                     std::to_string(num_axes) + " axes");
  }
  std::vector<std::unique_ptr<Regressor>> axes;
  for (const ParamMap& params : config.axis_params) {
    axes.push_back(CreateRegressor(learner.name, params));
  }
  return std::make_unique<PerAxisRegressor>(std::move(axes));
}

int TrainWithDiffusion(const PipelineConfig& config, const Eigen::MatrixXd& X,
                       const Eigen::MatrixXd& Y, Regressor* learner) {
  if (!config.diffusion.enabled) {
    learner->Train(X, Y);
    return static_cast<int>(X.rows());
  }
  if (X.rows() < 2) {
    throw InputError("ID-DE (diffusion.enabled) needs at least 2 training poses, got " +
                     std::to_string(X.rows()) + ": measure more poses or disable it");
  }
  DiffusionOptions options = config.diffusion.options;
  options.seed = config.seed;
  const EnhancedSet set = EnhanceTrainingSet(X, Y, options);
  const bool weighted = options.weights && learner->SupportsWeights();
  learner->Train(set.X, set.Y, weighted ? set.weights : Eigen::VectorXd());
  return set.NumRows();
}

Eigen::MatrixXd PipelineFeatures(const PipelineConfig& config, const PoseDataset& data) {
  const RobotGeometry robot = config.calibration.Robot();
  FeatureContext context;
  context.robot = &robot;
  return ComputeFeatures(config.learner.features, data, context);
}

namespace {

std::string Mm(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.3g", v);
  return b;
}

std::string Vec(const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof(b), "%.2f,%.2f,%.2f", v(0), v(1), v(2));
  return b;
}

// Refuses a nominal error no calibration should start from, saying what it suggests.
void CheckNominalError(const PipelineConfig& config, const RobotGeometry& robot,
                       const PoseDataset& train, const PoseDataset& base_train,
                       const KinematicModel& nominal, const Registration* registration) {
  const Eigen::MatrixXd positions = nominal.Positions(nominal.NominalParameters(), base_train.q);
  const double mean = (positions - base_train.measured).rowwise().norm().mean();
  const double limit = config.calibration.max_nominal_error;
  if (!(mean > limit)) return;
  const int m = train.NumPoses();
  std::string message = "the nominal kinematics of robot '" + robot.name + "' miss the measured " +
                        "points by " + Mm(mean) + " mm on average over " + std::to_string(m) +
                        " poses (limit calibration.max_nominal_error = " + Mm(limit) + " mm)";
  if (registration != nullptr && registration->frame) {
    message += " even after registering the instrument frame and the tool: the robot, its joint "
               "order or zero offsets, or the length unit of the data are probably wrong";
    throw InputError(train.source, 0, "data.frame", message);
  }
  message += ": the tool point, robot, frame (data.frame: instrument for tracker coordinates) or "
             "length unit is probably wrong";
  try {
    MeasurementOptions position_only;
    RegistrationOptions tool_only;
    tool_only.frame = false;
    const Registration fit = RegisterNominal(robot, base_train, position_only, tool_only);
    if (fit.mean_mm < limit) {
      message += "; fitting only the tool point to these poses gives " + Vec(fit.tool_points[0]) +
                 " mm (mean error " + Mm(fit.mean_mm) + " mm): if that is right, pass it as "
                 "--tool-point / calibration.tool_point";
    } else {
      message += "; fitting the tool point alone still leaves " + Mm(fit.mean_mm) +
                 " mm: are the data in an instrument frame (--frame instrument / data.frame: "
                 "instrument)?";
    }
  } catch (const std::exception&) {
    // The hint is optional.
  }
  throw InputError(train.source, 0, "calibration.tool_point", message);
}

// The largest magnitude [mm] a measured coordinate may have (1 km): anything beyond is a unit,
// an overflow or a typing error, never a pose.
constexpr double kMaxCoordinateMm = 1e6;

void CheckCoordinates(const PoseDataset& train) {
  for (int k = 0; k < train.NumPoints(); ++k) {
    const Eigen::MatrixXd& points = train.Point(k);
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      for (int c = 0; c < 3; ++c) {
        const double v = points(i, c);
        if (std::isfinite(v) && std::abs(v) <= kMaxCoordinateMm) continue;
        const std::string column = (k == 0 ? std::string("meas_") : "meas" + std::to_string(k + 1) + "_") +
                                   "xyz"[c];
        const int line = i < static_cast<Eigen::Index>(train.lines.size()) ? train.lines[i] : 0;
        char value[64];
        std::snprintf(value, sizeof(value), "%.6g", v);
        throw InputError(train.source, line, column,
                         "pose " + std::to_string(train.ids[i]) + ": measured coordinate " + value +
                             " mm is not a position (the bound is +-1e6 mm)");
      }
    }
  }
}

// One pose beyond calibration.max_pose_error from the nominal prediction: an error at its line,
// or a warning per pose with pose_check: warning.
void CheckPoseErrors(const PipelineConfig& config, const PoseDataset& train,
                     const PoseDataset& base_train, const KinematicModel& nominal,
                     std::vector<std::string>* warnings) {
  const Eigen::VectorXd error =
      (nominal.Positions(nominal.NominalParameters(), base_train.q) - base_train.measured)
          .rowwise()
          .norm();
  const double limit = config.calibration.max_pose_error;
  for (Eigen::Index i = 0; i < error.size(); ++i) {
    if (!(error(i) > limit)) continue;
    const std::string message = "pose " + std::to_string(train.ids[i]) + " is " + Mm(error(i)) +
                                " mm from the nominal prediction (calibration.max_pose_error = " +
                                Mm(limit) + " mm): a lost beam, a re-seated target or a typing error?";
    if (config.calibration.pose_check == "warning") {
      warnings->push_back(message);
      continue;
    }
    const int line = i < static_cast<Eigen::Index>(train.lines.size()) ? train.lines[i] : 0;
    throw InputError(train.source, line, "meas_x", message + " (calibration.pose_check: warning "
                                                             "keeps it)");
  }
}

// The poses of `data` with generic joint angles instead of the measured ones: the joints drawn
// uniformly within the robot's limits (at most +-pi), the measured values and weights cycled. The
// Jacobian's rank on them is what the model can identify from this kind of measurement.
// (`count` poses; the same ones on every call.)
MeasurementSet GenericPoses(const MeasurementSet& data, const RobotGeometry& robot, int count) {
  MeasurementSet generic;
  generic.layout = data.layout;
  const int m = data.NumPoses(), n = static_cast<int>(data.q.cols());
  std::vector<int> rows(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) rows[i] = i % m;
  generic.q.resize(count, n);
  uint64_t state = 0x9E3779B97F4A7C15ull;  // splitmix64: the same poses on every call
  const auto uniform = [&state]() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < count; ++i) {
    for (int j = 0; j < n; ++j) {
      const double lo = std::max(robot.lower[j], -M_PI), hi = std::min(robot.upper[j], M_PI);
      generic.q(i, j) = lo + (hi - lo) * uniform();
    }
  }
  for (const Eigen::MatrixXd& p : data.points) generic.points.push_back(p(rows, Eigen::all));
  for (int r : rows) {
    if (!data.rotations.empty()) generic.rotations.push_back(data.rotations[r]);
  }
  if (data.point_weights.size() > 0) generic.point_weights = data.point_weights(rows);
  if (data.rotation_weights.size() > 0) generic.rotation_weights = data.rotation_weights(rows);
  return generic;
}

// Too few poses: fewer residuals than the parameters generic poses of the robot identify (with
// the same options) cannot determine them; the identifiability analysis would quietly hold the
// rest nominal. An input error naming the counts, or a warning with calibration.rank_check:
// warning. (Poses that are many but too similar show in the identifiability report instead: how
// many parameters calibration.rank_tolerance holds nominal depends on the spread of the poses.)
void CheckPoseCount(const GeometryOptions& geometry, const PoseDataset& train,
                    const RobotGeometry& robot, const KinematicModel& model,
                    const MeasurementSet& data, const CalibrationSummary& summary,
                    std::vector<std::string>* warnings) {
  const int per_pose = model.Layout().NumResiduals();
  const int residuals = data.NumPoses() * per_pose;
  if (residuals >= model.NumParameters()) return;  // enough for every parameter of the model
  const int n = model.NumParameters();
  const int identifiable = static_cast<int>(
      AnalyzeIdentifiability(model, summary.start, GenericPoses(data, robot, std::max(2 * n, 30)),
                             geometry.calibrator.identifiability)
          .free.size());
  if (residuals >= identifiable) return;
  const int free = static_cast<int>(summary.identifiability.free.size());
  const std::string message =
      std::to_string(data.NumPoses()) + " poses give " + std::to_string(residuals) +
      " residuals for the " + std::to_string(identifiable) + " parameters model '" + model.Name() +
      "' identifies from generic poses of robot '" + robot.name + "': " + std::to_string(free) +
      " were fitted" + (free >= residuals ? " exactly (no residual is left to judge them)" : "") +
      " and " + std::to_string(identifiable - free) + " held nominal";
  if (geometry.rank_check == "warning") {
    warnings->push_back("too few poses: " + message);
    return;
  }
  throw InputError(train.source, 0, "calibration.rank_check",
                   message + ". Measure at least " +
                       std::to_string((identifiable + per_pose - 1) / per_pose + 1) +
                       " poses, hold parameters fixed (calibration.fix), or accept it with "
                       "calibration.rank_check: warning");
}

// The median and robust scale (1.4826 MAD) of residual norms; Z(r) = (r - median) / scale, 0
// when the scale is 0.
struct RobustScale {
  explicit RobustScale(const Eigen::VectorXd& r) {
    std::vector<double> v(r.data(), r.data() + r.size());
    median = Median(v);
    for (double& x : v) x = std::abs(x - median);
    scale = 1.4826 * Median(v);
  }
  double Z(double r) const { return scale > 0 ? (r - median) / scale : 0.0; }
  double median = 0, scale = 0;
};

}  // namespace

JsonValue OutliersJson(const std::vector<PoseOutlier>& outliers) {
  JsonValue out = JsonValue::Array();
  for (const PoseOutlier& o : outliers) {
    JsonValue entry = JsonValue::Object();
    entry.Set("id", o.id);
    entry.Set("line", o.line);
    entry.Set("residual_mm", o.residual_mm);
    entry.Set("z", o.z);
    entry.Set("rejected", o.rejected);
    out.Push(entry);
  }
  return out;
}

std::string OutliersText(const std::vector<PoseOutlier>& outliers) {
  std::string out;
  char buffer[160];
  for (const PoseOutlier& o : outliers) {
    std::snprintf(buffer, sizeof(buffer), "pose %lld (line %d): %.3g mm, z %.3g%s", o.id, o.line,
                  o.residual_mm, o.z, o.rejected ? ", rejected" : "");
    out += (out.empty() ? "" : "; ") + std::string(buffer);
  }
  return out;
}

GeometricStage GeometricStage::Fit(const PipelineConfig& config, const PoseDataset& train) {
  return Fit(config, train, /*calibrate=*/true);
}

void GeometricStage::CheckData(const PipelineConfig& config, const PoseDataset& train) {
  Fit(config, train, /*calibrate=*/false);
}

GeometricStage GeometricStage::Fit(const PipelineConfig& config, const PoseDataset& train,
                                   bool calibrate) {
  GeometricStage stage;
  stage.source_ = config.residuals;
  stage.frame_ = config.data.frame;
  if (config.residuals == ResidualSource::kColumns) {
    if (config.data.frame == PoseFrame::kInstrument) {
      throw InputError(train.source, 0, "residuals.source",
                       "paper mode (columns) needs base-frame data (data.frame: base)");
    }
    if (!train.residual || !train.calibrated) {
      throw InputError(train.source, 1, "residual_x",
                       "residuals: columns needs the residual_* and calibrated_* columns");
    }
    stage.nominal_model_ = CreateKinematicModel("dh", config.calibration.Robot());
    return stage;
  }
  RobotGeometry robot = config.calibration.Robot();
  CheckJoints(train, config.calibration, robot);
  CheckCoordinates(train);
  const MeasurementOptions& measurement = config.calibration.calibrator.measurement;
  const MeasurementLayout layout = measurement.LayoutOf(train);
  PoseDataset base_train = train;
  if (config.data.frame == PoseFrame::kInstrument || layout.points > 1 || layout.orientation) {
    RegistrationOptions options;
    options.frame = config.data.frame == PoseFrame::kInstrument;
    auto registration =
        std::make_shared<Registration>(RegisterNominal(robot, train, measurement, options));
    if (!options.frame) {
      // Base frame: keep the robot's tool point, take the rest from the registration.
      registration->tool_points[0] = robot.tool_point;
    }
    const double moved = (registration->tool_points[0] - robot.tool_point).norm();
    if (options.frame && moved > 10.0) {
      stage.warnings_.push_back("the registered tool point " + Vec(registration->tool_points[0]) +
                                " mm is " + Mm(moved) + " mm from the robot's " +
                                Vec(robot.tool_point) + " mm");
    }
    robot = registration->Apply(robot);
    if (options.frame) base_train = registration->ToBase(train);
    stage.registration_ = registration;
  }
  stage.nominal_model_ = CreateKinematicModel("dh", robot, layout);
  CheckNominalError(config, robot, train, base_train, *stage.nominal_model_,
                    stage.registration_.get());
  CheckPoseErrors(config, train, base_train, *stage.nominal_model_, &stage.warnings_);
  GeometryOptions geometry = config.calibration;
  if (calibrate && !geometry.IsNominal() && geometry.selection.enabled()) {
    auto selection = std::make_shared<TermSelectionResult>(
        SelectTerms(geometry, robot, layout, base_train, config.seed));
    geometry.terms = selection->terms;
    geometry.calibrator.prior.weight = selection->prior_weight;
    geometry.selection = TermSelectionOptions();
    stage.selection_ = selection;
  }
  std::shared_ptr<KinematicModel> model = geometry.CreateModel(robot, layout);
  stage.params_ = model->NominalParameters();
  if (calibrate && !geometry.IsNominal()) {
    const MeasurementSet measured = MakeMeasurementSet(base_train, measurement);
    auto summary =
        std::make_shared<CalibrationSummary>(Calibrate(*model, measured, geometry.calibrator));
    if (!summary->usable) {
      throw std::runtime_error("geometric calibration failed: " + summary->message);
    }
    CheckPoseCount(geometry, train, robot, *model, measured, *summary, &stage.warnings_);
    // Outliers: reported always; with reject_outliers, dropped and refitted until none is left.
    std::vector<int> kept(static_cast<size_t>(base_train.NumPoses()));
    for (int i = 0; i < base_train.NumPoses(); ++i) kept[i] = i;
    std::vector<bool> dropped(kept.size(), false);
    const auto residuals = [&](const Eigen::VectorXd& params) {
      return Eigen::VectorXd(
          (model->Positions(params, base_train.q) - base_train.measured).rowwise().norm());
    };
    const double reject = geometry.reject_outliers;
    for (int round = 0; reject > 0 && round < 10; ++round) {
      const Eigen::VectorXd r = residuals(summary->parameters);
      const RobustScale robust(r(kept));
      std::vector<int> next;
      for (int i : kept) {
        if (robust.Z(r(i)) > reject) {
          dropped[i] = true;
          stage.rejected_.push_back(base_train.ids[i]);
        } else {
          next.push_back(i);
        }
      }
      if (next.size() == kept.size()) break;
      if (static_cast<int>(next.size()) < 2) {
        throw InputError(train.source, 0, "calibration.reject_outliers",
                         "rejecting beyond " + Mm(reject) + " robust std-devs leaves fewer than "
                         "two poses");
      }
      kept = next;
      summary = std::make_shared<CalibrationSummary>(Calibrate(
          *model, MakeMeasurementSet(base_train.Subset(kept), measurement), geometry.calibrator));
      if (!summary->usable) {
        throw std::runtime_error("geometric calibration failed after rejecting outliers: " +
                                 summary->message);
      }
    }
    // The scale of the kept poses judges every pose, the rejected ones included.
    const Eigen::VectorXd r = residuals(summary->parameters);
    const RobustScale robust(r(kept));
    for (int i = 0; i < base_train.NumPoses(); ++i) {
      const double z = robust.Z(r(i));
      if (z > geometry.outlier_threshold || dropped[i]) {
        const int line = i < static_cast<int>(train.lines.size()) ? train.lines[i] : 0;
        stage.outliers_.push_back({base_train.ids[i], line, r(i), z, dropped[i]});
      }
    }
    std::sort(stage.outliers_.begin(), stage.outliers_.end(),
              [](const PoseOutlier& a, const PoseOutlier& b) { return a.z > b.z; });
    stage.params_ = summary->parameters;
    stage.calibration_ = summary;
  }
  stage.model_ = model;
  return stage;
}

GeometricStage GeometricStage::FromParameters(const PipelineConfig& config,
                                              const Eigen::VectorXd& parameters,
                                              const MeasurementLayout& layout,
                                              const Registration* registration) {
  if (config.residuals == ResidualSource::kColumns) {
    throw InputError("a geometric stage with parameters needs residuals.source: calibration");
  }
  GeometricStage stage;
  stage.frame_ = config.data.frame;
  RobotGeometry robot = config.calibration.Robot();
  if (registration != nullptr) {
    stage.registration_ = std::make_shared<Registration>(*registration);
    robot = registration->Apply(robot);
  }
  if (config.data.frame == PoseFrame::kInstrument && registration == nullptr) {
    throw InputError("instrument-frame data need the registration of instrument <- base");
  }
  std::shared_ptr<KinematicModel> model = config.calibration.CreateModel(robot, layout);
  if (parameters.size() != model->NumParameters()) {
    throw InputError("model '" + model->Name() + "' has " +
                     std::to_string(model->NumParameters()) + " parameters, got " +
                     std::to_string(parameters.size()));
  }
  stage.nominal_model_ = CreateKinematicModel("dh", robot, layout);
  stage.params_ = parameters;
  stage.model_ = model;
  return stage;
}

PoseDataset GeometricStage::InBase(const PoseDataset& data) const {
  if (frame_ == PoseFrame::kInstrument && registration_ != nullptr) {
    return registration_->ToBase(data);
  }
  return data;
}

Eigen::MatrixXd GeometricStage::Positions(const PoseDataset& data) const {
  if (source_ == ResidualSource::kColumns) {
    if (!data.calibrated) {
      throw InputError(data.source, 1, "calibrated_x", "paper mode needs the calibrated_* columns");
    }
    return *data.calibrated;
  }
  if (data.NumJoints() != model_->NumJoints()) {
    throw InputError(data.source, 1, "q" + std::to_string(data.NumJoints()),
                     "data have " + std::to_string(data.NumJoints()) + " joints, the model has " +
                         std::to_string(model_->NumJoints()));
  }
  return model_->Positions(params_, data.q);
}

Eigen::MatrixXd GeometricStage::Residuals(const PoseDataset& data) const {
  return InBase(data).measured - Positions(data);
}

Eigen::MatrixXd GeometricStage::NominalPositions(const PoseDataset& data) const {
  if (frame_ == PoseFrame::kBase && data.nominal) return *data.nominal;
  if (nominal_model_ == nullptr) {
    throw InputError(data.source, 1, "nominal_x",
                     "paper mode needs the nominal_* columns for the uncompensated robot");
  }
  return nominal_model_->Positions(nominal_model_->NominalParameters(), data.q);
}

FittedPipeline FittedPipeline::Fit(const PipelineConfig& config, const PoseDataset& train) {
  return FitWithGeometry(config, train, GeometricStage::Fit(config, train));
}

FittedPipeline FittedPipeline::FitWithGeometry(const PipelineConfig& config,
                                               const PoseDataset& train, GeometricStage geometry) {
  FittedPipeline fitted;
  fitted.config_ = config;
  if (const TermSelectionResult* selection = geometry.selection()) {
    fitted.config_.calibration.terms = selection->terms;
    fitted.config_.calibration.calibrator.prior.weight = selection->prior_weight;
    fitted.config_.calibration.selection = TermSelectionOptions();
  }
  fitted.geometry_ = std::move(geometry);
  const std::vector<long long>& rejected = fitted.geometry_.rejected();
  std::vector<int> rows;
  for (int i = 0; i < train.NumPoses(); ++i) {
    if (std::find(rejected.begin(), rejected.end(), train.ids[i]) == rejected.end()) rows.push_back(i);
  }
  const PoseDataset learn = rejected.empty() ? train : train.Subset(rows);
  std::shared_ptr<Regressor> learner = MakePipelineLearner(config);
  fitted.training_rows_ = TrainWithDiffusion(config, PipelineFeatures(config, learn),
                                             fitted.geometry_.Residuals(learn), learner.get());
  fitted.learner_ = learner;
  return fitted;
}

Eigen::MatrixXd FittedPipeline::Features(const PoseDataset& data) const {
  return PipelineFeatures(config_, data);
}

PipelinePrediction FittedPipeline::Predict(const PoseDataset& data) const {
  PipelinePrediction out;
  out.geometric = geometry_.Positions(data);
  out.residual = learner_->Predict(Features(data));
  out.compensated = out.geometric + out.residual;
  return out;
}

}  // namespace idcal
