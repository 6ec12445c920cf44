#include "idcal/kinematics/robot_geometry.h"

#include <cmath>

#include "idcal/core/error.h"

namespace idcal {

bool RobotGeometry::IsValid(std::string* error) const {
  const size_t n = alpha.size();
  if (n == 0) {
    *error = "RobotGeometry '" + name + "' has no joints";
    return false;
  }
  if (theta_offset.size() != n || d.size() != n || a.size() != n ||
      (!mcpc_rotation_alpha.empty() && mcpc_rotation_alpha.size() != n)) {
    *error = "RobotGeometry '" + name + "': DH tables differ in length";
    return false;
  }
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(theta_offset[i]) || !std::isfinite(d[i]) || !std::isfinite(a[i]) ||
        !std::isfinite(alpha[i])) {
      *error = "RobotGeometry '" + name + "': non-finite DH value for joint " +
               std::to_string(i + 1);
      return false;
    }
  }
  if (!tool_point.allFinite()) {
    *error = "RobotGeometry '" + name + "': non-finite tool point";
    return false;
  }
  return true;
}

double RobotGeometry::McpcRotationAlpha(int i) const {
  return mcpc_rotation_alpha.empty() ? alpha[i] : mcpc_rotation_alpha[i];
}

RobotGeometry Ur10Geometry() {
  const double kHalfPi = M_PI / 2.0;
  RobotGeometry g;
  g.name = "ur10";
  g.theta_offset = {0, 0, 0, 0, 0, 0};
  g.d = {127.3, 0, 0, 163.941, 115.7, 92.2};
  g.a = {0, -612.0, -572.3, 0, 0, 0};
  g.alpha = {kHalfPi, 0, 0, kHalfPi, -kHalfPi, 0};
  g.mcpc_rotation_alpha = {1.5708, 0, 0, 1.5708, -1.5708, 0};
  g.tool_point = Eigen::Vector3d(-122.5, 0.0, 87.0);
  return g;
}

RobotGeometry Ur10eGeometry() {
  const double kHalfPi = M_PI / 2.0;
  RobotGeometry g;
  g.name = "ur10e";
  g.theta_offset = {0, 0, 0, 0, 0, 0};
  g.d = {180.7, 0, 0, 174.15, 119.85, 116.55};
  g.a = {0, -612.7, -571.55, 0, 0, 0};
  g.alpha = {kHalfPi, 0, 0, kHalfPi, -kHalfPi, 0};
  g.tool_point = Eigen::Vector3d(-122.5, 0.0, 87.0);
  return g;
}

std::vector<std::string> RobotPresetNames() { return {"ur10", "ur10e"}; }

RobotGeometry RobotPreset(const std::string& name) {
  if (name == "ur10") return Ur10Geometry();
  if (name == "ur10e") return Ur10eGeometry();
  std::string valid;
  for (const std::string& n : RobotPresetNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("unknown robot '" + name + "' (valid: " + valid + ")");
}

}  // namespace idcal
