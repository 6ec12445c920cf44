// A compensation pipeline fitted on a training part only:
//   1. geometry: calibrate the configured kinematic error model on the training poses (or take
//      the nominal model: model "none"), or in "paper mode" (residuals from the data's columns)
//      use the data set's calibrated_* columns as the geometric prediction;
//   2. residuals e = p_meas - p_geometric of the training poses;
//   3. features of the training poses (the learner's `features`, joint angles by default);
//   4. ID-DE on the training (features, e) only, when enabled;
//   5. the residual learner (one copy per axis) on the enhanced set, with ID-DE weights when the
//      learner supports them.
// Prediction: p_compensated = p_geometric(q) + e_hat(features).
// Nothing of a test part is seen by Fit, so any split protocol built on it is leak-free. The same
// class is what `idcal run` evaluates and what a model bundle (compensation_model.h) saves and
// re-creates.
#ifndef IDCAL_PIPELINE_FITTED_PIPELINE_H_
#define IDCAL_PIPELINE_FITTED_PIPELINE_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "idcal/calibration/calibrator.h"
#include "idcal/calibration/registration.h"
#include "idcal/core/json_writer.h"
#include "idcal/data/dataset.h"
#include "idcal/kinematics/kinematic_model.h"
#include "idcal/pipeline/pipeline_config.h"
#include "idcal/regression/regressor.h"

namespace idcal {

// Positions [mm] for n poses.
struct PipelinePrediction {
  Eigen::MatrixXd geometric;    // n x 3: calibrated (or nominal) kinematics
  Eigen::MatrixXd residual;     // n x 3: predicted residual e_hat
  Eigen::MatrixXd compensated;  // n x 3: geometric + residual
};

// Stage 1 alone: the geometric prediction fitted on a training part.
//
// With data.frame: instrument the stage first registers instrument <- base and the tool on the
// training poses (RegisterNominal), then calibrates on them moved into the base frame; test poses
// are moved with the same registration (InBase), so nothing of a test part is seen. With
// base-frame data of several tool points or with orientation, a tool-only registration supplies
// the start of what the robot description lacks (further points, the tool's orientation); the
// robot's tool point is kept. Before calibrating, the mean nominal error is checked against
// calibration.max_nominal_error: a wrong tool point, robot, frame or unit is refused with the
// numbers (and, in the base frame, the tool point the poses suggest) instead of being calibrated
// into nonsense. Before anything, a measured coordinate that is not finite or beyond 1e6 mm is an
// input error at its line; after the registration so is one pose beyond
// calibration.max_pose_error (or a warning). After the calibration, outliers are reported, and
// rejected with calibration.reject_outliers.

// A training pose whose calibration residual stands out (robust z-score).
struct PoseOutlier {
  long long id = 0;
  int line = 0;             // source line of the pose
  double residual_mm = 0;   // |calibrated - measured| of tool point 1
  double z = 0;             // (residual - median) / (1.4826 MAD)
  bool rejected = false;    // dropped by calibration.reject_outliers
};

// [{id, line, residual_mm, z, rejected}, ...] (largest z first).
JsonValue OutliersJson(const std::vector<PoseOutlier>& outliers);
// "pose 12 (line 14): 20.1 mm, z 8.3, rejected; ..." for messages.
std::string OutliersText(const std::vector<PoseOutlier>& outliers);

class GeometricStage {
 public:
  // Calibrates (or takes the nominal model, or paper mode) on `train`. Throws InputError on data
  // the mode cannot use or an implausible nominal error, and std::runtime_error when the
  // calibration is not usable.
  static GeometricStage Fit(const PipelineConfig& config, const PoseDataset& train);
  // What Fit checks before it calibrates (the registration and the nominal error), alone: the
  // InputError Fit would throw for these data.
  static void CheckData(const PipelineConfig& config, const PoseDataset& train);
  // The stage with parameters identified before (a bundle's): a model of `layout` and, for
  // instrument-frame data, the registration. Throws InputError when the number of parameters
  // does not match the configured model.
  static GeometricStage FromParameters(const PipelineConfig& config,
                                       const Eigen::VectorXd& parameters,
                                       const MeasurementLayout& layout = {},
                                       const Registration* registration = nullptr);

  // The poses of `data` with their measurements in the base frame (moved with the registration
  // for instrument-frame data; unchanged otherwise).
  PoseDataset InBase(const PoseDataset& data) const;
  // n x 3 positions [mm, base frame] for the poses of `data` (paper mode: its calibrated_*
  // columns).
  Eigen::MatrixXd Positions(const PoseDataset& data) const;
  // InBase(data).measured - Positions(data).
  Eigen::MatrixXd Residuals(const PoseDataset& data) const;
  // The uncompensated robot [mm, base frame]: the data's nominal_* columns (base-frame data that
  // have them: the authors' nominal model), else the nominal kinematics with the registered tool.
  Eigen::MatrixXd NominalPositions(const PoseDataset& data) const;

  // Null in paper mode.
  const KinematicModel* model() const { return model_.get(); }
  // The nominal robot as registered (DH model at its nominal parameters); null in paper mode.
  const KinematicModel* nominal_model() const { return nominal_model_.get(); }
  const Eigen::VectorXd& parameters() const { return params_; }
  // Null unless this stage was calibrated by Fit.
  const CalibrationSummary* calibration() const { return calibration_.get(); }
  // Training poses beyond calibration.outlier_threshold after the calibration (largest z
  // first), the rejected ones included.
  const std::vector<PoseOutlier>& outliers() const { return outliers_; }
  // Ids of the training poses calibration.reject_outliers dropped (the learner skips them too).
  const std::vector<long long>& rejected() const { return rejected_; }
  // Null unless Fit ran a term selection (calibration.selection); the model has its terms.
  const TermSelectionResult* selection() const { return selection_.get(); }
  // Null unless a registration was made (or restored).
  const Registration* registration() const { return registration_.get(); }
  PoseFrame frame() const { return frame_; }
  // Things a user should know about the fit (a tool point far from the robot file's, ...).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  static GeometricStage Fit(const PipelineConfig& config, const PoseDataset& train, bool calibrate);

  ResidualSource source_ = ResidualSource::kCalibration;
  PoseFrame frame_ = PoseFrame::kBase;
  std::shared_ptr<const KinematicModel> model_, nominal_model_;
  Eigen::VectorXd params_;
  std::shared_ptr<const CalibrationSummary> calibration_;
  std::shared_ptr<const Registration> registration_;
  std::shared_ptr<const TermSelectionResult> selection_;
  std::vector<PoseOutlier> outliers_;
  std::vector<long long> rejected_;
  std::vector<std::string> warnings_;
};

class FittedPipeline {
 public:
  // Fits every stage on `train` only. Throws InputError on bad configuration or data that the
  // pipeline needs but lacks.
  static FittedPipeline Fit(const PipelineConfig& config, const PoseDataset& train);
  // The same with a geometric stage already fitted on `train` (shared across learners and
  // ablation settings that only differ after stage 1, or restored from a bundle).
  static FittedPipeline FitWithGeometry(const PipelineConfig& config, const PoseDataset& train,
                                        GeometricStage geometry);

  // Predictions for the poses of `data` (its q and the columns the features need; in paper mode
  // also its calibrated_* columns).
  PipelinePrediction Predict(const PoseDataset& data) const;
  // The learner's input features of `data`.
  Eigen::MatrixXd Features(const PoseDataset& data) const;

  // The configuration as fitted: a term selection's choice replaces calibration.selection by
  // the terms and prior weight it chose (what a bundle stores and re-creates).
  const PipelineConfig& config() const { return config_; }
  const GeometricStage& geometry() const { return geometry_; }
  const Regressor& learner() const { return *learner_; }
  // Rows the learner was trained on (real + virtual).
  int training_rows() const { return training_rows_; }

 private:
  FittedPipeline() = default;

  PipelineConfig config_;
  GeometricStage geometry_;
  std::shared_ptr<Regressor> learner_;
  int training_rows_ = 0;
};

// The learner a pipeline trains: per-axis copies of CreateRegressor(learner.name, learner.params),
// or of axis_params[k] on axis k when the configuration has them (per-axis tuning).
std::unique_ptr<Regressor> MakePipelineLearner(const PipelineConfig& config, int num_axes = 3);

// Trains `learner` on (X, Y), enhanced by ID-DE first when the configuration enables it; the
// weights go to the learner only when it supports them (and diffusion.weights is on). Returns the
// number of training rows used.
int TrainWithDiffusion(const PipelineConfig& config, const Eigen::MatrixXd& X,
                       const Eigen::MatrixXd& Y, Regressor* learner);

// The features a pipeline's learner sees for `data`.
Eigen::MatrixXd PipelineFeatures(const PipelineConfig& config, const PoseDataset& data);

}  // namespace idcal

#endif  // IDCAL_PIPELINE_FITTED_PIPELINE_H_
