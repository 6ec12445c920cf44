// The whole compensation chain, fitted on a training part only:
//   1. geometry: calibrate a kinematic error model on the training poses (or take the nominal
//      model: model "none"), or in "paper mode" (residuals from the data's columns) use the data
//      set's calibrated_* columns as the geometric prediction;
//   2. residuals e = p_meas - p_geometric of the training poses;
//   3. ID-DE on the training (q, e) only, when enabled;
//   4. the residual learner (one copy per axis) on the enhanced set, with ID-DE weights when the
//      learner supports them;
//   prediction: p_compensated = p_geometric(q) + e_hat(q).
// Nothing of a test part is seen by Fit, so any split protocol built on it is leak-free.
#ifndef IDCAL_EVALUATION_RESIDUAL_PIPELINE_H_
#define IDCAL_EVALUATION_RESIDUAL_PIPELINE_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "idcal/calibration/calibrator.h"
#include "idcal/core/params.h"
#include "idcal/data/dataset.h"
#include "idcal/diffusion/diffusion_enhancer.h"
#include "idcal/kinematics/kinematic_model.h"
#include "idcal/regression/regressor.h"

namespace idcal {

enum class ResidualSource {
  kCalibration,  // e = p_meas - FK_calibrated(q), calibrated on the training part
  kColumns       // the data set's residual_* / calibrated_* columns ("paper mode"; the authors
                 // fitted them on all 80 poses, so test poses took part in that fit)
};
const char* ResidualSourceToString(ResidualSource source);

struct PipelineConfig {
  // Kinematic error model ("dh", "mdh", "poe", "cpc", "mcpc") or "none" (nominal kinematics).
  std::string geometric_model = "mcpc";
  std::string robot = "ur10";
  CalibratorOptions calibrator;
  ResidualSource residuals = ResidualSource::kCalibration;
  bool diffusion_enabled = true;
  DiffusionOptions diffusion;
  // Per-axis learner: name and parameters (CreateRegressor), the same for each axis unless
  // axis_params is non-empty (one map per axis, from per-axis tuning).
  std::string learner = "gbdt";
  ParamMap learner_params;
  std::vector<ParamMap> axis_params;

  // Throws InputError on an unknown model, robot or learner, or bad learner / diffusion options.
  void Validate() const;
};

// Positions [mm] for n poses.
struct PipelinePrediction {
  Eigen::MatrixXd geometric;    // n x 3: calibrated (or nominal) kinematics
  Eigen::MatrixXd residual;     // n x 3: predicted residual e_hat
  Eigen::MatrixXd compensated;  // n x 3: geometric + residual
};

// Stage 1 alone: the geometric prediction fitted on a training part.
class GeometricStage {
 public:
  static GeometricStage Fit(const PipelineConfig& config, const PoseDataset& train);
  // n x 3 positions for the poses of `data` (paper mode: its calibrated_* columns).
  Eigen::MatrixXd Positions(const PoseDataset& data) const;
  // p_meas - Positions(data).
  Eigen::MatrixXd Residuals(const PoseDataset& data) const;

  const KinematicModel* model() const { return model_.get(); }
  const Eigen::VectorXd& parameters() const { return params_; }
  const CalibrationSummary* calibration() const { return calibration_.get(); }

 private:
  ResidualSource source_ = ResidualSource::kCalibration;
  std::shared_ptr<const KinematicModel> model_;  // null in paper mode
  Eigen::VectorXd params_;
  std::shared_ptr<const CalibrationSummary> calibration_;
};

// Positions of the uncompensated robot: the data set's nominal_* columns when it has them (the
// authors' nominal model), else the robot preset's nominal DH kinematics.
Eigen::MatrixXd NominalPositions(const PoseDataset& data, const std::string& robot);

class FittedPipeline {
 public:
  // Fits every stage on `train` only. Throws InputError on bad configuration or data that the
  // mode needs but lacks (paper mode without residual columns).
  static FittedPipeline Fit(const PipelineConfig& config, const PoseDataset& train);
  // The same with a geometric stage already fitted on `train` (shared across learners and
  // ablation settings that only differ after stage 1).
  static FittedPipeline FitWithGeometry(const PipelineConfig& config, const PoseDataset& train,
                                        GeometricStage geometry);

  // Predictions for the poses of `data` (its q; in paper mode also its calibrated_* columns).
  PipelinePrediction Predict(const PoseDataset& data) const;
  // Geometric prediction alone.
  Eigen::MatrixXd GeometricPositions(const PoseDataset& data) const;
  // The residuals the learner aims at for `data`: p_meas - geometric.
  Eigen::MatrixXd TargetResiduals(const PoseDataset& data) const;

  const PipelineConfig& config() const { return config_; }
  const GeometricStage& geometry() const { return geometry_; }
  const Regressor& learner() const { return *learner_; }
  // Rows the learner was trained on (real + virtual).
  int training_rows() const { return training_rows_; }

  FittedPipeline(FittedPipeline&&) = default;
  FittedPipeline& operator=(FittedPipeline&&) = default;

 private:
  FittedPipeline() = default;

  PipelineConfig config_;
  GeometricStage geometry_;
  std::unique_ptr<Regressor> learner_;
  int training_rows_ = 0;
};

// The learner the pipeline trains: per-axis copies of CreateRegressor(learner, params) (or of the
// per-axis maps). Exposed for tuners that fit learners on prepared residuals.
std::unique_ptr<Regressor> MakePipelineLearner(const PipelineConfig& config, int num_axes = 3);

// Trains `learner` on (X, Y), enhanced by ID-DE first when config.diffusion_enabled; the weights
// go to the learner only when it supports them (and diffusion.weights is on). Returns the number
// of training rows used.
int TrainWithDiffusion(const PipelineConfig& config, const Eigen::MatrixXd& X,
                       const Eigen::MatrixXd& Y, Regressor* learner);

}  // namespace idcal

#endif  // IDCAL_EVALUATION_RESIDUAL_PIPELINE_H_
