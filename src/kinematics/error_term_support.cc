#include "error_term_support.h"

#include "frames.h"
#include "idcal/core/error.h"

namespace idcal {
namespace internal {
namespace {

constexpr double kStandardGravity = 9.80665;  // m/s^2

}  // namespace

GravityFrames FramesAt(const RobotGeometry& robot, const double* q) {
  const int n = robot.NumJoints();
  GravityFrames out;
  Eigen::Isometry3d x = PoseFromVector(robot.base);
  for (int i = 0; i < n; ++i) {
    out.axis.push_back(x.linear().col(2));
    out.origin.push_back(x.translation());
    x = x * DhLink(q[i] + robot.theta_offset[i], robot.d[i], robot.a[i], robot.alpha[i]);
    out.com.push_back(robot.links.empty() ? x.translation() : x * robot.links[i].com);
  }
  out.flange = x * PoseFromVector(robot.flange);
  return out;
}

Eigen::Vector3d TorqueArm(const Eigen::Vector3d& gravity, const Eigen::Vector3d& axis) {
  return kStandardGravity * 1e-3 * gravity.cross(axis);
}

double LinkTorque(const RobotGeometry& robot, const GravityFrames& f, int i,
                  const Eigen::Vector3d& w) {
  double tau = 0.0;
  for (int j = i; j < robot.NumJoints(); ++j) tau += robot.links[j].mass * (f.com[j] - f.origin[i]).dot(w);
  if (robot.payload.mass != 0.0) {
    tau += robot.payload.mass * (f.flange * robot.payload.com - f.origin[i]).dot(w);
  }
  return tau;
}

std::vector<int> CheckedJoints(const ErrorTermSpec& spec, int n, std::vector<int> defaults) {
  std::vector<int> joints = spec.joints.empty() ? std::move(defaults) : spec.joints;
  std::sort(joints.begin(), joints.end());
  for (size_t k = 0; k < joints.size(); ++k) {
    if (joints[k] < 1 || joints[k] > n) {
      throw InputError("calibration.terms: " + spec.kind + " joint " + std::to_string(joints[k]) +
                       " is not a joint of this " + std::to_string(n) + "-joint robot");
    }
    if (k > 0 && joints[k] == joints[k - 1]) {
      throw InputError("calibration.terms: " + spec.kind + " lists joint " +
                       std::to_string(joints[k]) + " twice");
    }
  }
  if (joints.empty()) throw InputError("calibration.terms: " + spec.kind + " selects no joint");
  return joints;
}

std::vector<int> Range(int from, int to) {
  std::vector<int> out;
  for (int j = from; j <= to; ++j) out.push_back(j);
  return out;
}

}  // namespace internal
}  // namespace idcal
