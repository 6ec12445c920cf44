// The geometric stage on instrument-frame data: the same calibration as on base-frame data, to
// 0.01 mm on every held-out pose; implausible nominal errors refused with a useful message; and a
// bundle of tracker data that answers in either frame.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include <Eigen/Geometry>

#include "idcal/core/error.h"
#include "idcal/core/run_directory.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/synthetic_robot.h"
#include "idcal/pipeline/compensation_model.h"
#include "idcal/pipeline/fitted_pipeline.h"

namespace idcal {
namespace {

struct Sessions {
  PoseDataset base_train, base_test, tracker_train, tracker_test;
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
};

// A perturbed UR10 (MCPC, 0.3 mm / 0.5 mrad errors) with a T-Mac-like tool, 0.02 mm noise,
// measured in the base frame and in a tracker frame 3 m away.
Sessions MakeSessions(const RobotGeometry& robot) {
  const auto model = CreateKinematicModel("mcpc", robot);
  SyntheticRobotOptions options;
  options.seed = 8;
  options.length_error_mm = 0.3;
  options.angle_error_rad = 5e-4;
  options.noise_mm = 0.02;
  options.joint_min = -2.5;
  options.joint_max = 2.5;
  const SyntheticRobot truth = MakeSyntheticRobot(*model, options, 300);
  Sessions s;
  s.base_train = truth.data;
  s.base_test = MeasureSyntheticPoses(*model, truth.true_parameters,
                                      RandomJointAngles(100, 6, -2.5, 2.5, 11), 0.02, 12);
  for (size_t i = 0; i < s.base_test.ids.size(); ++i) s.base_test.ids[i] += 1000;
  s.R = Eigen::AngleAxisd(-1.77, Eigen::Vector3d(0.01, 0.02, 1.0).normalized()).toRotationMatrix();
  s.t = Eigen::Vector3d(2956.0, -1142.0, -1219.0);
  s.tracker_train = s.base_train;
  s.tracker_test = s.base_test;
  for (PoseDataset* d : {&s.tracker_train, &s.tracker_test}) {
    d->measured = (d->measured * s.R.transpose()).rowwise() + s.t.transpose();
  }
  return s;
}

RobotGeometry TMacUr10() {
  RobotGeometry g = Ur10Geometry();
  g.tool_point = Eigen::Vector3d(-0.1, 0.6, 93.2);
  return g;
}

PipelineConfig Config(PoseFrame frame) {
  PipelineConfig config;
  config.data.frame = frame;
  config.calibration.model = "mcpc";
  config.calibration.resolved_robot = std::make_shared<const RobotGeometry>(TMacUr10());
  config.learner.name = "bayesian_ridge";
  config.diffusion.enabled = false;
  return config;
}

TEST(InstrumentFrame, CalibrationAgreesWithTheBaseFrameOneOnEveryTestPose) {
  const Sessions s = MakeSessions(TMacUr10());
  const GeometricFit base = GeometricFit::Fit(Config(PoseFrame::kBase).Geometry(), s.base_train);
  const GeometricFit tracker = GeometricFit::Fit(Config(PoseFrame::kInstrument).Geometry(), s.tracker_train);
  ASSERT_NE(tracker.registration(), nullptr);
  EXPECT_EQ(base.registration(), nullptr);
  // Both predictions in the tracker frame: the base stage's through the true transform, the
  // tracker stage's through its own registration.
  const Eigen::MatrixXd from_base =
      (base.Positions(s.base_test) * s.R.transpose()).rowwise() + s.t.transpose();
  const Eigen::MatrixXd from_tracker =
      tracker.registration()->ToInstrument(tracker.Positions(s.tracker_test));
  const double worst = (from_base - from_tracker).rowwise().norm().maxCoeff();
  std::cout << "instrument vs base frame: largest difference on 100 test poses " << worst
            << " mm\n";
  EXPECT_LT(worst, 0.01) << worst;
  // And the held-out errors, each against its own frame's measurements, agree too.
  const double base_error = base.Residuals(s.base_test).rowwise().norm().mean();
  const double tracker_error = tracker.Residuals(s.tracker_test).rowwise().norm().mean();
  EXPECT_NEAR(base_error, tracker_error, 1e-3);
  EXPECT_LT(tracker_error, 0.05);
  // The nominal robot, registered: nominal positions in the registered base frame.
  const double nominal =
      (tracker.NominalPositions(s.tracker_test) - tracker.InBase(s.tracker_test).measured)
          .rowwise().norm().mean();
  EXPECT_GT(nominal, 0.3);
}

TEST(InstrumentFrame, AToolPointFarFromTheTruthIsNotCalibratedSilently) {
  const Sessions s = MakeSessions(TMacUr10());
  PipelineConfig config = Config(PoseFrame::kBase);
  RobotGeometry wrong = TMacUr10();
  wrong.tool_point = Eigen::Vector3d(-122.5, 0.0, 87.0);
  config.calibration.resolved_robot = std::make_shared<const RobotGeometry>(wrong);
  config.calibration.max_nominal_error = 20.0;
  try {
    GeometricFit::Fit(config.Geometry(), s.base_train);
    FAIL() << "a 125 mm tool point error was calibrated";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "calibration.tool_point") << e.what();
    // The message says what the poses suggest: the true tool point.
    EXPECT_NE(e.message().find("fitting only the tool point to these poses gives -0.10,0.6"),
              std::string::npos)
        << e.what();
  }
  // Tracker-frame data in the base frame: the message points at data.frame.
  try {
    GeometricFit::Fit(Config(PoseFrame::kBase).Geometry(), s.tracker_train);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("instrument"), std::string::npos) << e.what();
  }
  // With the frame registered, a wrong tool start is found and fitted, with a warning.
  PipelineConfig tracker = Config(PoseFrame::kInstrument);
  tracker.calibration.resolved_robot = std::make_shared<const RobotGeometry>(wrong);
  const GeometricFit stage = GeometricFit::Fit(tracker.Geometry(), s.tracker_train);
  ASSERT_EQ(stage.warnings().size(), 1u);
  EXPECT_LT((stage.registration()->tool_points[0] - TMacUr10().tool_point).norm(), 1.0);
  // Data in metres where millimetres are expected: refused even after the registration.
  PoseDataset metres = s.tracker_train;
  metres.measured /= 1000.0;
  EXPECT_THROW(GeometricFit::Fit(tracker.Geometry(), metres), InputError);
}

TEST(InstrumentFrame, BundleStoresTheRegistrationAndAnswersInEitherFrame) {
  const Sessions s = MakeSessions(TMacUr10());
  const CompensationModel model = CompensationModel::Fit(Config(PoseFrame::kInstrument), s.tracker_train);
  const std::string dir = ::testing::TempDir() + "/idcal_frame_bundle";
  std::filesystem::remove_all(dir);
  {
    RunDirectory run = RunDirectory::Create(dir, false);
    model.Save(&run);
    run.Commit();
  }
  const CompensationModel loaded = CompensationModel::Load(dir);
  ASSERT_NE(loaded.registration(), nullptr);
  const Eigen::VectorXd q = s.tracker_test.q.row(3).transpose();
  const Eigen::Vector3d base = loaded.Predict(q).compensated;
  EXPECT_EQ(base, model.Predict(q).compensated);
  const Eigen::Vector3d in_tracker = loaded.BaseToFrame(base, PoseFrame::kInstrument);
  EXPECT_LT((in_tracker - s.tracker_test.measured.row(3).transpose()).norm(), 0.1);
  EXPECT_LT((loaded.FrameToBase(in_tracker, PoseFrame::kInstrument) - base).norm(), 1e-9);
  std::filesystem::remove_all(dir);
  // A base-frame bundle has no instrument frame.
  const CompensationModel base_model = CompensationModel::Fit(Config(PoseFrame::kBase), s.base_train);
  EXPECT_THROW(base_model.BaseToFrame(base, PoseFrame::kInstrument), InputError);
}

}  // namespace
}  // namespace idcal
