// Compensation: the joint command whose predicted true position reaches a Cartesian target.
#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "idcal/pipeline/compensation_model.h"

namespace idcal {
namespace {

// q moved into the robot's joint limits: a joint beyond a limit turns by a full revolution when
// that brings it inside (the same pose), otherwise it stops at the limit.
void KeepWithinLimits(const RobotGeometry& robot, Eigen::VectorXd* q) {
  for (int j = 0; j < robot.NumJoints(); ++j) {
    double& v = (*q)(j);
    if (v > robot.upper[j] && v - 2 * M_PI >= robot.lower[j]) v -= 2 * M_PI;
    if (v < robot.lower[j] && v + 2 * M_PI <= robot.upper[j]) v += 2 * M_PI;
    v = std::min(std::max(v, robot.lower[j]), robot.upper[j]);
  }
}

}  // namespace

CompensationResult CompensationModel::Compensate(const Eigen::Vector3d& target,
                                                 const Eigen::VectorXd& seed,
                                                 const CompensateOptions& options) const {
  const KinematicModel& model = kinematic_model();
  const Eigen::VectorXd& params = parameters();
  const int n = model.NumJoints();
  const RobotGeometry& robot = robot_geometry();
  CompensationResult result;
  result.q = seed;
  KeepWithinLimits(robot, &result.q);
  result.status = "not_converged";
  // The prediction at the current q, and how far it is from the target. A round starts from the
  // one the previous round ended with.
  const auto predict_at_q = [&] {
    result.prediction = Predict(result.q);
    result.error_mm = (result.prediction.compensated - target).norm();
  };
  predict_at_q();
  for (int outer = 0; outer < options.max_outer_iterations; ++outer) {
    result.iterations = outer + 1;
    // Geometric target of this round: where the calibrated model must go so that, with the
    // residual predicted at the current joints, the robot lands on the target.
    const Eigen::Vector3d goal = target - result.prediction.residual;
    for (int inner = 0; inner < options.max_inner_iterations; ++inner) {
      const Eigen::Vector3d error = goal - model.Position(params, result.q);
      if (error.norm() < 0.1 * options.tolerance_mm) break;
      // J_p_q by central differences (the models' autodiff is with respect to parameters).
      Eigen::MatrixXd J(3, n);
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd plus = result.q, minus = result.q;
        plus(j) += 1e-6;
        minus(j) -= 1e-6;
        J.col(j) = (model.Position(params, plus) - model.Position(params, minus)) / 2e-6;
      }
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
      if (svd.singularValues()(2) < 1e-6) {
        result.status = "singular";
        predict_at_q();
        result.nominal_target = model.Position(model.NominalParameters(), result.q);
        return result;
      }
      // Damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 e, the minimum-norm step.
      const Eigen::Matrix3d JJt =
          J * J.transpose() + options.damping * options.damping * Eigen::Matrix3d::Identity();
      Eigen::VectorXd step = J.transpose() * JJt.ldlt().solve(error);
      const double max_step = 0.2;  // rad
      if (step.cwiseAbs().maxCoeff() > max_step) step *= max_step / step.cwiseAbs().maxCoeff();
      result.q += step;
      KeepWithinLimits(robot, &result.q);
    }
    predict_at_q();
    if (result.error_mm <= options.tolerance_mm && robot.JointOutsideLimits(result.q) < 0) {
      result.status = "ok";
      break;
    }
  }
  if (result.status != "ok") {
    const Eigen::Vector3d geometric_error =
        target - result.prediction.residual - model.Position(params, result.q);
    if (geometric_error.norm() > 1.0) result.status = "unreachable";
  }
  result.nominal_target = model.Position(model.NominalParameters(), result.q);
  return result;
}

}  // namespace idcal
