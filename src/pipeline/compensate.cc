// Compensation: the joint command whose predicted true position reaches a Cartesian target, and
// (orientation: keep) whose calibrated tool orientation reaches a target orientation.
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "idcal/pipeline/compensation_model.h"

namespace idcal {
namespace {

// q moved into the robot's joint limits: a joint beyond a limit turns by a full revolution when
// that brings it inside (the same pose), otherwise it stops at the limit.
void KeepWithinLimits(const RobotGeometry& robot, Eigen::VectorXd* q) {
  for (int j = 0; j < robot.NumJoints(); ++j) {
    double& v = (*q)(j);
    const double lo = robot.LowerLimit(j), hi = robot.UpperLimit(j);
    if (v > hi && v - 2 * M_PI >= lo) v -= 2 * M_PI;
    if (v < lo && v + 2 * M_PI <= hi) v += 2 * M_PI;
    v = std::min(std::max(v, lo), hi);
  }
}

// The rotation vector of a * b^T (the rotation taking b to a, base frame) [rad].
Eigen::Vector3d RotationError(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(a * b.transpose()));
  return aa.angle() * aa.axis();
}

}  // namespace

CompensationResult CompensationModel::Compensate(const Eigen::Vector3d& target,
                                                 const Eigen::VectorXd& seed,
                                                 const CompensateOptions& options,
                                                 const Eigen::Matrix3d* orientation) const {
  const KinematicModel& model = kinematic_model();
  const Eigen::VectorXd& params = parameters();
  const int n = model.NumJoints();
  const RobotGeometry& robot = robot_geometry();
  const bool keep = options.orientation == OrientationMode::kKeep;
  CompensationResult result;
  result.q = seed;
  KeepWithinLimits(robot, &result.q);
  const Eigen::VectorXd start = result.q;
  if (keep) {
    result.target_orientation =
        orientation != nullptr ? *orientation
                               : model.Orientation(model.NominalParameters().data(), start.data());
  }
  const Eigen::Matrix3d& goal_rotation = result.target_orientation;
  const double w = options.orientation_weight;
  const int rows = keep ? 6 : 3;
  result.status = "not_converged";
  const auto rotation_at = [&](const Eigen::VectorXd& q) {
    return model.Orientation(params.data(), q.data());
  };
  // The prediction at the current q, and how far it is from the target. A round starts from the
  // one the previous round ended with.
  const auto predict_at_q = [&] {
    result.prediction = Predict(result.q);
    result.error_mm = (result.prediction.compensated - target).norm();
    result.orientation = rotation_at(result.q);
    result.orientation_error_deg =
        keep ? RotationError(goal_rotation, result.orientation).norm() * 180.0 / M_PI
             : std::numeric_limits<double>::quiet_NaN();
    result.joint_change_deg = (result.q - start).cwiseAbs().maxCoeff() * 180.0 / M_PI;
  };
  const auto finish = [&] {
    result.nominal_target = model.Position(model.NominalParameters(), result.q);
    return result;
  };
  predict_at_q();
  for (int outer = 0; outer < options.max_outer_iterations; ++outer) {
    result.iterations = outer + 1;
    // Geometric target of this round: where the calibrated model must go so that, with the
    // residual predicted at the current joints, the robot lands on the target.
    const Eigen::Vector3d goal = target - result.prediction.residual;
    // The residual: position [mm], and orientation [rad] weighted to mm.
    const auto residual_at = [&](const Eigen::VectorXd& q) {
      Eigen::VectorXd e(rows);
      e.head<3>() = goal - model.Position(params, q);
      if (keep) e.tail<3>() = w * RotationError(goal_rotation, rotation_at(q));
      return e;
    };
    for (int inner = 0; inner < options.max_inner_iterations; ++inner) {
      const Eigen::VectorXd error = residual_at(result.q);
      const bool position_done = error.head<3>().norm() < 0.1 * options.tolerance_mm;
      const bool orientation_done =
          !keep || error.tail<3>().norm() / w * 180.0 / M_PI < 0.1 * options.orientation_tolerance_deg;
      if (position_done && orientation_done) break;
      // d(residual)/dq by central differences (the models' autodiff is with respect to
      // parameters); J = -d(error)/dq.
      Eigen::MatrixXd J(rows, n);
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd plus = result.q, minus = result.q;
        plus(j) += 1e-6;
        minus(j) -= 1e-6;
        J.col(j) = (residual_at(minus) - residual_at(plus)) / 2e-6;
      }
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
      if (svd.singularValues()(std::min(rows, n) - 1) < 1e-6) {
        result.status = "singular";
        predict_at_q();
        return finish();
      }
      // Damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 e, the minimum-norm step (the
      // smallest joint change from where the search is).
      const Eigen::MatrixXd JJt =
          J * J.transpose() +
          options.damping * options.damping * Eigen::MatrixXd::Identity(rows, rows);
      Eigen::VectorXd step = J.transpose() * JJt.ldlt().solve(error);
      const double max_step = 0.2;  // rad
      if (step.cwiseAbs().maxCoeff() > max_step) step *= max_step / step.cwiseAbs().maxCoeff();
      result.q += step;
      KeepWithinLimits(robot, &result.q);
    }
    predict_at_q();
    const bool oriented = !keep || result.orientation_error_deg <= options.orientation_tolerance_deg;
    if (result.error_mm <= options.tolerance_mm && oriented &&
        robot.JointOutsideLimits(result.q) < 0) {
      result.status = "ok";
      break;
    }
  }
  if (result.status != "ok") {
    const Eigen::Vector3d geometric_error =
        target - result.prediction.residual - model.Position(params, result.q);
    const bool far_in_orientation = keep && result.orientation_error_deg > 1.0;
    if (geometric_error.norm() > 1.0 || far_in_orientation) result.status = "unreachable";
  }
  return finish();
}

}  // namespace idcal
