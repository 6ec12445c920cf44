// Nominal geometry of a serial arm with revolute joints, as a standard DH table plus the
// measured tool point, and the robot presets idcal ships (UR10 CB3, UR10e).
#ifndef IDCAL_KINEMATICS_ROBOT_GEOMETRY_H_
#define IDCAL_KINEMATICS_ROBOT_GEOMETRY_H_

#include <string>
#include <vector>

#include <Eigen/Core>

namespace idcal {

// Standard (distal) DH convention, one entry per joint i = 1..n:
//   i-1_T_i(q) = Rz(q_i + theta_offset_i) * Tz(d_i) * Tx(a_i) * Rx(alpha_i)
// The tool point is given in the frame of the last link (the flange frame).
struct RobotGeometry {
  std::string name;
  std::vector<double> theta_offset;  // [rad]
  std::vector<double> d;             // [mm]
  std::vector<double> a;             // [mm]
  std::vector<double> alpha;         // [rad]
  // The twist each link's *rotation* uses in the MCPC form. The authors of the UR10 data set
  // computed their nominal columns with alpha rounded to 1.5708 in the rotation (and the exact
  // alpha in the translation); empty means "use alpha".
  std::vector<double> mcpc_rotation_alpha;
  Eigen::Vector3d tool_point = Eigen::Vector3d::Zero();  // [mm], flange frame

  int NumJoints() const { return static_cast<int>(alpha.size()); }
  // Checks that every table has NumJoints() entries and every value is finite.
  bool IsValid(std::string* error) const;
  // alpha used by the MCPC rotation of joint i (0-based).
  double McpcRotationAlpha(int i) const;
};

// UR10 (CB3) nominal DH parameters with the T-MAC point of the shipped data set
// (-122.5, 0, 87.0) mm in the flange frame, and alpha rounded to 1.5708 in the MCPC rotation.
RobotGeometry Ur10Geometry();
// UR10e nominal DH parameters (Universal Robots' published table), same tool point.
RobotGeometry Ur10eGeometry();

// Preset by name ("ur10", "ur10e"); throws InputError listing the valid names.
RobotGeometry RobotPreset(const std::string& name);
std::vector<std::string> RobotPresetNames();

}  // namespace idcal

#endif  // IDCAL_KINEMATICS_ROBOT_GEOMETRY_H_
