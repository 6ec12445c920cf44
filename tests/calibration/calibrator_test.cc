#include "idcal/calibration/calibrator.h"

#include <cmath>

#include <gtest/gtest.h>

#include "idcal/core/error.h"
#include "idcal/core/error_stats.h"
#include "idcal/data/csv_reader.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/synthetic_robot.h"

namespace idcal {
namespace {

// Held-out position error of `params` against the true robot, on noise-free poses.
double HeldOutMaxError(const KinematicModel& model, const Eigen::VectorXd& params,
                       const KinematicModel& truth_model, const Eigen::VectorXd& truth) {
  const Eigen::MatrixXd q = RandomJointAngles(200, 6, -M_PI, M_PI, 999);
  return PositionErrorStats(model.Positions(params, q), truth_model.Positions(truth, q)).max_mm;
}

class EveryModel : public ::testing::TestWithParam<std::string> {};

// A robot of the model's own family, perturbed, measured without noise: the calibrated model must
// predict unseen poses exactly.
TEST_P(EveryModel, RecoversItsOwnSyntheticRobotWithoutNoise) {
  const auto model = CreateKinematicModel(GetParam(), Ur10Geometry());
  SyntheticRobotOptions options;
  options.seed = 21;
  const SyntheticRobot robot = MakeSyntheticRobot(*model, options, 60);
  const CalibrationSummary summary =
      Calibrate(*model, robot.data.q, robot.data.measured, CalibratorOptions());
  ASSERT_TRUE(summary.usable) << summary.message;
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  EXPECT_GT(summary.iterations, 0);
  EXPECT_LE(HeldOutMaxError(*model, summary.parameters, *model, robot.true_parameters), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(AllModels, EveryModel, ::testing::ValuesIn(KinematicModelNames()));

class CompleteModel : public ::testing::TestWithParam<std::string> {};

// A general perturbed geometry (an MCPC robot with every parameter disturbed) is representable
// by each complete model, so each must reach it exactly too.
TEST_P(CompleteModel, RecoversAGeneralRobotWithoutNoise) {
  const auto truth_model = CreateKinematicModel("mcpc", Ur10Geometry());
  SyntheticRobotOptions options;
  options.seed = 4;
  const SyntheticRobot robot = MakeSyntheticRobot(*truth_model, options, 60);
  const auto model = CreateKinematicModel(GetParam(), Ur10Geometry());
  const CalibrationSummary summary =
      Calibrate(*model, robot.data.q, robot.data.measured, CalibratorOptions());
  ASSERT_TRUE(summary.usable) << summary.message;
  EXPECT_LE(HeldOutMaxError(*model, summary.parameters, *truth_model, robot.true_parameters),
            1e-6);
}

INSTANTIATE_TEST_SUITE_P(Complete, CompleteModel, ::testing::Values("mdh", "poe", "cpc", "mcpc"));

TEST(Calibrator, DhCannotRepresentAGeneralRobot) {
  const auto truth_model = CreateKinematicModel("mcpc", Ur10Geometry());
  SyntheticRobotOptions options;
  options.seed = 4;
  const SyntheticRobot robot = MakeSyntheticRobot(*truth_model, options, 60);
  const auto dh = CreateKinematicModel("dh", Ur10Geometry());
  const CalibrationSummary summary =
      Calibrate(*dh, robot.data.q, robot.data.measured, CalibratorOptions());
  EXPECT_GT(HeldOutMaxError(*dh, summary.parameters, *truth_model, robot.true_parameters), 1e-3);
}

// With measurement noise sigma the held-out error is linear in sigma (small-noise regime):
// doubling sigma doubles it.
TEST(Calibrator, HeldOutErrorGrowsLinearlyWithNoise) {
  const auto model = CreateKinematicModel("mdh", Ur10Geometry());
  std::vector<double> errors;
  for (double sigma : {0.01, 0.02, 0.04}) {
    SyntheticRobotOptions options;
    options.seed = 8;  // same robot, same poses, same noise pattern scaled by sigma
    options.noise_mm = sigma;
    const SyntheticRobot robot = MakeSyntheticRobot(*model, options, 60);
    CalibratorOptions calibrator;
    calibrator.compute_covariance = false;
    const CalibrationSummary summary = Calibrate(*model, robot.data.q, robot.data.measured, calibrator);
    const Eigen::MatrixXd q = RandomJointAngles(300, 6, -M_PI, M_PI, 77);
    errors.push_back(PositionErrorStats(model->Positions(summary.parameters, q),
                                        model->Positions(robot.true_parameters, q))
                         .rms_mm);
  }
  EXPECT_GT(errors[0], 1e-4);
  EXPECT_NEAR(errors[1] / errors[0], 2.0, 0.05);
  EXPECT_NEAR(errors[2] / errors[1], 2.0, 0.05);
}

TEST(Calibrator, StandardDeviationsMatchTheActualErrors) {
  const auto model = CreateKinematicModel("mdh", Ur10Geometry());
  SyntheticRobotOptions options;
  options.seed = 12;
  const SyntheticRobot robot = MakeSyntheticRobot(*model, options, 200);
  // Only free parameters are comparable with the truth (the fixed ones stay nominal and the free
  // ones absorb them), so build a truth whose fixed parameters are nominal.
  Eigen::VectorXd truth = robot.true_parameters;
  const IdentifiabilityReport report =
      AnalyzeIdentifiability(*model, model->NominalParameters(), robot.data.q);
  for (int k : report.fixed) truth(k) = model->NominalParameters()(k);
  const PoseDataset data = MeasureSyntheticPoses(*model, truth, robot.data.q, 0.05, 99);
  const CalibrationSummary summary = Calibrate(*model, data.q, data.measured, CalibratorOptions());
  ASSERT_TRUE(summary.covariance_ok) << summary.covariance_message;
  double sum_z2 = 0;
  for (int k : summary.identifiability.free) {
    ASSERT_GT(summary.stddev(k), 0) << model->Parameters()[k].name;
    const double z = (summary.parameters(k) - truth(k)) / summary.stddev(k);
    sum_z2 += z * z;
  }
  for (int k : summary.identifiability.fixed) EXPECT_EQ(summary.stddev(k), 0.0);
  // Mean squared z-score near 1: chi-square with 27 degrees of freedom, divided by 27.
  const double mean_z2 = sum_z2 / static_cast<double>(summary.identifiability.free.size());
  EXPECT_GT(mean_z2, 0.3);
  EXPECT_LT(mean_z2, 2.0);
}

TEST(Calibrator, RobustLossResistsAnOutlier) {
  const auto model = CreateKinematicModel("mcpc", Ur10Geometry());
  SyntheticRobotOptions options;
  options.seed = 3;
  options.noise_mm = 0.01;
  SyntheticRobot robot = MakeSyntheticRobot(*model, options, 60);
  robot.data.measured(10, 1) += 25.0;  // one gross error
  CalibratorOptions plain;
  plain.compute_covariance = false;
  CalibratorOptions robust = plain;
  robust.loss = ParseLossSpec("huber:0.1");
  const double plain_error =
      HeldOutMaxError(*model, Calibrate(*model, robot.data.q, robot.data.measured, plain).parameters,
                      *model, robot.true_parameters);
  const double robust_error = HeldOutMaxError(
      *model, Calibrate(*model, robot.data.q, robot.data.measured, robust).parameters, *model,
      robot.true_parameters);
  EXPECT_GT(plain_error, 1.0);
  EXPECT_LT(robust_error, 0.2 * plain_error);
}

TEST(Calibrator, SparseAndDenseSolversAgree) {
  const auto model = CreateKinematicModel("poe", Ur10Geometry());
  SyntheticRobotOptions options;
  options.seed = 31;
  options.noise_mm = 0.02;
  const SyntheticRobot robot = MakeSyntheticRobot(*model, options, 80);
  CalibratorOptions dense;
  CalibratorOptions sparse;
  sparse.linear_solver = LinearSolverKind::kSparseCholesky;
  const Eigen::MatrixXd q = RandomJointAngles(50, 6, -M_PI, M_PI, 2);
  const Eigen::MatrixXd a =
      model->Positions(Calibrate(*model, robot.data.q, robot.data.measured, dense).parameters, q);
  const Eigen::MatrixXd b =
      model->Positions(Calibrate(*model, robot.data.q, robot.data.measured, sparse).parameters, q);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Calibrator, EverySolverAndTrustRegionReachTheSameSolution) {
  const auto model = CreateKinematicModel("mcpc", Ur10Geometry());
  SyntheticRobotOptions options;
  options.seed = 32;
  options.noise_mm = 0.02;
  const SyntheticRobot robot = MakeSyntheticRobot(*model, options, 120);
  const Eigen::MatrixXd q = RandomJointAngles(50, 6, -M_PI, M_PI, 2);
  CalibratorOptions reference;
  const Eigen::MatrixXd expected =
      model->Positions(Calibrate(*model, robot.data.q, robot.data.measured, reference).parameters, q);
  for (LinearSolverKind solver : {LinearSolverKind::kDenseQr, LinearSolverKind::kDenseNormalCholesky,
                                  LinearSolverKind::kSparseCholesky}) {
    for (TrustRegionKind strategy : {TrustRegionKind::kLevenbergMarquardt, TrustRegionKind::kDogleg}) {
      CalibratorOptions o;
      o.linear_solver = solver;
      o.trust_region = strategy;
      const CalibrationSummary summary = Calibrate(*model, robot.data.q, robot.data.measured, o);
      ASSERT_TRUE(summary.converged) << summary.message;
      EXPECT_LT((model->Positions(summary.parameters, q) - expected).cwiseAbs().maxCoeff(), 1e-5)
          << LinearSolverKindToString(solver) << " " << EnumToName(TrustRegionKindNames(), strategy);
    }
  }
}

// Two reflectors on the tool and a 6-DoF orientation: the calibration recovers both points, the
// tool's orientation and the links; the orientation makes more parameters identifiable.
TEST(Calibrator, MultiPointFullPoseMeasurementsCalibrate) {
  MeasurementLayout layout;
  layout.points = 2;
  layout.orientation = true;
  RobotGeometry robot = Ur10Geometry();
  robot.extra_tool_points = {Eigen::Vector3d(40.0, 30.0, 60.0)};
  const auto model = CreateKinematicModel("mcpc", robot, layout);
  SyntheticRobotOptions options;
  options.seed = 4;
  Eigen::VectorXd truth = MakeSyntheticRobot(*model, options, 1).true_parameters;
  truth.segment<3>(model->ToolRotationIndex()) = Eigen::Vector3d(0.01, -0.02, 0.03);
  const auto observe = [&](const Eigen::MatrixXd& q) {
    MeasurementSet set;
    set.layout = layout;
    set.q = q;
    set.points.assign(2, Eigen::MatrixXd(q.rows(), 3));
    set.rotations.resize(q.rows());
    set.rotation_weights = Eigen::VectorXd::Constant(q.rows(), 100.0);
    for (Eigen::Index i = 0; i < q.rows(); ++i) {
      const Eigen::VectorXd qi = q.row(i).transpose();
      for (int k = 0; k < 2; ++k) {
        set.points[k].row(i) = model->Point(truth.data(), qi.data(), k).transpose();
      }
      set.rotations[i] = model->Orientation(truth.data(), qi.data());
    }
    return set;
  };
  const MeasurementSet train = observe(RandomJointAngles(80, 6, -M_PI, M_PI, 6));
  const CalibrationSummary summary = Calibrate(*model, train, CalibratorOptions());
  ASSERT_TRUE(summary.usable) << summary.message;
  const MeasurementSet test = observe(RandomJointAngles(40, 6, -M_PI, M_PI, 7));
  const ResidualSummary residuals = SummarizeResiduals(*model, summary.parameters, test);
  EXPECT_LT(residuals.position_mm.maxCoeff(), 1e-6);
  EXPECT_LT(residuals.orientation_rad.maxCoeff(), 1e-9);
  // The second point too (the parameters themselves need not equal the truth: fixed redundant
  // ones are absorbed by the free ones).
  EXPECT_LT((model->Positions(summary.parameters, test.q, 1) - test.points[1]).cwiseAbs().maxCoeff(),
            1e-6);
  // Positions of one point only identify fewer parameters.
  const auto position_model = CreateKinematicModel("mcpc", robot);
  const IdentifiabilityReport positions =
      AnalyzeIdentifiability(*position_model, position_model->NominalParameters(), train.q);
  EXPECT_GT(summary.identifiability.rank - 3 * 2, positions.rank - 3)
      << "links identified with full pose: " << summary.identifiability.rank;
}

TEST(Calibrator, Ur10DataReachTheReferenceResidual) {
  // scipy least_squares on the same 60 poses: in-sample mean 0.611 mm (complete), 0.618 (DH).
  const PoseDataset data =
      ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
  for (const std::string& name : KinematicModelNames()) {
    const auto model = CreateKinematicModel(name, Ur10Geometry());
    const CalibrationSummary summary = Calibrate(*model, data.q, data.measured, CalibratorOptions());
    ASSERT_TRUE(summary.converged) << name << ": " << summary.message;
    const double mean =
        PositionErrorStats(model->Positions(summary.parameters, data.q), data.measured).mean_mm;
    EXPECT_NEAR(mean, name == "dh" ? 0.618 : 0.611, 0.0015) << name;
  }
}

// The round-off stop ends the trust-region shrinking that follows convergence; on the shipped
// poses no step after the stop would have been accepted, so the parameters are bit-identical to
// the run on Ceres' tolerances alone, in fewer iterations.
TEST(Calibrator, RoundoffStopKeepsTheResultAndSavesIterations) {
  const PoseDataset data =
      ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
  int saved = 0;
  for (const std::string& name : KinematicModelNames()) {
    const auto model = CreateKinematicModel(name, Ur10Geometry());
    CalibratorOptions tolerances_only;
    tolerances_only.roundoff_rejections = 0;
    const CalibrationSummary reference = Calibrate(*model, data.q, data.measured, tolerances_only);
    const CalibrationSummary stopped = Calibrate(*model, data.q, data.measured, CalibratorOptions());
    ASSERT_TRUE(stopped.converged) << name << ": " << stopped.message;
    EXPECT_EQ(stopped.parameters, reference.parameters) << name;
    EXPECT_EQ(stopped.final_cost, reference.final_cost) << name;
    EXPECT_LE(stopped.iterations, reference.iterations) << name;
    saved += reference.iterations - stopped.iterations;
    if (stopped.iterations < reference.iterations) {
      EXPECT_NE(stopped.message.find("Round-off convergence"), std::string::npos) << stopped.message;
    }
  }
  EXPECT_GE(saved, 3);  // MCPC alone: 12 -> 9
}

TEST(Calibrator, LossSpecsParse) {
  EXPECT_EQ(ParseLossSpec("none").kind, LossKind::kNone);
  const LossOptions huber = ParseLossSpec("huber:0.5");
  EXPECT_EQ(huber.kind, LossKind::kHuber);
  EXPECT_DOUBLE_EQ(huber.scale, 0.5);
  EXPECT_EQ(ParseLossSpec("cauchy").scale, 1.0);
  EXPECT_EQ(ParseLossSpec("soft_l1:2").kind, LossKind::kSoftL1);
  EXPECT_EQ(LossSpecToString(huber), "huber:0.5");
  EXPECT_THROW(ParseLossSpec("tukey:1"), InputError);
  EXPECT_THROW(ParseLossSpec("huber:-1"), InputError);
  EXPECT_THROW(ParseLossSpec("huber:abc"), InputError);
  EXPECT_THROW(ParseLossSpec("none:1"), InputError);
}

TEST(Calibrator, BadShapesAndOptionsThrow) {
  const auto model = CreateKinematicModel("dh", Ur10Geometry());
  EXPECT_THROW(Calibrate(*model, Eigen::MatrixXd::Zero(5, 6), Eigen::MatrixXd::Zero(4, 3),
                         CalibratorOptions()),
               std::invalid_argument);
  EXPECT_THROW(Calibrate(*model, Eigen::MatrixXd::Zero(5, 5), Eigen::MatrixXd::Zero(5, 3),
                         CalibratorOptions()),
               std::invalid_argument);
  CalibratorOptions bad;
  bad.max_iterations = 0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_THROW(Calibrate(*model, Eigen::MatrixXd::Zero(5, 6), Eigen::MatrixXd::Zero(5, 3), bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace idcal
