// The transfer study on a synthetic UR10 measured in two tracker stations: re-registering the
// frame alone on 5 general poses of the second session is determined (small predicted std-dev at
// the test poses, no failed draw) and reaches the noise; five poses that barely turn the flange
// leave frame and tool undetermined at general poses (not near themselves).
#include "idcal/evaluation/transfer.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "idcal/calibration/registration.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/robot_geometry.h"
#include "idcal/kinematics/synthetic_robot.h"

namespace idcal {
namespace {

PoseDataset Session(const KinematicModel& model, const Eigen::VectorXd& truth, const Eigen::MatrixXd& q,
                    const Eigen::Matrix3d& R, const Eigen::Vector3d& t, uint64_t seed) {
  PoseDataset data = MeasureSyntheticPoses(model, truth, q, 0.01, seed);
  data.measured = (data.measured * R.transpose()).rowwise() + t.transpose();
  return data;
}

PipelineConfig Config() {
  PipelineConfig config;
  config.data.frame = PoseFrame::kInstrument;
  config.calibration.model = "mcpc";
  config.calibration.robot = "ur10";
  config.calibration.calibrator.compute_covariance = false;
  config.diffusion.enabled = false;
  config.learner.name = "gbdt";
  config.learner.params = {{"n_estimators", 10LL}};
  return config;
}

TEST(Transfer, FrameOnlyOnGeneralPosesIsDeterminedAndClusteredPosesAreNot) {
  const auto model = CreateKinematicModel("mcpc", RobotPreset("ur10"));
  SyntheticRobotOptions perturb;
  perturb.seed = 8;
  const SyntheticRobot truth = MakeSyntheticRobot(*model, perturb, 2);
  const Eigen::Matrix3d Ra = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Rb =
      Eigen::AngleAxisd(1.9, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()).toRotationMatrix();
  const PoseDataset source = Session(*model, truth.true_parameters,
                                     RandomJointAngles(300, 6, -2.5, 2.5, 1), Ra,
                                     Eigen::Vector3d(2000, 500, -300), 2);
  const PoseDataset target = Session(*model, truth.true_parameters,
                                     RandomJointAngles(60, 6, -2.5, 2.5, 3), Rb,
                                     Eigen::Vector3d(-1500, 2500, 100), 4);
  TransferOptions options;
  options.poses = {5};
  options.repeats = 4;
  options.num_threads = 1;
  const TransferResult good = EvaluateTransfer(Config(), source, target, options);
  ASSERT_EQ(good.points.size(), 1u);
  EXPECT_TRUE(good.points[0].failed.empty());
  for (int r = 0; r < 4; ++r) {
    EXPECT_LT(good.points[0].predicted_std[r], 0.1) << r;
    EXPECT_LT(good.points[0].geometric[r].mean_mm, 0.1) << r;
  }
  // Five poses that differ only in the first joint by 0.02 rad (the flange barely turns) fix
  // neither the frame nor the tool for general poses; near those five poses the predictions are
  // determined all the same.
  Eigen::MatrixXd q(5, 6);
  for (int i = 0; i < 5; ++i) q.row(i) << 0.02 * i, -1.2, 1.4, -1.5, -1.57, 0.3;
  const PoseDataset cluster =
      Session(*model, truth.true_parameters, q, Rb, Eigen::Vector3d(-1500, 2500, 100), 6);
  Eigen::VectorXd params = truth.true_parameters;
  RegistrationOptions both;
  both.frame = true;
  const Registration reg = RegisterModel(*model, &params, cluster, MeasurementOptions(), both);
  const Eigen::MatrixXd general = RandomJointAngles(50, 6, -2.5, 2.5, 9);
  EXPECT_GT(RegistrationPredictedStd(*model, params, reg, true, cluster, general),
            options.max_predicted_std_mm);
  EXPECT_LT(RegistrationPredictedStd(*model, params, reg, true, cluster, q), 0.1);
  // With general registration poses the same call says determined everywhere.
  const PoseDataset spread = target.Subset({0, 1, 2, 3, 4, 5, 6, 7});
  Eigen::VectorXd params2 = truth.true_parameters;
  const Registration reg2 = RegisterModel(*model, &params2, spread, MeasurementOptions(), both);
  EXPECT_LT(RegistrationPredictedStd(*model, params2, reg2, true, spread, general), 0.1);
}

}  // namespace
}  // namespace idcal
