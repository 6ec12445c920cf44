// A fitted compensation model — calibrated kinematics plus the residual learner — that can be
// saved as a bundle directory, loaded elsewhere, and used on the robot:
//   predicted true position  p(q) = FK_calibrated(q) + e_hat(q)
//   compensation             the joint command q whose predicted true position reaches a target.
//
// Bundle format (version 1), one directory:
//   calibration.yaml    the geometric calibration, as `idcal calibrate` writes it (for people;
//                       the loader reads bundle.yaml)
//   bundle.yaml         format, version, robot, kinematic model and every identified parameter
//                       (17 significant digits), learner name and parameters, whether ID-DE weights
//                       were used, row counts
//   training_set.csv    the (ID-DE enhanced) training set the learner was fitted on: q1..qn,
//                       target_x/y/z (residual, mm), weight
//   check.csv           q and the compensated prediction of the first training poses at save time
//   config.resolved.yaml, provenance.json   how the bundle was made
// Loading re-fits the learner on training_set.csv (every learner is deterministic for its seed)
// and then requires check.csv to be reproduced bit for bit: a bundle edited, truncated, or made by
// a build whose learners compute differently is rejected instead of silently predicting something
// else. Every field is checked; problems are InputError naming the file and field.
#ifndef IDCAL_EXPERIMENT_COMPENSATION_MODEL_H_
#define IDCAL_EXPERIMENT_COMPENSATION_MODEL_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "idcal/core/params.h"
#include "idcal/data/dataset.h"
#include "idcal/experiment/experiment_config.h"
#include "idcal/kinematics/kinematic_model.h"
#include "idcal/regression/regressor.h"

namespace idcal {

class RunDirectory;
struct CalibrationSummary;

constexpr int kBundleFormatVersion = 1;

struct CompensationPrediction {
  Eigen::Vector3d calibrated;   // FK of the calibrated model [mm]
  Eigen::Vector3d residual;     // predicted residual e_hat [mm]
  Eigen::Vector3d compensated;  // calibrated + residual: where the robot is predicted to be
  bool has_stddev = false;      // learners with a predictive variance (gpr)
  Eigen::Vector3d residual_stddev = Eigen::Vector3d::Zero();
};

struct CompensateOptions {
  double tolerance_mm = 1e-3;  // |p(q) - target| to reach
  int max_outer_iterations = 50;   // fixed-point rounds on the residual model
  int max_inner_iterations = 100;  // damped least-squares IK steps per round
  double damping = 1e-3;           // DLS damping (mm per rad)
};

struct CompensationResult {
  Eigen::VectorXd q;                  // the joint command [rad]
  Eigen::Vector3d predicted;          // p(q) [mm]
  double error_mm = 0;                // |p(q) - target|
  int iterations = 0;                 // fixed-point rounds used
  std::string status;                 // "ok" | "not_converged" | "singular" | "unreachable"
  Eigen::Vector3d nominal_target;     // FK_nominal(q): the Cartesian target to send to a
                                      // controller that uses nominal kinematics
};

class CompensationModel {
 public:
  // Fits the config's pipeline (its first learner, ID-DE as configured) on every pose of `data`.
  // Needs residuals.source: calibration (a model is required to predict anything).
  static CompensationModel Fit(const ExperimentConfig& config, const PoseDataset& data);
  // Loads and verifies a bundle directory. Throws InputError naming the file and field.
  static CompensationModel Load(const std::string& directory);
  // Writes bundle.yaml, training_set.csv and check.csv into `run` (the caller adds the config and
  // provenance and commits).
  void Save(RunDirectory* run) const;

  CompensationPrediction Predict(const Eigen::VectorXd& q) const;
  // Compensated positions of many poses (m x n joints -> m x 3).
  Eigen::MatrixXd PredictCompensated(const Eigen::MatrixXd& q) const;

  // The joint command whose predicted true position reaches `target`, starting from `seed`:
  // damped least-squares IK on the calibrated model towards target - e_hat(q), repeated until
  // p(q) is within the tolerance (fixed point on the residual model).
  CompensationResult Compensate(const Eigen::Vector3d& target, const Eigen::VectorXd& seed,
                                const CompensateOptions& options = {}) const;
  // A seed for a target: the training pose whose calibrated position is nearest to it.
  Eigen::VectorXd SeedFor(const Eigen::Vector3d& target) const;

  const KinematicModel& kinematic_model() const { return *model_; }
  const Eigen::VectorXd& parameters() const { return params_; }
  const std::string& robot() const { return robot_; }
  const std::string& learner_name() const { return learner_; }
  int NumJoints() const { return model_->NumJoints(); }

  CompensationModel(CompensationModel&&) = default;
  CompensationModel& operator=(CompensationModel&&) = default;
  ~CompensationModel();

 private:
  CompensationModel() = default;
  void TrainLearner();

  std::string robot_;
  std::shared_ptr<const KinematicModel> model_;
  Eigen::VectorXd params_;
  std::string learner_;
  ParamMap learner_params_;
  bool weighted_ = false;
  Eigen::MatrixXd X_, Y_;  // training set of the learner
  Eigen::VectorXd w_;
  std::shared_ptr<Regressor> regressor_;
  std::shared_ptr<const CalibrationSummary> calibration_;  // set by Fit, not by Load
  std::string loss_ = "none";
};

}  // namespace idcal

#endif  // IDCAL_EXPERIMENT_COMPENSATION_MODEL_H_
