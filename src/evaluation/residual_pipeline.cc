#include "idcal/evaluation/residual_pipeline.h"

#include "idcal/core/error.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/regression/pipeline.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {

const char* ResidualSourceToString(ResidualSource source) {
  return source == ResidualSource::kCalibration ? "calibration" : "columns";
}

void PipelineConfig::Validate() const {
  if (residuals == ResidualSource::kCalibration && geometric_model != "none") {
    CreateKinematicModel(geometric_model, RobotPreset(robot));
  }
  std::string error;
  if (!calibrator.IsValid(&error)) throw InputError("calibration: " + error);
  if (diffusion_enabled && !diffusion.IsValid(&error)) throw InputError(error);
  MakePipelineLearner(*this);
}

std::unique_ptr<Regressor> MakePipelineLearner(const PipelineConfig& config, int num_axes) {
  if (config.axis_params.empty()) return CreatePerAxisRegressor(config.learner, config.learner_params);
  if (static_cast<int>(config.axis_params.size()) != num_axes) {
    throw InputError("learner '" + config.learner + "': " +
                     std::to_string(config.axis_params.size()) + " per-axis settings for " +
                     std::to_string(num_axes) + " axes");
  }
  std::vector<std::unique_ptr<Regressor>> axes;
  for (const ParamMap& params : config.axis_params) axes.push_back(CreateRegressor(config.learner, params));
  return std::make_unique<PerAxisRegressor>(std::move(axes));
}

int TrainWithDiffusion(const PipelineConfig& config, const Eigen::MatrixXd& X,
                       const Eigen::MatrixXd& Y, Regressor* learner) {
  if (!config.diffusion_enabled) {
    learner->Train(X, Y);
    return static_cast<int>(X.rows());
  }
  const EnhancedSet set = EnhanceTrainingSet(X, Y, config.diffusion);
  const bool weighted = config.diffusion.weights && learner->SupportsWeights();
  learner->Train(set.X, set.Y, weighted ? set.weights : Eigen::VectorXd());
  return set.NumRows();
}

GeometricStage GeometricStage::Fit(const PipelineConfig& config, const PoseDataset& train) {
  GeometricStage stage;
  stage.source_ = config.residuals;
  if (config.residuals == ResidualSource::kColumns) {
    if (!train.residual || !train.calibrated) {
      throw InputError(train.source, 1, "residual_x",
                       "residuals: columns needs the residual_* and calibrated_* columns");
    }
    return stage;
  }
  const RobotGeometry robot = RobotPreset(config.robot);
  if (train.NumJoints() != robot.NumJoints()) {
    throw InputError(train.source, 1, "q", "data have " + std::to_string(train.NumJoints()) +
                                               " joints, robot '" + config.robot + "' has " +
                                               std::to_string(robot.NumJoints()));
  }
  const bool nominal = config.geometric_model == "none";
  std::shared_ptr<KinematicModel> model =
      CreateKinematicModel(nominal ? "dh" : config.geometric_model, robot);
  stage.params_ = model->NominalParameters();
  if (!nominal) {
    auto summary = std::make_shared<CalibrationSummary>(
        Calibrate(*model, train.q, train.measured, config.calibrator));
    if (!summary->usable) {
      throw std::runtime_error("geometric calibration failed: " + summary->message);
    }
    stage.params_ = summary->parameters;
    stage.calibration_ = summary;
  }
  stage.model_ = model;
  return stage;
}

Eigen::MatrixXd GeometricStage::Positions(const PoseDataset& data) const {
  if (source_ == ResidualSource::kColumns) {
    if (!data.calibrated) {
      throw InputError(data.source, 1, "calibrated_x", "paper mode needs the calibrated_* columns");
    }
    return *data.calibrated;
  }
  return model_->Positions(params_, data.q);
}

Eigen::MatrixXd GeometricStage::Residuals(const PoseDataset& data) const {
  return data.measured - Positions(data);
}

Eigen::MatrixXd NominalPositions(const PoseDataset& data, const std::string& robot) {
  if (data.nominal) return *data.nominal;
  const std::unique_ptr<KinematicModel> model = CreateKinematicModel("dh", RobotPreset(robot));
  return model->Positions(model->NominalParameters(), data.q);
}

FittedPipeline FittedPipeline::Fit(const PipelineConfig& config, const PoseDataset& train) {
  return FitWithGeometry(config, train, GeometricStage::Fit(config, train));
}

FittedPipeline FittedPipeline::FitWithGeometry(const PipelineConfig& config,
                                               const PoseDataset& train, GeometricStage geometry) {
  FittedPipeline fitted;
  fitted.config_ = config;
  fitted.geometry_ = std::move(geometry);
  fitted.learner_ = MakePipelineLearner(config);
  fitted.training_rows_ = TrainWithDiffusion(config, train.q, fitted.geometry_.Residuals(train),
                                             fitted.learner_.get());
  return fitted;
}

Eigen::MatrixXd FittedPipeline::GeometricPositions(const PoseDataset& data) const {
  return geometry_.Positions(data);
}

Eigen::MatrixXd FittedPipeline::TargetResiduals(const PoseDataset& data) const {
  return geometry_.Residuals(data);
}

PipelinePrediction FittedPipeline::Predict(const PoseDataset& data) const {
  PipelinePrediction out;
  out.geometric = GeometricPositions(data);
  out.residual = learner_->Predict(data.q);
  out.compensated = out.geometric + out.residual;
  return out;
}

}  // namespace idcal
