// Stage 2 of a pipeline, the one path from training poses to a residual learner:
//   features of the poses (the learner's `features`) -> ID-DE (when enabled) -> one copy of the
//   learner per residual axis (or per-axis settings chosen by per-axis tuning).
// Every caller trains its learner through LearnerStage::Fit: a fitted pipeline, the inner
// cross-validation of tuning, the leaky ablation. The leaky ablation differs from the leak-free
// path only in the EnhancedSet it passes (virtual rows made from every pose, test poses included).
#ifndef IDCAL_PIPELINE_LEARNER_STAGE_H_
#define IDCAL_PIPELINE_LEARNER_STAGE_H_

#include <memory>

#include <Eigen/Core>

#include "idcal/data/dataset.h"
#include "idcal/diffusion/diffusion_enhancer.h"
#include "idcal/pipeline/pipeline_config.h"
#include "idcal/regression/regressor.h"

namespace idcal {

class LearnerStage {
 public:
  // Trains the configured learner on (X, Y): the features and residual targets of the training
  // poses. With diffusion.enabled the training rows are (X, Y) followed by ID-DE's virtual rows:
  // those of `extra` when given, else those EnhanceTrainingSet makes from (X, Y) with
  // diffusion.* and the configuration's seed. Real rows weigh 1, virtual rows their membership
  // value when the learner supports weights and diffusion.weights is on (all 1 otherwise).
  // Throws InputError when ID-DE has fewer than 2 poses to diffuse, or per-axis settings do not
  // match the axes of Y.
  static LearnerStage Fit(const PipelineConfig& config, const Eigen::MatrixXd& X,
                          const Eigen::MatrixXd& Y, const EnhancedSet* extra = nullptr);

  // A stage whose residual is 0 on `num_axes` axes: a learner dropped by stacking (drop, or auto
  // when its inner CV did not beat the geometry alone).
  static LearnerStage Dropped(int num_axes);

  // The learner's input features of `data` (config.learner.features).
  static Eigen::MatrixXd Features(const PipelineConfig& config, const PoseDataset& data);
  // The untrained learner: per-axis copies of CreateRegressor(learner.name, learner.params), or
  // of axis_params[k] on axis k when the configuration has them (per-axis tuning).
  static std::unique_ptr<Regressor> MakeLearner(const PipelineConfig& config, int num_axes = 3);

  // The predicted residuals of feature rows X.
  Eigen::MatrixXd Predict(const Eigen::MatrixXd& X) const { return learner_->Predict(X); }
  const Regressor& learner() const { return *learner_; }
  // Rows the learner was trained on (real + virtual).
  int training_rows() const { return training_rows_; }
  bool dropped() const { return dropped_; }

 private:
  std::shared_ptr<Regressor> learner_;
  int training_rows_ = 0;
  bool dropped_ = false;
};

}  // namespace idcal

#endif  // IDCAL_PIPELINE_LEARNER_STAGE_H_
