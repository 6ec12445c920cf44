// The joint error map (calibration.map): a synthetic UR10e with cyclic gear errors at high orders
// on joints 1 and 2 beside a perturbed geometry. The inner CV finds the joints and cut-offs that
// hold the gears, the second stage's coefficients are the ridge solution of the linearised map,
// auto takes the fit with the lower CV error, the residual spectrum shows the gears' orders, the
// resolved options rebuild the fitted model, and bad options are errors naming the key.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "idcal/calibration/geometric_fit.h"
#include "idcal/calibration/joint_map.h"
#include "idcal/core/error.h"
#include "idcal/kinematics/error_terms.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/robot_geometry.h"
#include "idcal/kinematics/synthetic_robot.h"

namespace idcal {
namespace {

const std::vector<std::pair<std::string, double>> kGears = {
    {"m1_c11", 2.5e-4}, {"m2_s20", 3e-4}, {"m2_c23", -2e-4}};

struct GearRobot {
  PoseDataset train, test;
};

// MCPC of a UR10e with a perturbed geometry and the gears above (no other map coefficient).
GearRobot MakeGearRobot(bool gears) {
  const RobotGeometry robot = RobotPreset("ur10e");
  ErrorTermSpec map;
  map.kind = "joint_map";
  map.joints = {1, 2};
  map.max_order = 24;
  std::vector<std::unique_ptr<JointErrorTerm>> terms;
  terms.push_back(CreateErrorTerm(map, robot));
  const auto model = WithErrorTerms(CreateKinematicModel("mcpc", robot), std::move(terms));
  SyntheticRobotOptions options;
  options.seed = 12;
  SyntheticRobot truth = MakeSyntheticRobot(*model, options, 10);
  truth.true_parameters.tail(96).setZero();
  if (gears) {
    for (const auto& [name, value] : kGears) {
      truth.true_parameters(model->FindParameter(name)) = value;
    }
  }
  GearRobot out;
  out.train = MeasureSyntheticPoses(*model, truth.true_parameters,
                                    RandomJointAngles(500, 6, -3.0, 3.0, 31), 0.01, 5);
  out.test = MeasureSyntheticPoses(*model, truth.true_parameters,
                                   RandomJointAngles(300, 6, -3.0, 3.0, 32), 0.01, 6);
  return out;
}

GeometricFitOptions MapOptions(JointMapFit fit) {
  GeometricFitOptions options;
  options.calibration.model = "mcpc";
  options.calibration.robot = "ur10e";
  options.calibration.calibrator.linear_solver = LinearSolverKind::kDenseNormalCholesky;
  options.calibration.calibrator.compute_covariance = false;
  options.calibration.map.enabled = true;
  options.calibration.map.orders = {0, 8, 16, 24};
  options.calibration.map.weights = {1e-6, 1e-4};
  options.calibration.map.fit = fit;
  return options;
}

double Rms(const GeometricFit& fit, const PoseDataset& data) {
  return std::sqrt((fit.Positions(data) - data.measured).rowwise().squaredNorm().mean());
}

TEST(JointMapStage, FindsTheGearsJointsAndOrdersByInnerCv) {
  const GearRobot data = MakeGearRobot(true);
  const GeometricFit fit = GeometricFit::Fit(MapOptions(JointMapFit::kSecond), data.train);
  ASSERT_NE(fit.map(), nullptr);
  const JointMapResult& map = *fit.map();
  // Order 11 needs the cut-off 16, orders 20 and 23 the cut-off 24; joints 3-6 have no gears.
  EXPECT_EQ(map.orders[0], 16) << map.OrdersText();
  EXPECT_EQ(map.orders[1], 24) << map.OrdersText();
  for (int j = 2; j < 6; ++j) EXPECT_EQ(map.orders[j], 0) << map.OrdersText();
  EXPECT_EQ(map.fit, JointMapFit::kSecond);
  EXPECT_LT(map.cv_rms_mm, 0.5 * map.cv_rms_start_mm);
  // The log: every weight starts at geometry alone, exactly one entry is the choice.
  EXPECT_EQ(std::count_if(map.log.begin(), map.log.end(), [](const JointMapStep& s) { return s.chosen; }),
            1);
  EXPECT_EQ(map.log.front().orders, "");
  // The coefficients, and the held-out error at the noise level (3 x 0.01 mm per coordinate).
  const KinematicModel& model = *fit.model();
  for (const auto& [name, value] : kGears) {
    const int k = model.FindParameter(name);
    ASSERT_GE(k, 0) << name;
    EXPECT_NEAR(fit.parameters()(k), value, 3e-5) << name;
  }
  EXPECT_LT(Rms(fit, data.test), 0.03);
  GeometricFitOptions plain = MapOptions(JointMapFit::kSecond);
  plain.calibration.map.enabled = false;
  EXPECT_GT(Rms(GeometricFit::Fit(plain, data.train), data.test), 3 * Rms(fit, data.test));
  // Support: the training poses' range per joint.
  EXPECT_NEAR(map.support[0].first, data.train.q.col(0).minCoeff(), 0);
  EXPECT_NEAR(map.support[5].second, data.train.q.col(5).maxCoeff(), 0);
}

TEST(JointMapStage, SpectrumShowsTheGearOrders) {
  const GearRobot data = MakeGearRobot(true);
  GeometricFitOptions options = MapOptions(JointMapFit::kSecond);
  const GeometricFit fit = GeometricFit::Fit(options, data.train);
  const ResidualSpectrum& spectrum = fit.map()->spectrum;
  ASSERT_EQ(spectrum.max_order, 24);
  EXPECT_EQ(spectrum.Strongest(1, 1).front().order, 11);
  const int top2 = spectrum.Strongest(2, 1).front().order;
  EXPECT_TRUE(top2 == 20 || top2 == 23) << top2;
  // ~ amplitude 250 urad at order 11 of joint 1.
  EXPECT_NEAR(spectrum.At(1, 11).amplitude_urad, 250, 50);
  EXPECT_GT(spectrum.At(1, 11).share, 3 * spectrum.At(1, 7).share);
  // After the map nothing of the gears is left.
  const ResidualSpectrum after =
      ComputeResidualSpectrum(*fit.model(), fit.parameters(), data.train, 24);
  EXPECT_LT(after.At(1, 11).amplitude_urad, 20);
  EXPECT_LT(after.At(2, 20).share, 0.05);
}

// The second stage is the ridge optimum of geometry and map together: one more Gauss-Newton step
// of the ridge objective from its result changes nothing.
TEST(JointMapStage, SecondStageIsTheRidgeOptimumOfGeometryAndMap) {
  const GearRobot data = MakeGearRobot(true);
  const GeometricFitOptions options = MapOptions(JointMapFit::kSecond);
  const GeometricFit fit = GeometricFit::Fit(options, data.train);
  const JointMapResult& map = *fit.map();
  const KinematicModel& model = *fit.model();
  int added = 0;
  for (int h : map.orders) added += 2 * h;
  const int geometry = model.NumParameters() - added;
  EXPECT_EQ(geometry, CreateKinematicModel("mcpc", RobotPreset("ur10e"))->NumParameters());
  std::vector<int> columns;  // the free geometric parameters, then the map's
  for (int k = 0; k < model.NumParameters(); ++k) {
    if (!fit.calibration()->is_fixed[k]) columns.push_back(k);
  }
  ASSERT_EQ(static_cast<int>(columns.size()),
            static_cast<int>(fit.calibration()->identifiability.free.size()));
  const Eigen::Index p = static_cast<Eigen::Index>(columns.size());
  Eigen::MatrixXd a(3 * data.train.NumPoses(), p);
  Eigen::VectorXd e(3 * data.train.NumPoses());
  for (int i = 0; i < data.train.NumPoses(); ++i) {
    const Eigen::VectorXd q = data.train.q.row(i).transpose();
    a.middleRows(3 * i, 3) = model.PositionJacobian(fit.parameters(), q)(Eigen::all, columns);
    e.segment<3>(3 * i) = data.train.measured.row(i).transpose() - model.Position(fit.parameters(), q);
  }
  Eigen::MatrixXd gram = a.transpose() * a;
  Eigen::VectorXd rhs = a.transpose() * e;
  for (Eigen::Index c = p - added; c < p; ++c) {
    gram(c, c) *= 1.0 + map.weight;
    rhs(c) -= map.weight * a.col(c).squaredNorm() * fit.parameters()(columns[c]);
  }
  const Eigen::VectorXd step = gram.ldlt().solve(rhs);
  const Eigen::VectorXd theta = fit.parameters().tail(added);
  EXPECT_LT(step.tail(added).norm(), 1e-3 * theta.norm());
}

TEST(JointMapStage, AutoTakesTheFitWithTheLowerCvError) {
  const GearRobot data = MakeGearRobot(true);
  const GeometricFit fit = GeometricFit::Fit(MapOptions(JointMapFit::kAuto), data.train);
  const JointMapResult& map = *fit.map();
  ASSERT_TRUE(std::isfinite(map.cv_mean_second_mm));
  ASSERT_TRUE(std::isfinite(map.cv_mean_joint_mm));
  EXPECT_EQ(map.fit, map.cv_mean_joint_mm < map.cv_mean_second_mm ? JointMapFit::kJoint
                                                                   : JointMapFit::kSecond);
  // Either way at the noise level.
  EXPECT_LT(std::min(map.cv_mean_joint_mm, map.cv_mean_second_mm), 0.03);
  EXPECT_LT(Rms(fit, data.test), 0.03);
  // The forced joint fit: Ceres on geometry and map together, the same terms.
  const GeometricFit joint = GeometricFit::Fit(MapOptions(JointMapFit::kJoint), data.train);
  EXPECT_EQ(joint.map()->fit, JointMapFit::kJoint);
  EXPECT_EQ(joint.map()->orders, map.orders);
  EXPECT_LT(Rms(joint, data.test), 0.03);
}

TEST(JointMapStage, ResolvedOptionsRebuildTheFittedModel) {
  const GearRobot data = MakeGearRobot(true);
  const GeometricFitOptions options = MapOptions(JointMapFit::kSecond);
  const GeometricFit fit = GeometricFit::Fit(options, data.train);
  const GeometryOptions& resolved = fit.resolved();
  EXPECT_FALSE(resolved.map.enabled);
  ASSERT_EQ(resolved.terms.size(), fit.map()->Terms().size());
  EXPECT_EQ(resolved.terms[0].Label(), "joint_map(1; 16)");
  EXPECT_EQ(resolved.terms[1].Label(), "joint_map(2; 24)");
  GeometricFitOptions again = options;
  again.calibration = resolved;
  const GeometricFit rebuilt = GeometricFit::FromParameters(again, fit.parameters());
  EXPECT_LT((rebuilt.Positions(data.test) - fit.Positions(data.test)).cwiseAbs().maxCoeff(), 1e-12);
  // The summary covers every parameter of the extended model.
  ASSERT_NE(fit.calibration(), nullptr);
  EXPECT_EQ(fit.calibration()->parameters.size(), fit.model()->NumParameters());
  EXPECT_EQ(static_cast<int>(fit.calibration()->is_fixed.size()), fit.model()->NumParameters());
  EXPECT_EQ(fit.calibration()->identifiability.num_parameters, fit.model()->NumParameters());
  EXPECT_NO_THROW(fit.ToJson(data.train, &data.test));
}

TEST(JointMapStage, WithoutGearErrorsTheMapCostsNothing) {
  const GearRobot data = MakeGearRobot(false);
  GeometricFitOptions plain = MapOptions(JointMapFit::kAuto);
  plain.calibration.map.enabled = false;
  const double geometry = Rms(GeometricFit::Fit(plain, data.train), data.test);
  const GeometricFit fit = GeometricFit::Fit(MapOptions(JointMapFit::kAuto), data.train);
  EXPECT_LT(Rms(fit, data.test), 1.05 * geometry) << fit.map()->OrdersText();
}

TEST(JointMapStage, BadOptionsNameTheKey) {
  const GearRobot data = MakeGearRobot(true);
  GeometricFitOptions options = MapOptions(JointMapFit::kSecond);
  options.calibration.map.joints = {7};
  try {
    GeometricFit::Fit(options, data.train);
    FAIL() << "joint 7 of 6 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.map.joints"), std::string::npos) << e.what();
  }
  options = MapOptions(JointMapFit::kSecond);
  options.calibration.map.folds = 50;
  std::vector<int> rows(40);
  for (int i = 0; i < 40; ++i) rows[i] = i;
  try {
    GeometricFit::Fit(options, data.train.Subset(rows));
    FAIL() << "50 folds of 40 poses accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.map.folds"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace idcal
