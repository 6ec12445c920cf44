// Registration of instrument-frame data: the closed-form start, the recovery of a known frame and
// tool from synthetic measurements, moving data between frames, and re-registering a calibrated
// chain.
#include "idcal/calibration/registration.h"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "idcal/core/error.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/synthetic_robot.h"

namespace idcal {
namespace {

// A tracker standing 3 m away, turned 100 degrees about a tilted axis.
void TrackerFrame(Eigen::Matrix3d* R, Eigen::Vector3d* t) {
  *R = Eigen::AngleAxisd(1.745, Eigen::Vector3d(0.1, -0.2, 1.0).normalized()).toRotationMatrix();
  *t = Eigen::Vector3d(2950.0, -1140.0, -1220.0);
}

// The nominal UR10 with a T-Mac-like tool, measured in the tracker frame (with orientation).
PoseDataset TrackerData(int poses, double noise_mm, const RobotGeometry& truth) {
  MeasurementLayout layout;
  layout.orientation = true;
  const auto model = CreateKinematicModel("dh", truth, layout);
  const Eigen::MatrixXd q = RandomJointAngles(poses, 6, -2.5, 2.5, 3);
  PoseDataset data = MeasureSyntheticPoses(*model, model->NominalParameters(), q, noise_mm, 4);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  TrackerFrame(&R, &t);
  data.measured = (data.measured * R.transpose()).rowwise() + t.transpose();
  data.orientation = Eigen::MatrixXd(poses, 4);
  for (int i = 0; i < poses; ++i) {
    const Eigen::VectorXd qi = q.row(i).transpose();
    const Eigen::Quaterniond o(R * model->Orientation(model->NominalParameters().data(), qi.data()));
    data.orientation->row(i) << o.w(), o.x(), o.y(), o.z();
  }
  return data;
}

RobotGeometry TMacRobot() {
  RobotGeometry g = Ur10Geometry();
  g.tool_point = Eigen::Vector3d(-0.1, 0.6, 93.2);
  g.tool_rotation = Eigen::Vector3d(0.0, 0.0, -1.5708);
  return g;
}

TEST(Kabsch, RecoversAKnownRigidTransform) {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  TrackerFrame(&R, &t);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(20, 3) * 800.0;
  const Eigen::MatrixXd b = (a * R.transpose()).rowwise() + t.transpose();
  Eigen::Matrix3d R_fit;
  Eigen::Vector3d t_fit;
  KabschAlign(a, b, &R_fit, &t_fit);
  EXPECT_LT((R_fit - R).norm(), 1e-12);
  EXPECT_LT((t_fit - t).norm(), 1e-9);
  EXPECT_NEAR(R_fit.determinant(), 1.0, 1e-12);
  // A reflection is never returned: mirrored points still give a rotation.
  Eigen::MatrixXd mirrored = b;
  mirrored.col(0) *= -1.0;
  KabschAlign(a, mirrored, &R_fit, &t_fit);
  EXPECT_NEAR(R_fit.determinant(), 1.0, 1e-12);
}

TEST(RegisterNominal, RecoversTheTrackerFrameAndTheToolFromAWrongStart) {
  const PoseDataset data = TrackerData(200, 0.01, TMacRobot());
  RobotGeometry start = TMacRobot();
  start.tool_point = Eigen::Vector3d(-122.5, 0.0, 87.0);  // another data set's tool: 125 mm off
  start.tool_rotation.setZero();
  MeasurementOptions measurement;
  measurement.orientation = true;
  const Registration reg = RegisterNominal(start, data, measurement);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  TrackerFrame(&R, &t);
  EXPECT_TRUE(reg.frame);
  EXPECT_GT(reg.start_mean_mm, 10.0);
  EXPECT_LT(reg.mean_mm, 0.02);  // the noise
  EXPECT_LT(RotationLog(reg.rotation * R.transpose()).norm(), 1e-5);
  EXPECT_LT((reg.translation - t).norm(), 0.01);
  EXPECT_LT((reg.tool_points[0] - TMacRobot().tool_point).norm(), 0.01);
  EXPECT_LT((reg.tool_rotation - TMacRobot().tool_rotation).norm(), 1e-5);
  EXPECT_LT(reg.orientation_mean_deg, 1e-3);
  // Moved into the base frame, the measurements are the nominal kinematics again.
  const PoseDataset base = reg.ToBase(data);
  const auto model = CreateKinematicModel("dh", reg.Apply(start));
  EXPECT_LT((model->Positions(model->NominalParameters(), base.q) - base.measured)
                .rowwise().norm().maxCoeff(),
            0.06);
  EXPECT_LT((reg.ToInstrument(base.measured) - data.measured).cwiseAbs().maxCoeff(), 1e-9);
  // The frame and tool round trip through their vector form.
  Eigen::Matrix3d R2;
  Eigen::Vector3d t2;
  Registration::FrameFromVector(reg.FrameVector(), &R2, &t2);
  EXPECT_LT((R2 - reg.rotation).norm(), 1e-12);
  EXPECT_LT((t2 - reg.translation).norm(), 1e-9);
}

TEST(RegisterNominal, ToolOnlyKeepsTheBaseFrameAndTooFewPosesAreAnError) {
  const PoseDataset data = TrackerData(50, 0.0, TMacRobot());
  RegistrationOptions tool_only;
  tool_only.frame = false;
  const Registration reg = RegisterNominal(TMacRobot(), data, MeasurementOptions(), tool_only);
  EXPECT_FALSE(reg.frame);
  EXPECT_EQ(reg.rotation, Eigen::Matrix3d::Identity());
  EXPECT_GT(reg.mean_mm, 100.0);  // tracker-frame data cannot be fitted by a tool point alone
  EXPECT_THROW(RegisterNominal(TMacRobot(), data.Subset({0, 1}), MeasurementOptions()), InputError);
}

TEST(RegisterModel, RefitsTheToolOfACalibratedChainAndKeepsItsLinks) {
  const auto model = CreateKinematicModel("mcpc", TMacRobot());
  SyntheticRobotOptions perturb;
  perturb.seed = 5;
  const SyntheticRobot truth = MakeSyntheticRobot(*model, perturb, 100);
  // Another session: another tool point and the tracker frame.
  Eigen::VectorXd session = truth.true_parameters;
  session.segment<3>(model->ToolPointIndex(0)) += Eigen::Vector3d(1.0, -2.0, 38.0);
  PoseDataset data = MeasureSyntheticPoses(*model, session, truth.data.q, 0.0, 1);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  TrackerFrame(&R, &t);
  data.measured = (data.measured * R.transpose()).rowwise() + t.transpose();
  Eigen::VectorXd params = truth.true_parameters;
  const Registration reg = RegisterModel(*model, &params, data.Subset({0, 1, 2, 3, 4, 5, 6, 7}),
                                         MeasurementOptions());
  EXPECT_LT((params - session).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(reg.mean_mm, 1e-6);
  EXPECT_LT((reg.translation - t).norm(), 1e-6);
  EXPECT_LT(reg.condition_number, 1e3);
}

// Re-registration of the frame alone keeps the model's tool, is determined on a few general
// poses, is robust to one bad pose with a Huber loss, and poses that do not turn the flange do
// not determine frame and tool together.
TEST(RegisterModel, FrameOnlyHuberAndDeterminacy) {
  const auto model = CreateKinematicModel("mcpc", TMacRobot());
  SyntheticRobotOptions perturb;
  perturb.seed = 6;
  const SyntheticRobot truth = MakeSyntheticRobot(*model, perturb, 60);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  TrackerFrame(&R, &t);
  PoseDataset data = MeasureSyntheticPoses(*model, truth.true_parameters, truth.data.q, 0.01, 2);
  data.measured = (data.measured * R.transpose()).rowwise() + t.transpose();
  RegistrationOptions frame_only;
  frame_only.tool = false;
  Eigen::VectorXd params = truth.true_parameters;
  const PoseDataset five = data.Subset({0, 1, 2, 3, 4});
  const Registration reg = RegisterModel(*model, &params, five, MeasurementOptions(), frame_only);
  EXPECT_EQ(params, truth.true_parameters);  // the tool kept
  EXPECT_LT(reg.condition_number, 1e3);
  EXPECT_LT(RegistrationPredictedStd(*model, params, reg, false, five, data.q), 0.1);
  EXPECT_LT((reg.translation - t).norm(), 0.1);
  // One pose 30 mm off: least squares is pulled, Huber (1 mm) much less.
  PoseDataset bad = data.Subset({0, 1, 2, 3, 4, 5, 6, 7});
  bad.measured(3, 0) += 30.0;
  Eigen::VectorXd p1 = truth.true_parameters, p2 = truth.true_parameters;
  const Registration ls = RegisterModel(*model, &p1, bad, MeasurementOptions(), frame_only);
  RegistrationOptions robust = frame_only;
  robust.huber_mm = 1.0;
  const Registration huber = RegisterModel(*model, &p2, bad, MeasurementOptions(), robust);
  EXPECT_LT((huber.translation - t).norm(), 0.3 * (ls.translation - t).norm());
  // Six poses at one joint vector (the flange never turns), measured along a line: frame and
  // tool together are not determined.
  PoseDataset same = data.Subset({0, 1, 2, 3, 4, 5});
  const Eigen::Vector3d shift = Eigen::Vector3d(0.3, -0.2, 0.1).normalized();
  for (int i = 0; i < same.NumPoses(); ++i) {
    same.q.row(i) = data.q.row(0);
    same.measured.row(i) = data.measured.row(0) + (R * (static_cast<double>(i) * 0.01 * shift)).transpose();
  }
  Eigen::VectorXd p3 = truth.true_parameters;
  const Registration both = RegisterModel(*model, &p3, same, MeasurementOptions(), RegistrationOptions());
  EXPECT_GT(both.condition_number, 1e4);
  EXPECT_GT(RegistrationPredictedStd(*model, p3, both, true, same, data.q), 1.0);
}

}  // namespace
}  // namespace idcal
