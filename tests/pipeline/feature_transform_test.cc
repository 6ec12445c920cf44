// Learner features: the joint angles and the poses' extra columns (temperature).
#include "idcal/pipeline/feature_transform.h"

#include <gtest/gtest.h>

#include <cmath>

#include "idcal/core/error.h"
#include "idcal/kinematics/error_terms.h"
#include "idcal/pipeline/pipeline_config.h"

namespace idcal {
namespace {

PoseDataset Poses() {
  PoseDataset data;
  data.source = "poses.csv";
  data.q = Eigen::MatrixXd::Random(4, 6);
  data.measured = Eigen::MatrixXd::Zero(4, 3);
  data.extra_names = {"humidity", "temperature"};
  data.extra = Eigen::MatrixXd(4, 2);
  data.extra << 40, 22.9, 41, 23.1, 42, 23.4, 43, 23.7;
  return data;
}

TEST(FeatureTransform, JointAnglesThenExtraColumnsInTheOrderNamed) {
  const PoseDataset data = Poses();
  const Eigen::MatrixXd x = ComputeFeatures({"q", "extra:temperature"}, data, FeatureContext());
  ASSERT_EQ(x.cols(), 7);
  EXPECT_EQ(x.leftCols(6), data.q);
  EXPECT_EQ(x.col(6), data.extra.col(1));
  EXPECT_EQ(CreateFeatureTransform("extra:temperature")->ColumnNames(data, FeatureContext()),
            std::vector<std::string>{"temperature"});
  const Eigen::MatrixXd t = ComputeFeatures({"extra:temperature", "q"}, data, FeatureContext());
  EXPECT_EQ(t.col(0), data.extra.col(1));
}

TEST(FeatureTransform, UnknownNamesAndMissingColumnsAreErrors) {
  EXPECT_EQ(CheckFeatureName("q"), "");
  EXPECT_EQ(CheckFeatureName("extra:temperature"), "");
  EXPECT_NE(CheckFeatureName("extra:"), "");
  EXPECT_NE(CheckFeatureName("sin_q").find("valid: q, gravity_torques, joint_sum_trig, "
                                           "temperature, extra:<column>"),
            std::string::npos);
  try {
    ComputeFeatures({"extra:pressure"}, Poses(), FeatureContext());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "poses.csv");
    EXPECT_NE(e.message().find("they have: humidity, temperature"), std::string::npos) << e.what();
  }
  // The learner key checks the names as it reads them.
  LearnerSpec spec;
  spec.features = {"q", "extra:temperature"};
  EXPECT_EQ(ValidateObject(spec), "");
  spec.features = {"q", "temp"};
  EXPECT_NE(ValidateObject(spec), "");
}

TEST(FeatureTransform, GravityTorquesComeFromTheRobotsMasses) {
  const PoseDataset data = Poses();
  const RobotGeometry robot = Ur10eGeometry();
  FeatureContext context;
  context.robot = &robot;
  const Eigen::MatrixXd x = ComputeFeatures({"gravity_torques"}, data, context);
  ASSERT_EQ(x.cols(), 6);
  for (int i = 0; i < data.NumPoses(); ++i) {
    EXPECT_EQ(x.row(i), GravityTorques(robot, data.q.row(i).transpose()).transpose());
  }
  EXPECT_GT(x.col(1).cwiseAbs().maxCoeff(), 1.0);  // the shoulder carries the arm
  RobotGeometry massless = robot;
  massless.links.clear();
  context.robot = &massless;
  EXPECT_THROW(ComputeFeatures({"gravity_torques"}, data, context), InputError);
  EXPECT_THROW(ComputeFeatures({"gravity_torques"}, data, FeatureContext()), InputError);
}

TEST(FeatureTransform, JointSumTrigHasSinCosOfAnglesAndShoulderSums) {
  const PoseDataset data = Poses();
  const auto transform = CreateFeatureTransform("joint_sum_trig");
  const Eigen::MatrixXd x = transform->Compute(data, FeatureContext());
  const std::vector<std::string> names = transform->ColumnNames(data, FeatureContext());
  ASSERT_EQ(x.cols(), 12 + 8);
  ASSERT_EQ(names.size(), 20u);
  EXPECT_EQ(names[0], "sin_q1");
  EXPECT_EQ(names[12], "sin_q2_3");
  EXPECT_EQ(names[19], "cos_q2_6");
  for (int i = 0; i < data.NumPoses(); ++i) {
    EXPECT_DOUBLE_EQ(x(i, 5), std::cos(data.q(i, 2)));
    EXPECT_DOUBLE_EQ(x(i, 12), std::sin(data.q(i, 1) + data.q(i, 2)));
    EXPECT_NEAR(x(i, 19), std::cos(data.q.row(i).segment(1, 5).sum()), 1e-15);
  }
  // The temperature alias is the extra column.
  EXPECT_EQ(ComputeFeatures({"temperature"}, data, FeatureContext()).col(0), data.extra.col(1));
}

}  // namespace
}  // namespace idcal
