#include "idcal/kinematics/robot_geometry.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <utility>

#include <Eigen/Geometry>

#include "idcal/core/error.h"

namespace idcal {
namespace {

constexpr double kHalfPi = M_PI / 2.0;
constexpr double kTwoPi = 2.0 * M_PI;

// The joint names of the UR ROS driver.
const std::vector<std::string>& UrJointNames() {
  static const std::vector<std::string> names = {"shoulder_pan_joint", "shoulder_lift_joint",
                                                 "elbow_joint",        "wrist_1_joint",
                                                 "wrist_2_joint",      "wrist_3_joint"};
  return names;
}

constexpr char kUrSource[] =
    "Universal Robots, 'DH Parameters for calculations of kinematics and dynamics' "
    "(universal-robots.com articles, last modified 2022-01-19): DH table, link masses and centres "
    "of mass in the DH link frames; joint limits +-2 pi, the elbow +-pi (physically limited, UR "
    "user manual)";

// A UR arm from its published table: d1, a2, a3, d4, d5, d6 [mm] (written in mm so that the
// values are exact), masses [kg], centres of mass [m] in the DH link frames.
RobotGeometry UrArm(const std::string& name, const double (&dh)[6],
                    const double (&mass)[6], const double (&com)[6][3]) {
  RobotGeometry g;
  g.name = name;
  g.source = kUrSource;
  const double d[6] = {dh[0], 0, 0, dh[3], dh[4], dh[5]};
  const double a[6] = {0, dh[1], dh[2], 0, 0, 0};
  const double alpha[6] = {kHalfPi, 0, 0, kHalfPi, -kHalfPi, 0};
  for (int i = 0; i < 6; ++i) {
    const double limit = i == 2 ? M_PI : kTwoPi;
    g.AddJoint(0.0, d[i], a[i], alpha[i], -limit, limit, UrJointNames()[i]);
    LinkInertia link;
    link.mass = mass[i];
    link.com = 1000.0 * Eigen::Vector3d(com[i][0], com[i][1], com[i][2]);
    g.links.push_back(link);
  }
  return g;
}

RobotGeometry Ur3eGeometry() {
  return UrArm("ur3e", {151.85, -243.55, -213.2, 131.05, 85.35, 92.1},
               {1.98, 3.4445, 1.437, 0.871, 0.805, 0.261},
               {{0, -0.02, 0}, {0.13, 0, 0.1157}, {0.05, 0, 0.0238}, {0, 0, 0.01}, {0, 0, 0.01},
                {0, 0, -0.02}});
}

RobotGeometry Ur5eGeometry() {
  return UrArm("ur5e", {162.5, -425.0, -392.2, 133.3, 99.7, 99.6},
               {3.761, 8.058, 2.846, 1.37, 1.3, 0.365},
               {{0, -0.02561, 0.00193}, {0.2125, 0, 0.11336}, {0.15, 0.0, 0.0265},
                {0, -0.0018, 0.01634}, {0, 0.0018, 0.01634}, {0, 0, -0.001159}});
}

// The CB3 arms of UR's table (kUrSource); the UR5's DH table is also the CB3 manual's "UR5 serie
// 3" table.
RobotGeometry Ur3Geometry() {
  return UrArm("ur3", {151.9, -243.65, -213.25, 112.35, 85.35, 81.9},
               {2.0, 3.42, 1.26, 0.8, 0.8, 0.35},
               {{0, -0.02, 0}, {0.13, 0, 0.1157}, {0.05, 0, 0.0238}, {0, 0, 0.01}, {0, 0, 0.01},
                {0, 0, -0.02}});
}

RobotGeometry Ur5Geometry() {
  return UrArm("ur5", {89.159, -425.0, -392.25, 109.15, 94.65, 82.3},
               {3.7, 8.393, 2.33, 1.219, 1.219, 0.1879},
               {{0, -0.02561, 0.00193}, {0.2125, 0, 0.11336}, {0.15, 0.0, 0.0265},
                {0, -0.0018, 0.01634}, {0, 0.0018, 0.01634}, {0, 0, -0.001159}});
}

// The UR10 (CB3) of UR's table, without the shipped data set's adjustments (preset ur10).
RobotGeometry Ur10Cb3Geometry() {
  return UrArm("ur10_cb3", {127.3, -612.0, -572.3, 163.941, 115.7, 92.2},
               {7.1, 12.7, 4.27, 2.0, 2.0, 0.365},
               {{0.021, 0.000, 0.027}, {0.38, 0.000, 0.158}, {0.24, 0.000, 0.068},
                {0.000, 0.007, 0.018}, {0.000, 0.007, 0.018}, {0, 0, -0.026}});
}

RobotGeometry Ur16eGeometry() {
  return UrArm("ur16e", {180.7, -478.4, -360.0, 174.15, 119.85, 116.55},
               {7.369, 10.450, 4.321, 2.180, 2.033, 0.907},
               {{0, -0.016, 0.030}, {0.302, 0, 0.160}, {0.194, 0, 0.065}, {0, -0.009, 0.011},
                {0, 0.018, 0.012}, {0, 0, -0.044}});
}

const std::vector<std::pair<std::string, std::function<RobotGeometry()>>>& Presets() {
  static const std::vector<std::pair<std::string, std::function<RobotGeometry()>>> table = {
      {"ur10", Ur10Geometry}, {"ur10e", Ur10eGeometry}, {"ur3e", Ur3eGeometry},
      {"ur5e", Ur5eGeometry}, {"ur16e", Ur16eGeometry}, {"ur3", Ur3Geometry},
      {"ur5", Ur5Geometry},   {"ur10_cb3", Ur10Cb3Geometry}};
  return table;
}

}  // namespace

void LinkInertia::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("mass", "mass [kg]").Min(0), &mass);
  VisitVector3(v, Field("com", "centre of mass [mm] in the link's DH frame"), &com);
}

void RobotGeometry::AddJoint(double theta, double d_mm, double a_mm, double alpha_rad,
                             double lower_rad, double upper_rad, std::string joint_name) {
  if (joint_name.empty()) joint_name = "joint_" + std::to_string(NumJoints() + 1);
  joint_names.push_back(std::move(joint_name));
  theta_offset.push_back(theta);
  d.push_back(d_mm);
  a.push_back(a_mm);
  alpha.push_back(alpha_rad);
  lower.push_back(lower_rad);
  upper.push_back(upper_rad);
}

void RobotGeometry::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("name", "robot name")
               .Required()
               .Check([](const std::string& s) { return s.empty() ? std::string("empty name") : ""; },
                      "not empty"),
           &name);
  v->Visit(Field("source", "where the numbers come from").Nullable(), &source);
  // The joints are parallel tables here and one map per joint in the file.
  SectionListAccess joints;
  joints.size = [this] { return alpha.size(); };
  joints.resize = [this](size_t n) {
    for (std::vector<double>* table : {&theta_offset, &d, &a, &alpha}) table->resize(n, 0.0);
    lower.resize(n, -kTwoPi);
    upper.resize(n, kTwoPi);
    joint_names.resize(n);
  };
  const auto declare_joint = [](FieldVisitor* jv, std::string* joint_name, double* theta,
                                double* dd, double* aa, double* al, double* lo, double* up) {
    jv->Visit(Field("name", "joint name (default joint_<i>)").Nullable(), joint_name);
    jv->Visit(Field("theta", "DH joint offset [rad]").Required(), theta);
    jv->Visit(Field("d", "DH offset along z [mm]").Required(), dd);
    jv->Visit(Field("a", "DH length along x [mm]").Required(), aa);
    jv->Visit(Field("alpha", "DH twist [rad]").Required(), al);
    jv->Visit(Field("lower", "lower joint limit [rad]"), lo);
    jv->Visit(Field("upper", "upper joint limit [rad]"), up);
  };
  joints.declare = [this, declare_joint](size_t i, FieldVisitor* jv) {
    declare_joint(jv, &joint_names[i], &theta_offset[i], &d[i], &a[i], &alpha[i], &lower[i],
                  &upper[i]);
  };
  joints.declare_default = [declare_joint](FieldVisitor* jv) {
    std::string joint_name;
    double theta = 0, dd = 0, aa = 0, al = 0, lo = -kTwoPi, up = kTwoPi;
    declare_joint(jv, &joint_name, &theta, &dd, &aa, &al, &lo, &up);
  };
  joints.check = [this](size_t i) -> std::string {
    if (!(lower[i] < upper[i])) return "lower limit must be below the upper limit";
    return "";
  };
  v->SectionList(Field("joints", "base to tip; standard DH per joint: "
                                 "Rz(q + theta) Tz(d) Tx(a) Rx(alpha)")
                     .Required()
                     .MinItems(1)
                     .MaxItems(64),
                 joints);
  v->Visit(Field("mcpc_rotation_alpha", "twists the MCPC rotation uses (empty = alpha)"),
           &mcpc_rotation_alpha);
  v->Visit(Field("base", "nominal pose of DH frame 0 in the base frame: tx, ty, tz [mm], rx, ry, "
                         "rz [rad], Trans Rz Ry Rx")
               .Items(6),
           &base);
  v->Visit(Field("flange", "pose of the flange frame in the last DH frame: tx, ty, tz [mm], rx, "
                           "ry, rz [rad], Trans Rz Ry Rx")
               .Items(6),
           &flange);
  VisitVector3(v, Field("tool_point", "measured point [mm] in the flange frame"),
               &tool_point);
  VisitVector3(v, Field("tool_rotation", "orientation of the measured tool frame in the flange "
                                         "frame: rotation vector [rad]"),
               &tool_rotation);
  VisitSectionList(v, Field("links", "per link mass and centre of mass (empty or one per joint)"),
                   &links);
  v->Section(Field("payload", "mass and centre of mass at the flange"), FieldsOf(&payload));
}

bool RobotGeometry::IsValid(std::string* error) const {
  // The table lengths first: the field declarations index every table by joint.
  std::string message;
  const size_t n = alpha.size();
  if (n == 0) message = "has no joints";
  if (message.empty() &&
      (theta_offset.size() != n || d.size() != n || a.size() != n || lower.size() != n ||
       upper.size() != n || joint_names.size() != n ||
       (!mcpc_rotation_alpha.empty() && mcpc_rotation_alpha.size() != n))) {
    message = "DH tables differ in length";
  }
  if (message.empty()) message = ValidateObject(*this);
  if (message.empty() && !links.empty() && links.size() != n) {
    message = "links has " + std::to_string(links.size()) + " entries for " + std::to_string(n) +
              " joints (give one per joint, or none)";
  }
  if (error != nullptr) *error = message.empty() ? "" : "robot '" + name + "': " + message;
  return message.empty();
}

Eigen::Matrix3d RobotGeometry::FlangeRotation() const {
  const auto& f = flange;
  return (Eigen::AngleAxisd(f[5], Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(f[4], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(f[3], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d RobotGeometry::FlangeToLast(const Eigen::Vector3d& point) const {
  return FlangeRotation() * point + Eigen::Vector3d(flange[0], flange[1], flange[2]);
}

std::vector<Eigen::Vector3d> RobotGeometry::ToolPointsInLastFrame(int count) const {
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < count; ++k) {
    const bool extra = k >= 1 && k - 1 < static_cast<int>(extra_tool_points.size());
    points.push_back(FlangeToLast(extra ? extra_tool_points[k - 1] : tool_point));
  }
  return points;
}

Eigen::Matrix3d RobotGeometry::ToolRotationInLastFrame() const {
  const double angle = tool_rotation.norm();
  Eigen::Matrix3d tool = Eigen::Matrix3d::Identity();
  if (angle > 0) tool = Eigen::AngleAxisd(angle, tool_rotation / angle).toRotationMatrix();
  return FlangeRotation() * tool;
}

double RobotGeometry::McpcRotationAlpha(int i) const {
  return mcpc_rotation_alpha.empty() ? alpha[i] : mcpc_rotation_alpha[i];
}

double RobotGeometry::LowerLimit(int j) const { return std::max(lower[j], -kTwoPi); }
double RobotGeometry::UpperLimit(int j) const { return std::min(upper[j], kTwoPi); }

int RobotGeometry::JointOutsideLimits(const Eigen::VectorXd& q, double margin) const {
  for (int i = 0; i < NumJoints(); ++i) {
    if (!(q(i) >= LowerLimit(i) - margin && q(i) <= UpperLimit(i) + margin)) return i;
  }
  return -1;
}

int RobotGeometry::FirstRowOutsideLimits(const Eigen::MatrixXd& q, int* joint) const {
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    const int j = JointOutsideLimits(q.row(i).transpose());
    if (j >= 0) {
      *joint = j;
      return static_cast<int>(i);
    }
  }
  return -1;
}

std::string RobotGeometry::JointLimitMessage(int joint, double value) const {
  char text[200];
  std::snprintf(text, sizeof(text), "q%d = %.6g rad is beyond the limits [%.6g, %.6g] rad of ",
                joint + 1, value, LowerLimit(joint), UpperLimit(joint));
  std::string message = std::string(text) + joint_names[joint] + " (robot '" + name + "')";
  if (std::abs(value) > 2 * M_PI) message += ": are the angles in degrees?";
  return message;
}

RobotGeometry Ur10Geometry() {
  // UR10 (CB3) as the shipped data set's authors modelled it (data/ur10/README.md): d1 = 127.3,
  // a2 = -612.0, a3 = -572.3, d4 = 163.941, d5 = 115.7, d6 = 92.2 mm, alpha rounded to 1.5708 in
  // the MCPC rotation, and the T-MAC point; masses and centres of mass of UR's CB3 table.
  RobotGeometry g = UrArm("ur10", {127.3, -612.0, -572.3, 163.941, 115.7, 92.2},
                          {7.1, 12.7, 4.27, 2.0, 2.0, 0.365},
                          {{0.021, 0.000, 0.027}, {0.38, 0.000, 0.158}, {0.24, 0.000, 0.068},
                           {0.000, 0.007, 0.018}, {0.000, 0.007, 0.018}, {0, 0, -0.026}});
  g.source = std::string("the shipped UR10 data set (data/ur10/README.md: DH table as the "
                         "authors' nominal model, T-MAC point); masses and centres of mass: ") +
             kUrSource;
  g.mcpc_rotation_alpha = {1.5708, 0, 0, 1.5708, -1.5708, 0};
  g.tool_point = Eigen::Vector3d(-122.5, 0.0, 87.0);
  return g;
}

RobotGeometry Ur10eGeometry() {
  RobotGeometry g =
      UrArm("ur10e", {180.7, -612.7, -571.55, 174.15, 119.85, 116.55},
            {7.369, 13.051, 3.989, 2.1, 1.98, 0.615},
            {{0.021, 0.000, 0.027}, {0.38, 0.000, 0.158}, {0.24, 0.000, 0.068},
             {0.000, 0.007, 0.018}, {0.000, 0.007, 0.018}, {0, 0, -0.026}});
  g.source += "; link 6 centre of mass as in the CB3 UR10 table (not readable in the copy used)";
  return g;
}

std::vector<std::string> RobotPresetNames() {
  std::vector<std::string> names;
  for (const auto& entry : Presets()) names.push_back(entry.first);
  return names;
}

RobotGeometry RobotPreset(const std::string& name) {
  for (const auto& entry : Presets()) {
    if (entry.first == name) return entry.second();
  }
  throw InputError("unknown robot '" + name + "' (valid: " + JoinNames(RobotPresetNames()) +
                   ", or a robot file *.yaml / *.urdf)");
}

std::string RobotYaml(const RobotGeometry& robot) {
  RobotGeometry copy = robot;
  return "# idcal robot description (lengths mm, angles rad, masses kg); keys: idcal robot "
         "--keys\n" +
         ToYamlText(WriteTree(FieldsOf(&copy)), /*block_depth=*/1);
}

}  // namespace idcal
