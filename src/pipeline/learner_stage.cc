#include "idcal/pipeline/learner_stage.h"

#include <memory>
#include <string>
#include <vector>

#include "idcal/core/error.h"
#include "idcal/pipeline/feature_transform.h"
#include "idcal/regression/per_axis_regressor.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {
namespace {

// The residual of a dropped learner: 0 on every axis.
class ZeroResidual final : public Regressor {
 public:
  explicit ZeroResidual(int num_axes) : num_axes_(num_axes) {}
  void Train(const Eigen::MatrixXd& X, const Eigen::MatrixXd&, const Eigen::VectorXd&) override {
    num_inputs_ = static_cast<int>(X.cols());
  }
  Eigen::MatrixXd Predict(const Eigen::MatrixXd& X) const override {
    return Eigen::MatrixXd::Zero(X.rows(), num_axes_);
  }
  std::string Name() const override { return "none (dropped by stacking)"; }
  std::unique_ptr<Regressor> Clone() const override {
    return std::make_unique<ZeroResidual>(num_axes_);
  }
  bool IsTrained() const override { return true; }
  int NumInputs() const override { return num_inputs_; }
  int NumOutputs() const override { return num_axes_; }

 private:
  int num_axes_ = 3, num_inputs_ = 0;
};

}  // namespace

LearnerStage LearnerStage::Dropped(int num_axes) {
  LearnerStage stage;
  stage.learner_ = std::make_shared<ZeroResidual>(num_axes);
  stage.dropped_ = true;
  return stage;
}

std::unique_ptr<Regressor> LearnerStage::MakeLearner(const PipelineConfig& config, int num_axes) {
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

Eigen::MatrixXd LearnerStage::Features(const PipelineConfig& config, const PoseDataset& data) {
  const RobotGeometry robot = config.calibration.Robot();
  FeatureContext context;
  context.robot = &robot;
  return ComputeFeatures(config.learner.features, data, context);
}

LearnerStage LearnerStage::Fit(const PipelineConfig& config, const Eigen::MatrixXd& X,
                               const Eigen::MatrixXd& Y, const EnhancedSet* extra) {
  LearnerStage stage;
  stage.learner_ = MakeLearner(config, static_cast<int>(Y.cols()));
  if (!config.diffusion.enabled) {
    stage.learner_->Train(X, Y);
    stage.training_rows_ = static_cast<int>(X.rows());
    return stage;
  }
  const bool weighted = config.diffusion.options.weights && stage.learner_->SupportsWeights();
  const auto train = [&](const Eigen::MatrixXd& rows_X, const Eigen::MatrixXd& rows_Y,
                         const Eigen::VectorXd& weights) {
    stage.learner_->Train(rows_X, rows_Y, weighted ? weights : Eigen::VectorXd());
    stage.training_rows_ = static_cast<int>(rows_X.rows());
  };
  if (extra == nullptr) {
    if (X.rows() < 2) {
      throw InputError("ID-DE (diffusion.enabled) needs at least 2 training poses, got " +
                       std::to_string(X.rows()) + ": measure more poses or disable it");
    }
    DiffusionOptions options = config.diffusion.options;
    options.seed = config.seed;
    // The set made from (X, Y) starts with exactly these rows at weight 1: train on it as it is.
    const EnhancedSet own = EnhanceTrainingSet(X, Y, options);
    train(own.X, own.Y, own.weights);
    return stage;
  }
  // The real rows, then the virtual rows of the given set.
  const Eigen::Index virtual_rows = extra->NumRows() - extra->num_real;
  Eigen::MatrixXd rows_X(X.rows() + virtual_rows, X.cols());
  Eigen::MatrixXd rows_Y(rows_X.rows(), Y.cols());
  Eigen::VectorXd weights(rows_X.rows());
  rows_X << X, extra->X.bottomRows(virtual_rows);
  rows_Y << Y, extra->Y.bottomRows(virtual_rows);
  weights << Eigen::VectorXd::Ones(X.rows()), extra->weights.tail(virtual_rows);
  train(rows_X, rows_Y, weights);
  return stage;
}

}  // namespace idcal
