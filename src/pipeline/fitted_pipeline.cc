#include "idcal/pipeline/fitted_pipeline.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace idcal {

FittedPipeline FittedPipeline::Fit(const PipelineConfig& config, const PoseDataset& train) {
  return FitWithGeometry(config, train, GeometricFit::Fit(config.Geometry(), train));
}

FittedPipeline FittedPipeline::FitWithGeometry(const PipelineConfig& config,
                                               const PoseDataset& train, GeometricFit geometry,
                                               const EnhancedSet* extra) {
  FittedPipeline fitted;
  fitted.config_ = config;
  fitted.config_.calibration = geometry.resolved();
  fitted.geometry_ = std::move(geometry);
  const std::vector<long long>& rejected = fitted.geometry_.rejected();
  std::vector<int> rows;
  for (int i = 0; i < train.NumPoses(); ++i) {
    if (std::find(rejected.begin(), rejected.end(), train.ids[i]) == rejected.end()) {
      rows.push_back(i);
    }
  }
  const PoseDataset learn = rejected.empty() ? train : train.Subset(rows);
  fitted.learner_ = LearnerStage::Fit(config, LearnerStage::Features(config, learn),
                                      fitted.geometry_.Residuals(learn), extra);
  return fitted;
}

Eigen::MatrixXd FittedPipeline::Features(const PoseDataset& data) const {
  return LearnerStage::Features(config_, data);
}

PipelinePrediction FittedPipeline::Predict(const PoseDataset& data) const {
  PipelinePrediction out;
  out.geometric = geometry_.Positions(data);
  out.residual = learner_.Predict(Features(data));
  out.compensated = out.geometric + out.residual;
  return out;
}

}  // namespace idcal
