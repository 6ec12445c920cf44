// URDF import: DH tables and masses of hand-written and UR URDFs, forward kinematics against an
// independent URDF evaluation and through idcal's own URDF export, and every error with its file,
// line and field.
#include "idcal/urdf/urdf_robot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idcal/core/error.h"
#include "idcal/core/input_limits.h"
#include "idcal/kinematics/chain_to_dh.h"
#include "idcal/kinematics/joint_chain.h"
#include "idcal/kinematics/kinematics_export.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/robot_geometry.h"
#include "idcal/kinematics/synthetic_robot.h"

namespace idcal {
namespace {

const std::string kDir = std::string(IDCAL_SOURCE_DIR) + "/tests/data_files/urdf/";

std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// 1-based line of the first occurrence of `needle` in `text` (0 if absent).
int LineOf(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// A URDF joint as the file writes it: origin xyz [m] and rpy [rad]; axis zero for a fixed joint.
struct UrdfJoint {
  Eigen::Vector3d xyz;
  Eigen::Vector3d rpy;
  Eigen::Vector3d axis;
};

// parent_T_child of one URDF joint at angle q [mm]: Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)
// Rot(axis, q), written from the URDF specification.
Eigen::Isometry3d JointTransform(const UrdfJoint& joint, double q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(1000.0 * joint.xyz);
  t.rotate(Eigen::AngleAxisd(joint.rpy(2), Eigen::Vector3d::UnitZ()));
  t.rotate(Eigen::AngleAxisd(joint.rpy(1), Eigen::Vector3d::UnitY()));
  t.rotate(Eigen::AngleAxisd(joint.rpy(0), Eigen::Vector3d::UnitX()));
  if (joint.axis.norm() > 0) t.rotate(Eigen::AngleAxisd(q, joint.axis.normalized()));
  return t;
}

// The frame of the child link of joints[count - 1], base first; moving joints take q in order.
Eigen::Isometry3d UrdfFk(const std::vector<UrdfJoint>& joints, const Eigen::VectorXd& q,
                         size_t count) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  int k = 0;
  for (size_t i = 0; i < count; ++i) {
    const bool moving = joints[i].axis.norm() > 0;
    x = x * JointTransform(joints[i], moving ? q(k++) : 0.0);
  }
  return x;
}

// six_joint_mixed.urdf from base_link to tool0, the numbers copied from the file.
std::vector<UrdfJoint> MixedJoints() {
  const Eigen::Vector3d none = Eigen::Vector3d::Zero();
  return {
      {{0, 0, 0.1}, {0, 0, 0.3}, none},                 // pedestal_joint
      {{0.02, 0, 0.2}, {0, 0, 0}, {1, 0, 0}},           // j1
      {{0.05, 0.1, 0.1}, {0.1, 0, 0}, {0, -1, 0}},      // j2
      {{0.4, 0, 0}, {0, 0, 0.05}, none},                // spacer_joint
      {{0.05, -0.03, 0}, {0, 0, 0}, {0, 2, 0}},         // j3
      {{0.35, 0, 0.02}, {0, 0.2, 0}, {1, 0, 0}},        // j4
      {{0.1, 0, 0}, {0, 0, 0}, {0.6, 0, 0.8}},          // j5
      {{0, 0, 0.06}, {0, -0.4, 0}, none},               // adapter_joint
      {{0, 0, 0.05}, {0, 0, 0}, {0, 0, -1}},            // j6
      {{0.03, 0.02, 0.12}, {0.1, -0.2, 0.3}, none},     // tool0_joint
  };
}

// Centre of mass of link i [mm] in the base frame at q (joint frame i carries it).
Eigen::Vector3d ComInBase(const JointChain& chain, int i, const Eigen::VectorXd& q) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  for (int k = 0; k <= i; ++k) {
    x = x * chain.parent_T_joint[k] * Eigen::AngleAxisd(q(k), Eigen::Vector3d::UnitZ());
  }
  return x * chain.links[i].com;
}

// The table, base and flange of `g` against the expected values (lengths in mm).
void ExpectTable(const RobotGeometry& g, const std::vector<double>& theta,
                 const std::vector<double>& d, const std::vector<double>& a,
                 const std::vector<double>& alpha, const std::vector<double>& base,
                 const std::vector<double>& flange, double length_tol, double angle_tol) {
  ASSERT_EQ(g.NumJoints(), static_cast<int>(theta.size()));
  for (int i = 0; i < g.NumJoints(); ++i) {
    SCOPED_TRACE("joint " + std::to_string(i + 1));
    EXPECT_NEAR(g.theta_offset[i], theta[i], angle_tol);
    EXPECT_NEAR(g.d[i], d[i], length_tol);
    EXPECT_NEAR(g.a[i], a[i], length_tol);
    EXPECT_NEAR(g.alpha[i], alpha[i], angle_tol);
  }
  for (int k = 0; k < 6; ++k) {
    const double tol = k < 3 ? length_tol : angle_tol;
    EXPECT_NEAR(g.base[k], base[k], tol) << "base " << k;
    EXPECT_NEAR(g.flange[k], flange[k], tol) << "flange " << k;
  }
}

TEST(UrdfRobot, ThreeJointTableLimitsAndMasses) {
  const std::string path = kDir + "three_joint.urdf";
  const RobotGeometry g = ReadUrdfRobot(path);
  std::string error;
  ASSERT_TRUE(g.IsValid(&error)) << error;
  EXPECT_EQ(g.name, "three_joint");
  EXPECT_NE(g.source.find(path), std::string::npos) << g.source;
  EXPECT_NE(g.source.find("'base_link' to 'tool0'"), std::string::npos) << g.source;
  EXPECT_NE(g.source.find("masses from <inertial>"), std::string::npos) << g.source;
  // Axis 1 (z, from 200 mm) meets axis 2 (x at 300 mm): d1 = 300, x1 = z x x = y, alpha1 = pi/2,
  // so x0 = y and the base is Rz(pi/2). Axis 3 is parallel to axis 2, 400 mm higher: d2 = 0,
  // x2 = +z (a tie with x1 = y, so a2 = +400), theta2 = pi/2 (y to z about x). The flange z
  // (tool0 at 900 mm, unturned) meets axis 3 at 700 mm: x3 = x x z = -y (a tie with the flange
  // x), theta3 = pi/2 (z to -y about x), alpha3 = pi/2; the flange is Tz(200) Rz(pi/2).
  ExpectTable(g, {0, M_PI / 2, M_PI / 2}, {300, 0, 0}, {0, 400, 0}, {M_PI / 2, 0, M_PI / 2},
              {0, 0, 0, 0, 0, M_PI / 2}, {0, 0, 200, 0, 0, M_PI / 2}, 1e-9, 1e-12);
  EXPECT_EQ(g.joint_names, (std::vector<std::string>{"j1", "j2", "j3"}));
  EXPECT_EQ(g.lower, (std::vector<double>{-3, -2, -2 * M_PI}));
  EXPECT_EQ(g.upper, (std::vector<double>{3, 2.5, 2 * M_PI}));
  EXPECT_LT(g.tool_point.norm(), 1e-12);
  // Link 1: (10, 20, 50) mm in link1, which sits at 200 mm: (10, 20, 250) in the base, from
  // o1 = (0, 0, 300) along x1 = y, y1 = z, z1 = x: (20, -50, 10).
  // Body 2: link2 (3 kg at 150 mm) and its cover (1 kg at 300 mm): 4 kg at 187.5 mm above
  // link2, i.e. 487.5 mm in the base; o2 = (0, 0, 700), x2 = z, y2 = -y, z2 = x: (-212.5, 0, 0).
  // Body 3: link3 (1.5 kg at 800 mm) and the mount on the chain (0.5 kg at 850 mm): 2 kg at
  // 812.5 mm; o3 = (0, 0, 700), x3 = -y, y3 = x, z3 = z: (0, 0, 112.5).
  ASSERT_EQ(g.links.size(), 3u);
  EXPECT_DOUBLE_EQ(g.links[0].mass, 2.0);
  EXPECT_DOUBLE_EQ(g.links[1].mass, 4.0);
  EXPECT_DOUBLE_EQ(g.links[2].mass, 2.0);
  EXPECT_LT((g.links[0].com - Eigen::Vector3d(20, -50, 10)).norm(), 1e-9);
  EXPECT_LT((g.links[1].com - Eigen::Vector3d(-212.5, 0, 0)).norm(), 1e-9);
  EXPECT_LT((g.links[2].com - Eigen::Vector3d(0, 0, 112.5)).norm(), 1e-9);
}

// Issue 30: a 100,000-link fixed branch (11 MB, under the 16 MiB file limit) overflowed the call
// stack of the recursive body walk; the walk is iterative, and every link of the branch counts.
TEST(UrdfRobot, ADeepFixedBranchIsWalkedWithoutRecursion) {
  std::string text = ReadText(kDir + "three_joint.urdf");
  constexpr int kDepth = 100000;
  std::string branch;
  std::string parent = "mount";
  for (int k = 0; k < kDepth; ++k) {
    const std::string name = "b" + std::to_string(k);
    const std::string inertial =  // the last link only: the walk must reach it
        k + 1 < kDepth ? "" : "<inertial><mass value=\"0.5\"/><inertia ixx=\"0\" ixy=\"0\" "
                              "ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial>";
    branch += "<link name=\"" + name + "\">" + inertial + "</link><joint name=\"f" +
              std::to_string(k) + "\" type=\"fixed\"><parent link=\"" + parent +
              "\"/><child link=\"" + name + "\"/></joint>\n";
    parent = name;
  }
  const size_t end = text.rfind("</robot>");
  ASSERT_NE(end, std::string::npos);
  text.insert(end, branch);
  ASSERT_LT(text.size(), kMaxTextFileBytes);
  const RobotGeometry g = ParseUrdfRobot(text, "deep.urdf");
  ASSERT_EQ(g.links.size(), 3u);
  EXPECT_NEAR(g.links[2].mass, 2.5, 1e-12);
}

TEST(UrdfRobot, IiwaLikeArmHasItsAlternatingTable) {
  const RobotGeometry g = ReadUrdfRobot(kDir + "iiwa_like.urdf");
  // Joints at 150, 340, 550, 740, 950, 1140, 1220 mm, tool0 at 1270 mm, axes z, y, z, -y, z,
  // y, z: every pair meets on the z line, at 340, 340, 740, 740, 1140, 1140 mm. x1 = z x y = -x
  // (alpha1 = pi/2), and every later x keeps -x (theta = 0), which makes the twists alternate.
  // The last frame is the flange, x7 = +x: theta7 = pi. x0 = x1 = -x: the base is Rz(pi).
  ExpectTable(g, {0, 0, 0, 0, 0, 0, M_PI}, {340, 0, 400, 0, 400, 0, 130}, {0, 0, 0, 0, 0, 0, 0},
              {M_PI / 2, -M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, 0},
              {0, 0, 0, 0, 0, M_PI}, {0, 0, 0, 0, 0, 0}, 1e-9, 1e-12);
  EXPECT_EQ(g.joint_names[3], "joint_a4");
  EXPECT_DOUBLE_EQ(g.lower[1], -2.0);
  EXPECT_DOUBLE_EQ(g.upper[6], 3.0);
  ASSERT_EQ(g.links.size(), 7u);
  // Link 1: (0, -20, 100) mm in link_1 (at 150 mm) is (0, -20, 250) in the base; from
  // o1 = (0, 0, 340) along x1 = -x, y1 = z, z1 = y: (0, -90, -20). Link 7: 20 mm above
  // link_7 (1220 mm), 30 mm below the flange frame: (0, 0, -30).
  EXPECT_LT((g.links[0].com - Eigen::Vector3d(0, -90, -20)).norm(), 1e-9);
  EXPECT_LT((g.links[6].com - Eigen::Vector3d(0, 0, -30)).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(g.links[3].mass, 2.5);
}

TEST(UrdfRobot, MixedAxesMatchAnIndependentUrdfEvaluation) {
  const RobotGeometry g = ReadUrdfRobot(kDir + "six_joint_mixed.urdf");
  std::string error;
  ASSERT_TRUE(g.IsValid(&error)) << error;
  EXPECT_EQ(g.joint_names, (std::vector<std::string>{"j1", "j2", "j3", "j4", "j5", "j6"}));
  EXPECT_DOUBLE_EQ(g.lower[2], -2 * M_PI);  // j3 is continuous
  EXPECT_DOUBLE_EQ(g.upper[5], 6.0);
  const std::vector<UrdfJoint> joints = MixedJoints();
  const JointChain table = DhToChain(g);
  const Eigen::MatrixXd q = RandomJointAngles(100, 6, -M_PI, M_PI, 21);
  double worst_pose = 0.0;
  for (int r = 0; r < q.rows(); ++r) {
    const Eigen::VectorXd qr = q.row(r).transpose();
    const Eigen::Isometry3d want = UrdfFk(joints, qr, joints.size()), got = table.FlangePose(qr);
    worst_pose = std::max(worst_pose, (want.translation() - got.translation()).norm());
    worst_pose = std::max(worst_pose, 1000.0 * (want.linear() - got.linear()).norm());
  }
  EXPECT_LT(worst_pose, 1e-9);
  // Every model built from the geometry puts the tool point (tool0's origin) where the URDF does.
  for (const std::string& name : KinematicModelNames()) {
    SCOPED_TRACE(name);
    const auto model = CreateKinematicModel(name, g);
    double worst = 0.0;
    for (int r = 0; r < q.rows(); ++r) {
      const Eigen::VectorXd qr = q.row(r).transpose();
      worst = std::max(worst, (model->Position(model->NominalParameters(), qr) -
                               UrdfFk(joints, qr, joints.size()).translation())
                                  .norm());
    }
    EXPECT_LT(worst, 1e-6);
  }
  // Bodies: link1 + cable, link2 + spacer, then one link each (the finger is not fixed).
  ASSERT_EQ(g.links.size(), 6u);
  const double masses[6] = {4.2, 4.0, 2.0, 1.2, 0.9, 0.3};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(g.links[i].mass, masses[i], 1e-12) << i;
  for (int r = 0; r < 10; ++r) {
    const Eigen::VectorXd qr = q.row(r).transpose();
    // Body 1: link1 is the child of joints[1], the cable 50 mm / 20 mm off it.
    const Eigen::Isometry3d link1 = UrdfFk(joints, qr, 2);
    const Eigen::Vector3d cable = link1 * Eigen::Vector3d(10, 50, 20);
    const Eigen::Vector3d body1 = (4.0 * (link1 * Eigen::Vector3d(0, 0, 50)) + 0.2 * cable) / 4.2;
    EXPECT_LT((ComInBase(table, 0, qr) - body1).norm(), 1e-9);
    // Body 2: link2 (child of joints[2]) and the spacer (child of joints[3]).
    const Eigen::Vector3d body2 = (3.5 * (UrdfFk(joints, qr, 3) * Eigen::Vector3d(200, 0, 0)) +
                                   0.5 * (UrdfFk(joints, qr, 4) * Eigen::Vector3d(20, 10, 0))) /
                                  4.0;
    EXPECT_LT((ComInBase(table, 1, qr) - body2).norm(), 1e-9);
    // Body 5: link5 only (the adapter has no inertial).
    const Eigen::Vector3d body5 = UrdfFk(joints, qr, 7) * Eigen::Vector3d(0, 10, 30);
    EXPECT_LT((ComInBase(table, 4, qr) - body5).norm(), 1e-9);
  }
}

// UR's own URDFs give UR's published DH tables and link masses (the presets).
TEST(UrdfRobot, UrUrdfsGiveThePublishedTables) {
  for (const std::string name : {"ur10", "ur5e"}) {
    SCOPED_TRACE(name);
    const RobotGeometry preset = RobotPreset(name);
    const RobotGeometry g = ReadUrdfRobot(kDir + name + ".urdf");
    // UR's files round pi/2 to 1.570796327 and carry offsets of 2e-11 m.
    ExpectTable(g, preset.theta_offset, preset.d, preset.a, preset.alpha, {0, 0, 0, 0, 0, M_PI},
                {0, 0, 0, 0, 0, 0}, 1e-6, 1e-8);
    EXPECT_EQ(g.name, name);
    EXPECT_EQ(g.joint_names, preset.joint_names);
    EXPECT_EQ(g.lower, preset.lower);
    EXPECT_EQ(g.upper, preset.upper);
    ASSERT_EQ(g.links.size(), 6u);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(g.links[i].mass, preset.links[i].mass, 1e-12) << i;
      EXPECT_LT((g.links[i].com - preset.links[i].com).norm(), 1e-6) << i;
    }
    // From base_link_inertia, the DH base frame itself, the base is the identity.
    const RobotGeometry inner = ReadUrdfRobot(kDir + name + ".urdf", "base_link_inertia");
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(inner.base[k], 0.0, 1e-9) << k;
  }
}

Eigen::VectorXd PerturbedParameters(const KinematicModel& model) {
  SyntheticRobotOptions options;
  options.length_error_mm = 2.0;
  options.angle_error_rad = 5e-3;
  options.seed = 23;
  return MakeSyntheticRobot(model, options, 1).true_parameters;
}

class UrdfRoundTripTest : public ::testing::TestWithParam<std::string> {};

// A calibrated (perturbed) model exported with ExportUrdf and read back gives the same FK,
// whichever model is built from the geometry read.
TEST_P(UrdfRoundTripTest, ExportedUrdfReadsBackForEveryModel) {
  const auto source = CreateKinematicModel(GetParam(), Ur10Geometry());
  const Eigen::VectorXd params = PerturbedParameters(*source);
  const std::string urdf = ExportUrdf(ExtractJointChain(*source, params), "ur10_calibrated");
  const RobotGeometry g = ParseUrdfRobot(urdf, "calibrated.urdf", "base_link", "tool0");
  EXPECT_EQ(g.name, "ur10_calibrated");
  EXPECT_EQ(g.joint_names[5], "joint_6");
  EXPECT_TRUE(g.links.empty());  // the export writes no inertials
  EXPECT_NE(g.source.find("no masses"), std::string::npos) << g.source;
  const Eigen::MatrixXd q = RandomJointAngles(100, 6, -2 * M_PI, 2 * M_PI, 31);
  for (const std::string& name : KinematicModelNames()) {
    SCOPED_TRACE("read back as " + name);
    const auto model = CreateKinematicModel(name, g);
    double worst = 0.0;
    for (int r = 0; r < q.rows(); ++r) {
      const Eigen::VectorXd qr = q.row(r).transpose();
      worst = std::max(worst, (model->Position(model->NominalParameters(), qr) -
                               source->Position(params, qr))
                                  .norm());
    }
    EXPECT_LT(worst, 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, UrdfRoundTripTest, ::testing::ValuesIn(KinematicModelNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

// Runs `parse` and checks the InputError's file, line and field, and that its message holds
// every string of `contains`.
template <typename Parse>
void ExpectInputError(Parse parse, const std::string& file, int line, const std::string& field,
                      const std::vector<std::string>& contains) {
  try {
    parse();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    for (const std::string& part : contains) {
      EXPECT_NE(e.message().find(part), std::string::npos) << "no '" << part << "' in " << e.what();
    }
  }
}

TEST(UrdfRobotErrors, UnknownLinksListTheLinks) {
  const std::string text = ReadText(kDir + "three_joint.urdf");
  ExpectInputError([&] { ParseUrdfRobot(text, "arm.urdf", "nope", "tool0"); }, "arm.urdf", 0,
                   "base_link",
                   {"no link 'nope'", "links: base_link, link1, link2, link2_cover, link3, mount, "
                                      "tool0)"});
  ExpectInputError([&] { ReadUrdfRobot(kDir + "three_joint.urdf", "base_link", "flange"); },
                   kDir + "three_joint.urdf", 0, "tip_link", {"no link 'flange'"});
  // Long lists are cut after 12 names.
  std::string many = "<robot name=\"many\">\n  <link name=\"base_link\"/>\n";
  for (int i = 1; i < 30; ++i) {
    many += "  <link name=\"l" + std::to_string(i) + "\"/>\n  <joint name=\"j" +
            std::to_string(i) + "\" type=\"fixed\"><parent link=\"" +
            (i == 1 ? std::string("base_link") : "l" + std::to_string(i - 1)) +
            "\"/><child link=\"l" + std::to_string(i) + "\"/></joint>\n";
  }
  many += "</robot>\n";
  ExpectInputError([&] { ParseUrdfRobot(many, "many.urdf", "base_link", "tool0"); }, "many.urdf",
                   0, "tip_link", {"l10, l11, ... (30 links)"});
}

TEST(UrdfRobotErrors, LinksWithoutAPathBetweenThem) {
  const std::string path = kDir + "three_joint.urdf";
  const std::string text = ReadText(path);
  ExpectInputError([&] { ReadUrdfRobot(path, "link3", "link2_cover"); }, path,
                   LineOf(text, "<link name=\"link2_cover\">"), "tip_link",
                   {"no chain of joints leads from 'link3' down to 'link2_cover'",
                    "they branch apart at 'link2'"});
  ExpectInputError([&] { ReadUrdfRobot(path, "link3", "link1"); }, path,
                   LineOf(text, "<link name=\"link1\">"), "tip_link",
                   {"'link1' is above 'link3' (swap base_link and tip_link)"});
  ExpectInputError([&] { ReadUrdfRobot(path, "link3", "link3"); }, path,
                   LineOf(text, "<link name=\"link3\">"), "tip_link", {"both 'link3'"});
  ExpectInputError([&] { ReadUrdfRobot(path, "link3", "tool0"); }, path,
                   LineOf(text, "<link name=\"tool0\"/>"), "tip_link",
                   {"no revolute or continuous joint between 'link3' and 'tool0'"});
}

TEST(UrdfRobotErrors, ParentLinksInACycleAreAnErrorNotAnEndlessWalk) {
  // urdfdom accepts links whose parents form a cycle that never reaches the root (found by
  // fuzz_urdf as a timeout: the walk up from tool0 went round a -> b -> a forever). Such files
  // are refused before urdfdom builds its links, which own their children: a cycle of them
  // leaked (fuzz_urdf under LeakSanitizer, scripts/run_sanitizers.sh runs these tests so).
  const auto joint = [](const std::string& name, const std::string& parent,
                        const std::string& child) {
    return "  <joint name=\"" + name + "\" type=\"continuous\">\n    <parent link=\"" + parent +
           "\"/>\n    <child link=\"" + child + "\"/>\n    <axis xyz=\"0 0 1\"/>\n  </joint>\n";
  };
  // A robot named `name` with the links and then the joints given.
  const auto robot = [](const std::string& name, const std::vector<std::string>& links,
                        const std::string& joints) {
    std::string text = "<robot name=\"" + name + "\">\n";
    for (const std::string& link : links) text += "  <link name=\"" + link + "\"/>\n";
    return text + joints + "</robot>\n";
  };
  const std::string text = robot("loop", {"base_link", "a", "b", "tool0"},
                                  joint("ab", "a", "b") + joint("ba", "b", "a") +
                                      joint("at", "a", "tool0"));
  for (const std::string& tip : {std::string("tool0"), std::string("base_link")}) {
    ExpectInputError([&] { ParseUrdfRobot(text, "loop.urdf", "base_link", tip); }, "loop.urdf",
                     LineOf(text, "<joint name=\"ba\""), "joint",
                     {"joint 'ba': the parent links lead back to 'b' (b -> a -> b;"});
  }
  // A joint whose child is its own parent link (fuzz_urdf's leak-88debc9d), also where urdfdom
  // would log an error and read on (leak-959fd39f) or give up (leak-a3f1762e: two roots).
  const std::vector<std::string> links = {"base_link", "a", "tool0"};
  const std::string self =
      robot("self", links, joint("ba", "base_link", "a") + joint("tt", "tool0", "tool0"));
  std::string bad = self;
  const std::string inertial = "<inertial><origin xyz=\"0 0 0\" rpy=\"0j1 0\"/>"
                               "<mass value=\"1\"/></inertial>";
  bad.replace(bad.find("<link name=\"a\"/>"), std::string("<link name=\"a\"/>").size(),
              "<link name=\"a\">" + inertial + "</link>");
  std::string two_roots = self;
  two_roots.replace(two_roots.find("<link name=\"tool0\"/>"),
                    std::string("<link name=\"tool0\"/>").size(),
                    "<link name=\"tool0\"/>\n  <link name=\"stray\"/>");
  for (const std::string* file : std::vector<const std::string*>{&self, &bad, &two_roots}) {
    ExpectInputError([&] { ParseUrdfRobot(*file, "self.urdf"); }, "self.urdf",
                     LineOf(*file, "<joint name=\"tt\""), "joint",
                     {"joint 'tt': its parent and its child are both link 'tool0'"});
  }
  // A link with two parent joints: ownership can go round through the second (leak-8eeb6a5a).
  const std::string two_parents =
      robot("two", links, joint("ba", "base_link", "a") + joint("at", "a", "tool0") +
                              joint("ta", "tool0", "a"));
  ExpectInputError([&] { ParseUrdfRobot(two_parents, "two.urdf"); }, "two.urdf",
                   LineOf(two_parents, "<joint name=\"ta\""), "joint",
                   {"joint 'ta': link 'a' already has a parent, through joint 'ba'"});
  // The same links in a tree read fine.
  const std::string tree =
      robot("tree", links, joint("ba", "base_link", "a") + joint("at", "a", "tool0"));
  EXPECT_EQ(ParseUrdfRobot(tree, "tree.urdf").NumJoints(), 2);
}

TEST(UrdfRobotErrors, JointsThatCannotBeInTheChain) {
  const std::string path = kDir + "six_joint_mixed.urdf";
  const std::string text = ReadText(path);
  ExpectInputError([&] { ReadUrdfRobot(path, "base_link", "finger"); }, path,
                   LineOf(text, "<joint name=\"finger_joint\""), "type",
                   {"joint 'finger_joint'", "prismatic", "between 'link6' and 'finger'"});
  // A planar joint, a mimic joint, a zero axis and crossed limits, in one small file each.
  const auto arm = [](const std::string& joint2) {
    return "<robot name=\"r\">\n"                                   // 1
           "  <link name=\"base_link\"/>\n"                         // 2
           "  <link name=\"a\"/>\n"                                 // 3
           "  <link name=\"tool0\"/>\n"                             // 4
           "  <joint name=\"j1\" type=\"continuous\">\n"            // 5
           "    <parent link=\"base_link\"/><child link=\"a\"/>\n"  // 6
           "    <origin xyz=\"0 0 0.1\"/>\n"                        // 7
           "  </joint>\n"                                           // 8
           "  <joint name=\"j2\" " +                                // 9
           joint2 +
           "\n"
           "    <parent link=\"a\"/><child link=\"tool0\"/>\n"  // 10
           "    <origin xyz=\"0.1 0 0.1\"/>\n"                  // 11
           "  </joint>\n"                                       // 12
           "</robot>\n";
  };
  ExpectInputError([&] { ParseUrdfRobot(arm("type=\"planar\">"), "p.urdf"); }, "p.urdf", 9,
                   "type", {"joint 'j2'", "planar"});
  ExpectInputError([&] { ParseUrdfRobot(arm("type=\"floating\">"), "f.urdf"); }, "f.urdf", 9,
                   "type", {"floating"});
  ExpectInputError(
      [&] {
        ParseUrdfRobot(arm("type=\"continuous\">\n    <mimic joint=\"j1\" multiplier=\"2\"/>"),
                       "m.urdf");
      },
      "m.urdf", 10, "mimic", {"joint 'j2'", "mimics joint 'j1'"});
  ExpectInputError(
      [&] { ParseUrdfRobot(arm("type=\"continuous\">\n    <axis xyz=\"0 0 0\"/>"), "z.urdf"); },
      "z.urdf", 10, "axis", {"joint 'j2'", "no direction"});
  ExpectInputError(
      [&] {
        ParseUrdfRobot(arm("type=\"revolute\">\n    <limit lower=\"1\" upper=\"-1\" effort=\"1\" "
                           "velocity=\"1\"/>"),
                       "l.urdf");
      },
      "l.urdf", 10, "limit", {"the lower limit 1 is not below the upper limit -1"});
  // The same file with a revolute j2 reads (and so the cases above fail for their own reason).
  const RobotGeometry ok = ParseUrdfRobot(
      arm("type=\"revolute\">\n    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"),
      "ok.urdf");
  EXPECT_EQ(ok.NumJoints(), 2);
  EXPECT_EQ(ok.source.find("URDF ok.urdf"), 0u) << ok.source;
}

// Lines come from the <robot>'s own children: not from comments, nor from the <joint> elements
// inside a <transmission>, nor from a link's children of the same name.
TEST(UrdfRobotErrors, LinesSkipCommentsAndNestedElements) {
  const std::string text =
      "<?xml version=\"1.0\"?>\n"                                               // 1
      "<robot name=\"r\">\n"                                                    // 2
      "  <!-- <joint name=\"j2\" type=\"prismatic\"> -->\n"                     // 3
      "  <transmission name=\"t2\">\n"                                          // 4
      "    <joint name=\"j2\"><hardwareInterface>x</hardwareInterface></joint>\n"  // 5
      "  </transmission>\n"                                                       // 6
      "  <link name=\"base_link\"/>\n"                                           // 7
      "  <link name=\"a\"/>\n"                                                   // 8
      "  <link name=\"tool0\"/>\n"                                               // 9
      "  <joint name=\"j1\" type=\"continuous\">\n"                             // 10
      "    <parent link=\"base_link\"/><child link=\"a\"/>\n"                   // 11
      "  </joint>\n"                                                              // 12
      "  <![CDATA[ <joint name=\"j2\"> ]]>\n"                                     // 13
      "  <joint type=\"prismatic\"\n"                                             // 14
      "         name=\"j2\">\n"                                                   // 15
      "    <parent link=\"a\"/><child link=\"tool0\"/>\n"                       // 16
      "    <limit lower=\"0\" upper=\"0.1\" effort=\"1\" velocity=\"1\"/>\n"       // 17
      "  </joint>\n"                                                              // 18
      "</robot>\n";
  ExpectInputError([&] { ParseUrdfRobot(text, "c.urdf"); }, "c.urdf", 14, "type",
                   {"joint 'j2'", "prismatic"});
  // The real UR file: comments, transmissions and fixed frames around the chain.
  const std::string path = kDir + "ur10.urdf";
  const std::string ur = ReadText(path);
  std::string prismatic = ur;
  const std::string elbow = "<joint name=\"elbow_joint\" type=\"revolute\">";
  prismatic.replace(prismatic.find(elbow), elbow.size(),
                    "<joint name=\"elbow_joint\" type=\"prismatic\">");
  ExpectInputError([&] { ParseUrdfRobot(prismatic, "ur10_prismatic.urdf"); },
                   "ur10_prismatic.urdf", LineOf(ur, elbow), "type", {"'elbow_joint'"});
  ExpectInputError([&] { ReadUrdfRobot(path, "tool0", "flange"); }, path,
                   LineOf(ur, "<link name=\"flange\"/>"), "tip_link",
                   {"'flange' is above 'tool0'"});
}

TEST(UrdfRobotErrors, UrdfdomMessagesPointAtTheirElement) {
  const auto arm = [](const std::string& origin, const std::string& mass) {
    return "<robot name=\"r\">\n"                                                   // 1
           "  <link name=\"base_link\"/>\n"                                         // 2
           "  <link name=\"a\">\n"                                                  // 3
           "    <inertial>\n"                                                       // 4
           "      <mass value=\"" + mass + "\"/>\n"                                 // 5
           "      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>\n"  // 6
           "    </inertial>\n"                                                      // 7
           "  </link>\n"                                                            // 8
           "  <link name=\"tool0\"/>\n"                                             // 9
           "  <joint name=\"j1\" type=\"continuous\">\n"                            // 10
           "    <parent link=\"base_link\"/>\n"                                     // 11
           "    <child link=\"a\"/>\n"                                              // 12
           "    <origin xyz=\"" + origin + "\"/>\n"                                 // 13
           "  </joint>\n"                                                           // 14
           "  <joint name=\"t\" type=\"fixed\">\n"                                  // 15
           "    <parent link=\"a\"/><child link=\"tool0\"/><origin xyz=\"0.1 0 0\"/>\n"  // 16
           "  </joint>\n"                                                           // 17
           "</robot>\n";
  };
  EXPECT_EQ(ParseUrdfRobot(arm("0 0 0.1", "2"), "ok.urdf").links.size(), 1u);
  ExpectInputError([&] { ParseUrdfRobot(arm("0 inf 0.1", "2"), "inf.urdf"); }, "inf.urdf", 13,
                   "origin", {"[inf]", "joint [j1]"});
  ExpectInputError([&] { ParseUrdfRobot(arm("0 0 nan", "2"), "nan.urdf"); }, "nan.urdf", 13,
                   "origin", {"[nan]"});
  // urdfdom carries on after a bad <inertial> (with a zero mass); the import does not.
  ExpectInputError([&] { ParseUrdfRobot(arm("0 0 0.1", "1e999"), "mass.urdf"); }, "mass.urdf", 4,
                   "inertial", {"Link [a]"});
  // Malformed XML is refused before urdfdom reads it, at the line of the tag left open.
  std::string unclosed = arm("0 0 0.1", "2");
  unclosed.replace(unclosed.find("<link name=\"tool0\"/>"), 20, "<link name=\"tool0\">");
  ExpectInputError([&] { ParseUrdfRobot(unclosed, "x.urdf"); }, "x.urdf", 9, "",
                   {"malformed XML", "<link> is not closed before </robot> on line 18"});
  std::string misspelt = arm("0 0 0.1", "2");
  misspelt.replace(misspelt.find("</inertial>"), 11, "</inertia>");
  ExpectInputError([&] { ParseUrdfRobot(misspelt, "y.urdf"); }, "y.urdf", 7, "",
                   {"malformed XML", "</inertia> does not match the open <inertial> of line 4"});
  ExpectInputError([&] { ParseUrdfRobot("<robot name=\"r\"><link name=\"a\"", "t.urdf"); },
                   "t.urdf", 1, "", {"malformed XML", "unterminated tag <link>"});
  ExpectInputError([&] { ParseUrdfRobot("", "empty.urdf"); }, "empty.urdf", 0, "",
                   {"Error document empty"});
}

TEST(UrdfRobotErrors, FilesAndTablesThatCannotBeRead) {
  ExpectInputError([] { ReadUrdfRobot("/nonexistent/arm.urdf"); }, "/nonexistent/arm.urdf", 0,
                   "", {"cannot open file"});
  ExpectInputError([] { ReadUrdfRobot(kDir); }, kDir, 0, "", {"is a directory"});
  // Axes 1 and 2 (z, tilted by 1e-9 rad about x) 500 mm apart in the plane of the tilt: no
  // standard DH table holds them in double precision; ChainToDh's message comes through.
  const std::string text =
      "<robot name=\"r\">\n"
      "  <link name=\"base_link\"/><link name=\"a\"/><link name=\"b\"/><link name=\"tool0\"/>\n"
      "  <joint name=\"j1\" type=\"continuous\"><parent link=\"base_link\"/><child link=\"a\"/>\n"
      "    <origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/></joint>\n"
      "  <joint name=\"j2\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>\n"
      "    <origin xyz=\"0.1 0.5 0\" rpy=\"1e-9 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n"
      "  <joint name=\"t\" type=\"fixed\"><parent link=\"b\"/><child link=\"tool0\"/>\n"
      "    <origin xyz=\"0.1 0 0.1\"/></joint>\n"
      "</robot>\n";
  ExpectInputError([&] { ParseUrdfRobot(text, "tilt.urdf"); }, "tilt.urdf", 0, "",
                   {"axes 1 and 2", "from parallel", "mdh"});
}

}  // namespace
}  // namespace idcal
