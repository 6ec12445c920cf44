// The support of a calibration: the training poses' joint ranges and the share of poses outside
// them; the reach of its error terms: unregularised harmonics fitted in a narrow region cancel
// there and are large elsewhere (a loud warning, or an error with calibration.reach_check:
// error); a compliance term fitted over the workspace is not flagged.
#include "idcal/calibration/support.h"

#include <string>

#include <gtest/gtest.h>

#include "idcal/calibration/geometric_fit.h"
#include "idcal/core/error.h"
#include "idcal/kinematics/error_terms.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/robot_geometry.h"
#include "idcal/kinematics/synthetic_robot.h"

namespace idcal {
namespace {

TEST(JointSupport, RangesQuantilesAndTheShareOutside) {
  Eigen::MatrixXd q(5, 2);
  q << 0.0, -1.0, 0.1, -0.5, 0.2, 0.0, 0.3, 0.5, 0.4, 1.0;
  const JointSupport s = MakeJointSupport(q);
  EXPECT_EQ(s.num_poses, 5);
  EXPECT_DOUBLE_EQ(s.min[0], 0.0);
  EXPECT_DOUBLE_EQ(s.max[1], 1.0);
  EXPECT_NEAR(s.p99[0], 0.4 - 0.01 * 4 * 0.1, 1e-12);  // numpy's linear percentile
  Eigen::MatrixXd test(4, 2);
  test << 0.2, 0.0,   // inside
      0.44, 0.0,      // 0.04 beyond q1's maximum: inside the margin 0.05
      0.46, 0.0,      // outside
      0.2, -1.2;      // outside on q2
  EXPECT_DOUBLE_EQ(s.OutsideShare(test, kSupportMargin), 0.5);
  EXPECT_DOUBLE_EQ(s.OutsideShare(Eigen::MatrixXd(0, 2), kSupportMargin), 0.0);
}

GeometricFitOptions Options(const std::vector<ErrorTermSpec>& terms) {
  GeometricFitOptions options;
  options.calibration.model = "mcpc";
  options.calibration.robot = "ur10e";
  options.calibration.calibrator.linear_solver = LinearSolverKind::kDenseNormalCholesky;
  options.calibration.calibrator.compute_covariance = false;
  options.calibration.terms = terms;
  return options;
}

PoseDataset Measured(double lo, double hi, int poses, uint64_t seed) {
  const auto model = CreateKinematicModel("mcpc", RobotPreset("ur10e"));
  SyntheticRobotOptions options;
  options.seed = 4;
  const SyntheticRobot truth = MakeSyntheticRobot(*model, options, 2);
  return MeasureSyntheticPoses(*model, truth.true_parameters,
                               RandomJointAngles(poses, 6, lo, hi, seed), 0.02, seed + 1);
}

TEST(TermReach, HarmonicsFittedInANarrowRegionAreFlagged) {
  ErrorTermSpec harmonics;
  harmonics.kind = "harmonics";
  harmonics.orders = {1, 2, 3, 4, 5, 6, 7, 8};
  const PoseDataset narrow = Measured(-0.6, 0.6, 150, 21);
  const GeometricFit fit = GeometricFit::Fit(Options({harmonics}), narrow);
  ASSERT_NE(fit.summary().reach, nullptr);
  const TermReach& reach = *fit.summary().reach;
  EXPECT_TRUE(reach.extrapolates) << reach.workspace_max_mm << " vs " << reach.training_max_mm;
  EXPECT_GT(reach.workspace_max_mm, 5 * reach.training_max_mm);
  bool warned = false;
  for (const std::string& w : fit.warnings()) warned |= w.find("extrapolate") != std::string::npos;
  EXPECT_TRUE(warned);
  // As an error.
  GeometricFitOptions strict = Options({harmonics});
  strict.calibration.reach_check = CheckPolicy::kError;
  try {
    GeometricFit::Fit(strict, narrow);
    FAIL() << "an extrapolating calibration was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.reach_check"), std::string::npos);
  }
  // The support says where the poses were; the metrics carry both.
  EXPECT_LE(fit.summary().support.max[0], 0.6);
  const JsonValue metrics = fit.ToJson(narrow, nullptr);
  EXPECT_NE(metrics.Find("term_reach"), nullptr);
  EXPECT_NE(metrics.Find("support"), nullptr);
}

TEST(TermReach, ComplianceOverTheWorkspaceIsNotFlagged) {
  ErrorTermSpec compliance;
  compliance.kind = "compliance";
  const PoseDataset wide = Measured(-3.0, 3.0, 200, 23);
  const GeometricFit fit = GeometricFit::Fit(Options({compliance}), wide);
  ASSERT_NE(fit.summary().reach, nullptr);
  EXPECT_FALSE(fit.summary().reach->extrapolates);
  for (const std::string& w : fit.warnings()) EXPECT_EQ(w.find("extrapolate"), std::string::npos) << w;
  // Without terms there is nothing to reach.
  EXPECT_EQ(GeometricFit::Fit(Options({}), wide).summary().reach, nullptr);
}

}  // namespace
}  // namespace idcal
