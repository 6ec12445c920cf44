#include "idcal/kinematics/synthetic_robot.h"

#include <gtest/gtest.h>

#include "idcal/kinematics/model_factory.h"

namespace idcal {
namespace {

TEST(SyntheticRobot, SameSeedSameRobotAndData) {
  const auto model = CreateKinematicModel("mcpc", Ur10Geometry());
  SyntheticRobotOptions options;
  options.noise_mm = 0.02;
  options.seed = 5;
  const SyntheticRobot a = MakeSyntheticRobot(*model, options, 30);
  const SyntheticRobot b = MakeSyntheticRobot(*model, options, 30);
  EXPECT_EQ(a.true_parameters, b.true_parameters);
  EXPECT_EQ(a.data.q, b.data.q);
  EXPECT_EQ(a.data.measured, b.data.measured);
  options.seed = 6;
  const SyntheticRobot c = MakeSyntheticRobot(*model, options, 30);
  EXPECT_NE(a.true_parameters, c.true_parameters);
  EXPECT_NE(a.data.q, c.data.q);
}

TEST(SyntheticRobot, ErrorsAndNoiseHaveTheRequestedSize) {
  const auto model = CreateKinematicModel("poe", Ur10Geometry());
  SyntheticRobotOptions options;
  options.length_error_mm = 0.0;
  options.angle_error_rad = 0.0;
  options.dimensionless_error = 0.0;
  options.noise_mm = 0.0;
  const SyntheticRobot exact = MakeSyntheticRobot(*model, options, 20);
  EXPECT_EQ(exact.true_parameters, model->NominalParameters());
  EXPECT_LT((exact.data.measured - model->Positions(model->NominalParameters(), exact.data.q))
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  EXPECT_EQ(exact.data.ids.front(), 1);
  EXPECT_EQ(exact.data.NumPoses(), 20);

  options.noise_mm = 0.1;
  const SyntheticRobot noisy = MakeSyntheticRobot(*model, options, 2000);
  const Eigen::MatrixXd noise =
      noisy.data.measured - model->Positions(noisy.true_parameters, noisy.data.q);
  const double sigma = std::sqrt(noise.squaredNorm() / static_cast<double>(noise.size()));
  EXPECT_NEAR(sigma, 0.1, 0.005);
  EXPECT_NEAR(noise.mean(), 0.0, 0.01);
  EXPECT_LE(noisy.data.q.maxCoeff(), M_PI);
  EXPECT_GE(noisy.data.q.minCoeff(), -M_PI);
}

TEST(SyntheticRobot, UsesGivenJoints) {
  const auto model = CreateKinematicModel("dh", Ur10Geometry());
  const Eigen::MatrixXd q = RandomJointAngles(7, 6, -1.0, 1.0, 1);
  const SyntheticRobot robot = MakeSyntheticRobot(*model, SyntheticRobotOptions(), 0, &q);
  EXPECT_EQ(robot.data.q, q);
  const Eigen::MatrixXd wrong = Eigen::MatrixXd::Zero(3, 5);
  EXPECT_THROW(MakeSyntheticRobot(*model, SyntheticRobotOptions(), 0, &wrong),
               std::invalid_argument);
  SyntheticRobotOptions bad;
  bad.noise_mm = -1;
  EXPECT_THROW(MakeSyntheticRobot(*model, bad, 5), std::invalid_argument);
}

}  // namespace
}  // namespace idcal
