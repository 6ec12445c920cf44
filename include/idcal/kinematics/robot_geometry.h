// The nominal description of a serial arm with revolute joints: a standard DH table with joint
// names and limits, the measured tool point, and (optionally) link masses and centres of mass for
// gravity models. It is read from robot files (YAML, see DeclareFields; URDF through
// robot_loader.h) or taken from the presets idcal ships (RobotPreset; the same tables are in
// robots/*.yaml).
//
// Standard (distal) DH convention, one joint i = 1..n:
//   i-1_T_i(q) = Rz(q_i + theta_i) * Tz(d_i) * Tx(a_i) * Rx(alpha_i)
// preceded by the nominal base pose base_T_0 = Trans(tx, ty, tz) Rz(rz) Ry(ry) Rx(rx) (`base`,
// zero unless the description came from a URDF whose first joint is not at the base origin).
// Lengths are millimetres, angles radians, masses kilograms; the tool point and every centre of
// mass are given in the frame of their link (the tool point in the last one, the flange frame).
#ifndef IDCAL_KINEMATICS_ROBOT_GEOMETRY_H_
#define IDCAL_KINEMATICS_ROBOT_GEOMETRY_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "idcal/core/fields.h"

namespace idcal {

// Mass [kg] and centre of mass [mm, in the link's DH frame] of a link or of the payload.
struct LinkInertia {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();

  void DeclareFields(FieldVisitor* v);
};

struct RobotGeometry {
  std::string name;
  // Where the numbers come from (a citation, or the file the description was read from).
  std::string source;
  // One entry per joint, base to tip.
  std::vector<std::string> joint_names;
  std::vector<double> theta_offset;  // [rad]
  std::vector<double> d;             // [mm]
  std::vector<double> a;             // [mm]
  std::vector<double> alpha;         // [rad]
  std::vector<double> lower, upper;  // joint limits [rad]
  // The twist each link's *rotation* uses in the MCPC form. The authors of the UR10 data set
  // computed their nominal columns with alpha rounded to 1.5708 in the rotation (and the exact
  // alpha in the translation); empty means "use alpha".
  std::vector<double> mcpc_rotation_alpha;
  // Nominal pose of DH frame 0 in the base frame: tx, ty, tz [mm], rx, ry, rz [rad],
  // Trans Rz Ry Rx.
  std::vector<double> base = {0, 0, 0, 0, 0, 0};
  // Pose of the flange frame in the last DH frame: tx, ty, tz [mm], rx, ry, rz [rad],
  // Trans Rz Ry Rx (zero for the UR arms, whose DH frame n is the flange frame; a URDF whose
  // tip link is not a DH frame has its offset here).
  std::vector<double> flange = {0, 0, 0, 0, 0, 0};
  Eigen::Vector3d tool_point = Eigen::Vector3d::Zero();  // [mm], flange frame
  // Orientation of the measured tool frame (a 6-DoF probe) in the flange frame, as a rotation
  // vector [rad] (angle times unit axis).
  Eigen::Vector3d tool_rotation = Eigen::Vector3d::Zero();
  // Further measured points of a multi-point tool [mm, flange frame] (point k + 2 is
  // extra_tool_points[k]; a point not listed starts at tool_point). Set by registration; not a
  // key of robot files.
  std::vector<Eigen::Vector3d> extra_tool_points;
  std::vector<LinkInertia> links;  // empty, or one per joint
  LinkInertia payload;             // at the flange

  int NumJoints() const { return static_cast<int>(alpha.size()); }
  // Appends a joint (limits default to +-2 pi, the name to joint_<i>).
  void AddJoint(double theta, double d_mm, double a_mm, double alpha_rad, double lower = -2 * M_PI,
                double upper = 2 * M_PI, std::string joint_name = "");
  // The keys of a robot file: name, source, joints (name, theta, d, a, alpha, lower, upper),
  // mcpc_rotation_alpha, base, tool_point, links (mass, com), payload.
  void DeclareFields(FieldVisitor* v);
  // Checks that every table has NumJoints() entries, every value is finite, limits are ordered
  // and links is empty or complete.
  bool IsValid(std::string* error) const;
  // alpha used by the MCPC rotation of joint i (0-based).
  double McpcRotationAlpha(int i) const;
  // The usable range of joint j (0-based): the robot's limits within +-2 pi, the range of every
  // joint angle idcal reads (a pose file's angle beyond +-2 pi is refused as degrees).
  double LowerLimit(int j) const;
  double UpperLimit(int j) const;
  // The first joint (0-based) of q beyond its usable range by more than `margin` rad (a NaN is
  // beyond), or -1 when q is within it. q must have NumJoints() entries.
  int JointOutsideLimits(const Eigen::VectorXd& q, double margin = 0.0) const;
  // The joint rule of every entry point that takes joint vectors (pose files, predict,
  // compensate, evaluate, select-poses, Python): the first row of q (m x NumJoints()) with a joint
  // outside its usable range, its joint in *joint; -1 when every row is valid.
  int FirstRowOutsideLimits(const Eigen::MatrixXd& q, int* joint) const;
  // Why `value` is not a valid angle of `joint` (0-based): "q2 = -88.3 rad is beyond the limits
  // [-6.283, 6.283] rad of shoulder_lift_joint (robot 'ur10')", with a hint about degrees when
  // |value| > 2 pi.
  std::string JointLimitMessage(int joint, double value) const;
  // A point given in the flange frame, in the last DH frame (flange applied).
  Eigen::Vector3d FlangeToLast(const Eigen::Vector3d& point) const;
  // The tool point in the last DH frame.
  Eigen::Vector3d ToolPointInLastFrame() const { return FlangeToLast(tool_point); }
  // Tool points 1..count in the last DH frame (extra_tool_points, else tool_point).
  std::vector<Eigen::Vector3d> ToolPointsInLastFrame(int count) const;
  // The flange's rotation in the last DH frame, and the tool frame's (flange * tool_rotation).
  Eigen::Matrix3d FlangeRotation() const;
  Eigen::Matrix3d ToolRotationInLastFrame() const;
  // Whether the description has link masses (for gravity models).
  bool HasMasses() const { return !links.empty(); }
};

// The shipped presets by name: "ur10" (CB3, with the T-MAC point and the MCPC rounding of the
// shipped data set), "ur10e", "ur3e", "ur5e", "ur16e" (Universal Robots' published DH tables,
// link masses and centres of mass; tool point at the flange centre). robots/<name>.yaml holds the
// same description as a robot file. Throws InputError listing the valid names.
RobotGeometry RobotPreset(const std::string& name);
std::vector<std::string> RobotPresetNames();
// The UR10 (CB3) preset of the shipped data set, and the UR10e (used by tests).
RobotGeometry Ur10Geometry();
RobotGeometry Ur10eGeometry();

// The description as a robot file (YAML) that reads back to the same values.
std::string RobotYaml(const RobotGeometry& robot);

}  // namespace idcal

#endif  // IDCAL_KINEMATICS_ROBOT_GEOMETRY_H_
