#include "idcal/experiment/compensation_model.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <Eigen/SVD>

#include "config_schema.h"
#include "idcal/calibration/calibration_yaml.h"
#include "idcal/calibration/calibrator.h"
#include "idcal/core/error.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/numeric_table.h"
#include "idcal/diffusion/diffusion_enhancer.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {
namespace {

std::string Num(double v) {
  char b[40];
  std::snprintf(b, sizeof(b), "%.17g", v);
  return b;
}

std::vector<std::string> JointNames(int n) {
  std::vector<std::string> names;
  for (int j = 1; j <= n; ++j) names.push_back("q" + std::to_string(j));
  return names;
}

constexpr int kCheckRows = 10;

YAML::Node Required(const YAML::Node& node, const std::string& key, const std::string& file) {
  const YAML::Node child = node[key];
  if (!child.IsDefined() || child.IsNull()) {
    throw InputError(file, node.IsDefined() ? node.Mark().line + 1 : 0, key, "missing field");
  }
  return child;
}

template <class T>
T As(const YAML::Node& node, const std::string& key, const std::string& file) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(file, node.Mark().line + 1, key, "wrong type: '" + (node.IsScalar() ? node.Scalar() : std::string("?")) + "'");
  }
}

}  // namespace

CompensationModel::~CompensationModel() = default;

void CompensationModel::TrainLearner() {
  std::shared_ptr<Regressor> regressor = CreatePerAxisRegressor(learner_, learner_params_);
  regressor->Train(X_, Y_, weighted_ ? w_ : Eigen::VectorXd());
  regressor_ = regressor;
}

CompensationModel CompensationModel::Fit(const ExperimentConfig& config, const PoseDataset& data) {
  if (config.residual_source != "calibration") {
    throw InputError(config.source, 0, "residuals.source",
                     "a bundle needs a kinematic model: use residuals.source: calibration");
  }
  CompensationModel m;
  m.robot_ = config.calibration.robot;
  const bool nominal = config.calibration.model == "none";
  std::shared_ptr<KinematicModel> model =
      CreateKinematicModel(nominal ? "dh" : config.calibration.model, RobotPreset(m.robot_));
  m.params_ = model->NominalParameters();
  if (!nominal) {
    CalibratorOptions options;
    options.loss = ParseLossSpec(config.calibration.loss);
    options.compute_covariance = false;
    options.compute_covariance = true;
    auto summary = std::make_shared<CalibrationSummary>(
        Calibrate(*model, data.q, data.measured, options));
    if (!summary->usable) throw std::runtime_error("calibration failed: " + summary->message);
    m.params_ = summary->parameters;
    m.calibration_ = summary;
    m.loss_ = config.calibration.loss;
  }
  m.model_ = model;
  const LearnerEntry& learner = config.learners.front();
  m.learner_ = learner.name;
  m.learner_params_ = learner.params;
  const Eigen::MatrixXd residuals = data.measured - model->Positions(m.params_, data.q);
  if (config.diffusion.enabled) {
    DiffusionOptions d;
    d.membership = config.diffusion.membership;
    d.skew = config.diffusion.skew;
    d.mu = config.diffusion.mu;
    d.samples = config.diffusion.samples;
    d.weights = config.diffusion.weights;
    d.printed_eq7 = config.diffusion.printed_eq7;
    d.plateau_fraction = config.diffusion.plateau_fraction;
    d.seed = config.seed;
    const EnhancedSet set = EnhanceTrainingSet(data.q, residuals, d);
    m.X_ = set.X;
    m.Y_ = set.Y;
    m.w_ = set.weights;
    m.weighted_ = d.weights;
  } else {
    m.X_ = data.q;
    m.Y_ = residuals;
    m.w_ = Eigen::VectorXd::Ones(data.q.rows());
  }
  m.weighted_ = m.weighted_ && CreateRegressor(m.learner_, m.learner_params_)->SupportsWeights();
  m.TrainLearner();
  return m;
}

void CompensationModel::Save(RunDirectory* run) const {
  YAML::Emitter out;
  internal::ConfigureEmitter(&out);
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << "idcal-bundle";
  out << YAML::Key << "version" << YAML::Value << kBundleFormatVersion;
  out << YAML::Key << "robot" << YAML::Value << robot_;
  out << YAML::Key << "num_joints" << YAML::Value << model_->NumJoints();
  out << YAML::Key << "kinematics" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "model" << YAML::Value << model_->Name();
  out << YAML::Key << "parameters" << YAML::Value << YAML::BeginSeq;
  for (int k = 0; k < model_->NumParameters(); ++k) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value
        << model_->Parameters()[k].name << YAML::Key << "value" << YAML::Value
        << internal::DoubleLiteral(params_(k)) << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  out << YAML::Key << "learner" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << learner_;
  out << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
  for (const auto& item : learner_params_.values()) {
    out << YAML::Key << item.first << YAML::Value;
    internal::EmitParamValue(item.second, &out);
  }
  out << YAML::EndMap;
  out << YAML::Key << "weighted" << YAML::Value << weighted_;
  out << YAML::EndMap;
  out << YAML::Key << "training_rows" << YAML::Value << static_cast<long long>(X_.rows());
  out << YAML::Key << "check_rows" << YAML::Value << std::min<long long>(kCheckRows, X_.rows());
  out << YAML::EndMap;
  run->WriteFile("bundle.yaml", std::string("# idcal model bundle; see compensation_model.h\n") +
                                    out.c_str() + "\n");

  const int n = model_->NumJoints();
  std::ostringstream training, check;
  for (const std::string& j : JointNames(n)) training << j << ",";
  training << "target_x,target_y,target_z,weight\n";
  for (Eigen::Index i = 0; i < X_.rows(); ++i) {
    for (int j = 0; j < n; ++j) training << Num(X_(i, j)) << ",";
    training << Num(Y_(i, 0)) << "," << Num(Y_(i, 1)) << "," << Num(Y_(i, 2)) << "," << Num(w_(i)) << "\n";
  }
  for (const std::string& j : JointNames(n)) check << j << ",";
  check << "compensated_x,compensated_y,compensated_z\n";
  const Eigen::Index rows = std::min<Eigen::Index>(kCheckRows, X_.rows());
  const Eigen::MatrixXd predicted = PredictCompensated(X_.topRows(rows));
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (int j = 0; j < n; ++j) check << Num(X_(i, j)) << ",";
    check << Num(predicted(i, 0)) << "," << Num(predicted(i, 1)) << "," << Num(predicted(i, 2)) << "\n";
  }
  if (calibration_ != nullptr) {
    CalibratorOptions options;
    options.loss = ParseLossSpec(loss_);
    run->WriteFile("calibration.yaml", CalibrationYaml(*model_, *calibration_, options));
  }
  run->WriteFile("training_set.csv", training.str());
  run->WriteFile("check.csv", check.str());
}

CompensationModel CompensationModel::Load(const std::string& directory) {
  const std::string file = directory + "/bundle.yaml";
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw InputError(file, 0, "", "cannot open bundle (is this a model directory from idcal fit?)");
  } catch (const YAML::ParserException& e) {
    throw InputError(file, e.mark.line + 1, "", std::string("YAML syntax error: ") + e.msg);
  }
  if (!root.IsMap()) throw InputError(file, 1, "", "not a bundle");
  if (As<std::string>(Required(root, "format", file), "format", file) != "idcal-bundle") {
    throw InputError(file, root["format"].Mark().line + 1, "format", "not an idcal bundle");
  }
  const int version = As<int>(Required(root, "version", file), "version", file);
  if (version != kBundleFormatVersion) {
    throw InputError(file, root["version"].Mark().line + 1, "version",
                     "bundle version " + std::to_string(version) + " (this idcal reads " +
                         std::to_string(kBundleFormatVersion) + ")");
  }
  CompensationModel m;
  m.robot_ = As<std::string>(Required(root, "robot", file), "robot", file);
  const YAML::Node kinematics = Required(root, "kinematics", file);
  const std::string model_name = As<std::string>(Required(kinematics, "model", file), "kinematics.model", file);
  std::shared_ptr<KinematicModel> model;
  try {
    model = CreateKinematicModel(model_name, RobotPreset(m.robot_));
  } catch (const InputError& e) {
    throw InputError(file, kinematics.Mark().line + 1, "kinematics.model", e.what());
  }
  const int joints = As<int>(Required(root, "num_joints", file), "num_joints", file);
  if (joints != model->NumJoints()) {
    throw InputError(file, root["num_joints"].Mark().line + 1, "num_joints", "does not match the robot");
  }
  const YAML::Node params = Required(kinematics, "parameters", file);
  if (!params.IsSequence() || static_cast<int>(params.size()) != model->NumParameters()) {
    throw InputError(file, params.Mark().line + 1, "kinematics.parameters",
                     "expected " + std::to_string(model->NumParameters()) + " parameters of model '" +
                         model_name + "'");
  }
  m.params_.resize(model->NumParameters());
  for (int k = 0; k < model->NumParameters(); ++k) {
    const std::string field = "kinematics.parameters[" + std::to_string(k) + "]";
    const std::string name = As<std::string>(Required(params[k], "name", file), field, file);
    if (name != model->Parameters()[k].name) {
      throw InputError(file, params[k].Mark().line + 1, field,
                       "parameter '" + name + "' where '" + model->Parameters()[k].name + "' belongs");
    }
    m.params_(k) = As<double>(Required(params[k], "value", file), field, file);
    if (!std::isfinite(m.params_(k))) throw InputError(file, params[k].Mark().line + 1, field, "not finite");
  }
  m.model_ = model;
  const YAML::Node learner = Required(root, "learner", file);
  m.learner_ = As<std::string>(Required(learner, "name", file), "learner.name", file);
  const YAML::Node learner_params = learner["params"];
  if (learner_params.IsDefined() && learner_params.IsMap()) {
    for (auto it = learner_params.begin(); it != learner_params.end(); ++it) {
      ParamValue value;
      std::string error;
      if (!internal::ScalarToParamValue(it->second, &value, &error)) {
        throw InputError(file, it->second.Mark().line + 1, "learner.params." + it->first.Scalar(), error);
      }
      m.learner_params_.Set(it->first.Scalar(), value);
    }
  }
  try {
    CreateRegressor(m.learner_, m.learner_params_);
  } catch (const InputError& e) {
    throw InputError(file, learner.Mark().line + 1, "learner", e.what());
  }
  m.weighted_ = As<bool>(Required(learner, "weighted", file), "learner.weighted", file);
  const long long training_rows = As<long long>(Required(root, "training_rows", file), "training_rows", file);
  const long long check_rows = As<long long>(Required(root, "check_rows", file), "check_rows", file);

  std::vector<std::string> training_header = JointNames(joints);
  for (const char* c : {"target_x", "target_y", "target_z", "weight"}) training_header.push_back(c);
  const NumericColumns training =
      ReadNumericColumns(directory + "/training_set.csv", training_header, /*exact_header=*/true);
  if (training.values.rows() != training_rows) {
    throw InputError(directory + "/training_set.csv", 0, "",
                     std::to_string(training.values.rows()) + " rows, bundle.yaml says " +
                         std::to_string(training_rows) + " (truncated?)");
  }
  m.X_ = training.values.leftCols(joints);
  m.Y_ = training.values.middleCols(joints, 3);
  m.w_ = training.values.col(joints + 3);
  std::vector<std::string> check_header = JointNames(joints);
  for (const char* c : {"compensated_x", "compensated_y", "compensated_z"}) check_header.push_back(c);
  const NumericColumns check =
      ReadNumericColumns(directory + "/check.csv", check_header, /*exact_header=*/true);
  if (check.values.rows() != check_rows || check_rows < 1) {
    throw InputError(directory + "/check.csv", 0, "", "wrong number of check rows (truncated?)");
  }
  m.TrainLearner();
  const Eigen::MatrixXd again = m.PredictCompensated(check.values.leftCols(joints));
  for (Eigen::Index i = 0; i < again.rows(); ++i) {
    for (int c = 0; c < 3; ++c) {
      if (again(i, c) != check.values(i, joints + c)) {
        throw InputError(directory + "/check.csv", static_cast<int>(i) + 2, check_header[joints + c],
                         "the re-fitted model predicts " + Num(again(i, c)) + ", the bundle recorded " +
                             Num(check.values(i, joints + c)) +
                             ": edited bundle, or made by a build whose learners compute differently");
      }
    }
  }
  return m;
}

CompensationPrediction CompensationModel::Predict(const Eigen::VectorXd& q) const {
  CompensationPrediction p;
  p.calibrated = model_->Position(params_, q);
  const Eigen::MatrixXd row = q.transpose();
  p.residual = regressor_->Predict(row).row(0).transpose();
  p.compensated = p.calibrated + p.residual;
  if (regressor_->HasVariance()) {
    p.has_stddev = true;
    p.residual_stddev = regressor_->PredictVariance(row).row(0).transpose().cwiseMax(0.0).cwiseSqrt();
  }
  return p;
}

Eigen::MatrixXd CompensationModel::PredictCompensated(const Eigen::MatrixXd& q) const {
  return model_->Positions(params_, q) + regressor_->Predict(q);
}

Eigen::VectorXd CompensationModel::SeedFor(const Eigen::Vector3d& target) const {
  const Eigen::MatrixXd positions = model_->Positions(params_, X_);
  Eigen::Index best = 0;
  (positions.rowwise() - target.transpose()).rowwise().squaredNorm().minCoeff(&best);
  return X_.row(best).transpose();
}

CompensationResult CompensationModel::Compensate(const Eigen::Vector3d& target,
                                                 const Eigen::VectorXd& seed,
                                                 const CompensateOptions& options) const {
  const int n = model_->NumJoints();
  CompensationResult result;
  result.q = seed;
  result.status = "not_converged";
  const auto predicted = [&](const Eigen::VectorXd& q) { return Predict(q).compensated; };
  for (int outer = 0; outer < options.max_outer_iterations; ++outer) {
    result.iterations = outer + 1;
    // Geometric target of this round: where the calibrated model must go so that, with the
    // residual predicted at the current joints, the robot lands on the target.
    const Eigen::Vector3d residual = Predict(result.q).residual;
    const Eigen::Vector3d goal = target - residual;
    for (int inner = 0; inner < options.max_inner_iterations; ++inner) {
      const Eigen::Vector3d error = goal - model_->Position(params_, result.q);
      if (error.norm() < 0.1 * options.tolerance_mm) break;
      // J_p_q by central differences (the models' autodiff is with respect to parameters).
      Eigen::MatrixXd J(3, n);
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd plus = result.q, minus = result.q;
        plus(j) += 1e-6;
        minus(j) -= 1e-6;
        J.col(j) = (model_->Position(params_, plus) - model_->Position(params_, minus)) / 2e-6;
      }
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
      if (svd.singularValues()(2) < 1e-6) {
        result.status = "singular";
        result.predicted = predicted(result.q);
        result.error_mm = (result.predicted - target).norm();
        result.nominal_target = model_->Position(model_->NominalParameters(), result.q);
        return result;
      }
      // Damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 e, the minimum-norm step.
      const Eigen::Matrix3d JJt = J * J.transpose() + options.damping * options.damping * Eigen::Matrix3d::Identity();
      Eigen::VectorXd step = J.transpose() * JJt.ldlt().solve(error);
      const double max_step = 0.2;  // rad
      if (step.cwiseAbs().maxCoeff() > max_step) step *= max_step / step.cwiseAbs().maxCoeff();
      result.q += step;
    }
    result.predicted = predicted(result.q);
    result.error_mm = (result.predicted - target).norm();
    if (result.error_mm <= options.tolerance_mm) {
      result.status = "ok";
      break;
    }
  }
  if (result.status != "ok") {
    const Eigen::Vector3d geometric_error = target - Predict(result.q).residual - model_->Position(params_, result.q);
    if (geometric_error.norm() > 1.0) result.status = "unreachable";
  }
  result.nominal_target = model_->Position(model_->NominalParameters(), result.q);
  return result;
}

}  // namespace idcal
