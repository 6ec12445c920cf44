// Conformance suite run against every kinematic error model of the factory.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "idcal/core/error.h"
#include "idcal/data/csv_reader.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/synthetic_robot.h"

namespace idcal {
namespace {

PoseDataset Ur10Data() {
  return ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
}

// The UR10 table without the MCPC rounding: every model then describes the same robot exactly.
RobotGeometry ExactUr10() {
  RobotGeometry g = Ur10Geometry();
  g.mcpc_rotation_alpha.clear();
  return g;
}

// A 3-joint arm with an offset and no parallel-axis special case, to show nothing assumes 6 joints.
RobotGeometry ThreeJointArm() {
  RobotGeometry g;
  g.name = "three_joint";
  g.AddJoint(0.1, 300.0, 100.0, M_PI / 2);
  g.AddJoint(-0.2, 50.0, 400.0, 0.3);
  g.AddJoint(0.3, 20.0, 250.0, -M_PI / 2);
  g.tool_point = Eigen::Vector3d(10.0, -20.0, 30.0);
  return g;
}

class ModelConformance : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<KinematicModel> Make(const RobotGeometry& g) const {
    return CreateKinematicModel(GetParam(), g);
  }
};

TEST_P(ModelConformance, LayoutIsConsistent) {
  const auto model = Make(Ur10Geometry());
  EXPECT_EQ(model->Name(), GetParam());
  EXPECT_EQ(model->RobotName(), "ur10");
  EXPECT_EQ(model->NumJoints(), 6);
  const int n = model->NumParameters();
  EXPECT_EQ(model->NominalParameters().size(), n);
  std::set<std::string> names;
  for (const ParameterInfo& p : model->Parameters()) names.insert(p.name);
  EXPECT_EQ(static_cast<int>(names.size()), n) << "parameter names must be unique";
  std::vector<int> priority = model->IdentificationPriority();
  std::sort(priority.begin(), priority.end());
  ASSERT_EQ(static_cast<int>(priority.size()), n);
  for (int k = 0; k < n; ++k) EXPECT_EQ(priority[k], k);
  int total = 0;
  for (int size : model->BlockSizes()) total += size;
  EXPECT_EQ(total, n);
  EXPECT_EQ(model->FindParameter(model->Parameters()[3].name), 3);
  EXPECT_EQ(model->FindParameter("no_such_parameter"), -1);
}

// The standard DH chain written out independently of the library: one homogeneous 4 x 4 matrix
// per joint,
//   A_i = | c  -s ca   s sa   a c |      c = cos(q_i + theta_i), s = sin(q_i + theta_i),
//         | s   c ca  -c sa   a s |      ca = cos(alpha_i), sa = sin(alpha_i)
//         | 0   sa     ca     d   |
//         | 0   0      0      1   |
// and the tool point through A_1 ... A_n.
Eigen::MatrixXd ReferenceDhPositions(const RobotGeometry& g, const Eigen::MatrixXd& q) {
  Eigen::MatrixXd out(q.rows(), 3);
  for (Eigen::Index row = 0; row < q.rows(); ++row) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int i = 0; i < g.NumJoints(); ++i) {
      const double th = q(row, i) + g.theta_offset[i];
      const double c = std::cos(th), s = std::sin(th);
      const double ca = std::cos(g.alpha[i]), sa = std::sin(g.alpha[i]);
      Eigen::Matrix4d A;
      A << c, -s * ca, s * sa, g.a[i] * c,  //
          s, c * ca, -c * sa, g.a[i] * s,   //
          0, sa, ca, g.d[i],                //
          0, 0, 0, 1;
      T = T * A;
    }
    const Eigen::Vector4d tool(g.tool_point(0), g.tool_point(1), g.tool_point(2), 1.0);
    out.row(row) = (T * tool).head<3>().transpose();
  }
  return out;
}

TEST(ReferenceDh, MatchesTheDataSetsNominalColumns) {
  // The reference itself against the authors' nominal model (README: within 0.005 mm).
  const PoseDataset data = Ur10Data();
  EXPECT_LT((ReferenceDhPositions(ExactUr10(), data.q) - *data.nominal).cwiseAbs().maxCoeff(),
            0.005);
}

TEST_P(ModelConformance, NominalMatchesAHandWrittenDhChain) {
  const PoseDataset data = Ur10Data();
  const Eigen::MatrixXd random = RandomJointAngles(200, 6, -M_PI, M_PI, 7);
  const auto model = Make(ExactUr10());
  for (const Eigen::MatrixXd* q : {&data.q, &random}) {
    const Eigen::MatrixXd expected = ReferenceDhPositions(ExactUr10(), *q);
    const Eigen::MatrixXd actual = model->Positions(model->NominalParameters(), *q);
    EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST_P(ModelConformance, NominalMatchesAHandWrittenDhChainOnAThreeJointArm) {
  const auto model = Make(ThreeJointArm());
  EXPECT_EQ(model->NumJoints(), 3);
  const Eigen::MatrixXd q = RandomJointAngles(50, 3, -M_PI, M_PI, 3);
  const Eigen::MatrixXd expected = ReferenceDhPositions(ThreeJointArm(), q);
  EXPECT_LT((model->Positions(model->NominalParameters(), q) - expected).cwiseAbs().maxCoeff(),
            1e-9);
}

TEST_P(ModelConformance, Ur10PresetStaysWithinTheRoundingOfTheDataSet) {
  // With the preset's alpha = 1.5708 in the MCPC rotation the models differ by at most the
  // effect of that rounding (the data README measured 0.005 mm).
  const PoseDataset data = Ur10Data();
  const auto model = Make(Ur10Geometry());
  const Eigen::MatrixXd nominal = model->Positions(model->NominalParameters(), data.q);
  EXPECT_LT((nominal - *data.nominal).cwiseAbs().maxCoeff(), 0.005);
}

// d Position / d params(k) by central differences (step 1e-6, relative above 1).
Eigen::Vector3d CentralDifference(const KinematicModel& model, const Eigen::VectorXd& params,
                                  const Eigen::VectorXd& q, int k) {
  const double h = 1e-6 * std::max(1.0, std::abs(params(k)));
  Eigen::VectorXd plus = params, minus = params;
  plus(k) += h;
  minus(k) -= h;
  return (model.Position(plus, q) - model.Position(minus, q)) / (2 * h);
}

TEST_P(ModelConformance, AnalyticJacobianMatchesCentralDifferencesAndAutodiff) {
  const PoseDataset data = Ur10Data();
  const auto model = Make(Ur10Geometry());
  // At the nominal point and at a perturbed one (so no term is trivially zero).
  SyntheticRobotOptions perturb;
  perturb.seed = 11;
  const Eigen::VectorXd perturbed = MakeSyntheticRobot(*model, perturb, 1).true_parameters;
  for (const Eigen::VectorXd& params : {model->NominalParameters(), perturbed}) {
    for (int pose : {0, 17, 42}) {
      const Eigen::VectorXd q = data.q.row(pose).transpose();
      const Eigen::MatrixXd J = model->PositionJacobian(params, q);
      ASSERT_EQ(J.rows(), 3);
      ASSERT_EQ(J.cols(), model->NumParameters());
      EXPECT_LT((J - model->AutoDiffPositionJacobian(params, q)).cwiseAbs().maxCoeff(), 1e-9);
      for (int k = 0; k < model->NumParameters(); ++k) {
        const Eigen::Vector3d fd = CentralDifference(*model, params, q, k);
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(J(c, k), fd(c), 1e-5 * (1.0 + std::abs(fd(c))))
              << model->Parameters()[k].name << " coordinate " << c << " pose " << pose;
        }
      }
    }
  }
}

// The autodiff residual evaluated twice: on doubles (no Jacobian asked) and on ceres::Jet (with
// the Jacobian). Both residuals must be the model's; the Jacobian the Jet pass fills (3 x n,
// row-major) must be the analytic one and central differences of Position, entry by entry; at
// the nominal parameters and at perturbed ones (so that no derivative is trivially the nominal's).
TEST_P(ModelConformance, JetAndDoubleEvaluationsAgree) {
  const PoseDataset data = Ur10Data();
  const auto model = Make(Ur10Geometry());
  const int n = model->NumParameters();
  SyntheticRobotOptions perturb;
  perturb.seed = 23;
  const Eigen::VectorXd perturbed = MakeSyntheticRobot(*model, perturb, 1).true_parameters;
  ASSERT_GT((perturbed - model->NominalParameters()).cwiseAbs().maxCoeff(), 0.0);
  for (const Eigen::VectorXd& params : {model->NominalParameters(), perturbed}) {
    for (int pose = 0; pose < data.NumPoses(); pose += 7) {
      const Eigen::VectorXd q = data.q.row(pose).transpose();
      const Eigen::Vector3d measured = data.measured.row(pose).transpose();
      std::unique_ptr<ceres::CostFunction> cost(model->NewAutoDiffPositionResidual(q, measured));
      ASSERT_EQ(cost->num_residuals(), 3);
      ASSERT_EQ(cost->parameter_block_sizes(), std::vector<int32_t>{n});
      const double* blocks[] = {params.data()};
      double r_double[3], r_jet[3];
      // NaN-filled: an entry the Jet pass does not write fails every comparison below.
      std::vector<double> jac(3 * n, std::numeric_limits<double>::quiet_NaN());
      double* jacs[] = {jac.data()};
      ASSERT_TRUE(cost->Evaluate(blocks, r_double, nullptr));  // double path
      ASSERT_TRUE(cost->Evaluate(blocks, r_jet, jacs));        // ceres::Jet path
      const Eigen::Vector3d expected = model->Position(params, q) - measured;
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(r_double[c], expected(c), 1e-12);
        EXPECT_NEAR(r_jet[c], r_double[c], 1e-12);
      }
      const Eigen::MatrixXd analytic = model->PositionJacobian(params, q);
      ASSERT_EQ(analytic.rows(), 3);
      ASSERT_EQ(analytic.cols(), n);
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d fd = CentralDifference(*model, params, q, k);
        for (int c = 0; c < 3; ++c) {
          const double jet = jac[c * n + k];
          EXPECT_NEAR(jet, analytic(c, k), 1e-9 * (1.0 + std::abs(analytic(c, k))))
              << "Jet d r" << c << " / d " << model->Parameters()[k].name << ", pose " << pose;
          EXPECT_NEAR(jet, fd(c), 1e-5 * (1.0 + std::abs(fd(c))))
              << "Jet d r" << c << " / d " << model->Parameters()[k].name << ", pose " << pose
              << " (central differences)";
        }
      }
    }
  }
}

// A rotation matrix from Rz Ry Rx angles, written out independently of the library.
Eigen::Matrix3d EulerZyx(double rz, double ry, double rx) {
  return (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A geometry with a flange offset, a tilted tool frame and a measured point off every axis.
RobotGeometry FullPoseUr10() {
  RobotGeometry g = Ur10Geometry();
  g.flange = {2.0, -1.0, 15.0, 0.05, -0.1, 1.2};
  g.tool_rotation = Eigen::Vector3d(0.3, -1.1, 0.4);
  return g;
}

TEST_P(ModelConformance, NominalOrientationIsTheHandWrittenDhFlangeTimesTheTool) {
  const RobotGeometry g = FullPoseUr10();
  MeasurementLayout layout;
  layout.orientation = true;
  const auto model = CreateKinematicModel(GetParam(), g, layout);
  const Eigen::MatrixXd q = RandomJointAngles(20, 6, -M_PI, M_PI, 5);
  const Eigen::Matrix3d flange = EulerZyx(1.2, -0.1, 0.05);
  const Eigen::Matrix3d tool =
      Eigen::AngleAxisd(g.tool_rotation.norm(), g.tool_rotation.normalized()).toRotationMatrix();
  for (Eigen::Index row = 0; row < q.rows(); ++row) {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    for (int i = 0; i < 6; ++i) {
      R = R * Eigen::AngleAxisd(q(row, i) + g.theta_offset[i], Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(g.McpcRotationAlpha(i), Eigen::Vector3d::UnitX());
    }
    const Eigen::VectorXd qi = q.row(row).transpose();
    const Eigen::Matrix3d actual = model->Orientation(model->NominalParameters().data(), qi.data());
    // MCPC's preset rotation uses alpha = 1.5708: a few 1e-6 rad from the exact DH twist.
    EXPECT_LT((actual - R * flange * tool).cwiseAbs().maxCoeff(), 2e-5) << "pose " << row;
  }
}

TEST_P(ModelConformance, FullPoseMultiPointJacobianMatchesCentralDifferences) {
  MeasurementLayout layout;
  layout.points = 2;
  layout.orientation = true;
  const auto model = CreateKinematicModel(GetParam(), FullPoseUr10(), layout);
  ASSERT_EQ(model->Layout(), layout);
  ASSERT_GE(model->ToolRotationIndex(), 0);
  EXPECT_EQ(model->Parameters()[model->ToolPointIndex(1)].name.back(), 'x');
  SyntheticRobotOptions perturb;
  perturb.seed = 13;
  perturb.angle_error_rad = 0.02;
  Eigen::VectorXd params = MakeSyntheticRobot(*model, perturb, 1).true_parameters;
  params.segment(model->ToolPointIndex(1), 3) += Eigen::Vector3d(40.0, -25.0, 10.0);
  const int rows = layout.NumResiduals();
  ASSERT_EQ(rows, 9);
  const Eigen::MatrixXd q = RandomJointAngles(4, 6, -M_PI, M_PI, 17);
  for (Eigen::Index pose = 0; pose < q.rows(); ++pose) {
    PoseObservation obs;
    obs.q = q.row(pose).transpose();
    obs.points = Eigen::MatrixX3d::Random(2, 3) * 500.0;
    obs.point_weights = Eigen::MatrixX3d::Constant(2, 3, 0.5);
    obs.point_weights(1, 2) = 3.0;
    // A measured orientation 0.2-0.4 rad away from the model's, so that log() is not trivial.
    obs.rotation = EulerZyx(0.2, -0.3, 0.1) * model->Orientation(params.data(), obs.q.data());
    obs.rotation_weights = Eigen::Vector3d(100.0, 50.0, 200.0);
    Eigen::VectorXd r(rows);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(rows,
                                                                             model->NumParameters());
    model->Evaluate(params.data(), obs, r.data(), J.data());
    // The residual itself: weighted point errors, then the weighted log of R_meas R^T.
    const Eigen::Vector3d p1 = model->Point(params.data(), obs.q.data(), 1);
    EXPECT_NEAR(r(5), 3.0 * (p1(2) - obs.points(1, 2)), 1e-9);
    const Eigen::Vector3d phi =
        RotationLog(obs.rotation * model->Orientation(params.data(), obs.q.data()).transpose());
    EXPECT_NEAR(r(7), 50.0 * phi(1), 1e-9);
    for (int k = 0; k < model->NumParameters(); ++k) {
      const double h = 1e-6 * std::max(1.0, std::abs(params(k)));
      Eigen::VectorXd plus = params, minus = params, r_plus(rows), r_minus(rows);
      plus(k) += h;
      minus(k) -= h;
      model->Evaluate(plus.data(), obs, r_plus.data(), nullptr);
      model->Evaluate(minus.data(), obs, r_minus.data(), nullptr);
      const Eigen::VectorXd fd = (r_plus - r_minus) / (2 * h);
      for (int c = 0; c < rows; ++c) {
        EXPECT_NEAR(J(c, k), fd(c), 2e-5 * (1.0 + std::abs(fd(c))))
            << model->Parameters()[k].name << " row " << c << " pose " << pose;
      }
    }
  }
}

TEST_P(ModelConformance, CloneIsIndependentAndEqual) {
  auto model = Make(Ur10Geometry());
  SyntheticRobotOptions perturb;
  perturb.seed = 21;
  const Eigen::VectorXd params = MakeSyntheticRobot(*model, perturb, 1).true_parameters;
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, -1.0, 1.0);
  const Eigen::Vector3d expected = model->Position(params, q);
  const Eigen::MatrixXd expected_jacobian = model->PositionJacobian(params, q);
  PoseObservation observation;
  observation.q = q;
  observation.points = expected.transpose();
  std::unique_ptr<ceres::CostFunction> residual(model->NewResidual(observation));
  const std::unique_ptr<KinematicModel> copy = model->Clone();
  ASSERT_NE(copy.get(), model.get());
  EXPECT_EQ(copy->Name(), model->Name());
  EXPECT_EQ(copy->NominalParameters(), model->NominalParameters());
  EXPECT_NE(&copy->Parameters(), &model->Parameters());  // its own tables
  model.reset();  // the copy and the residual must not refer to the original
  EXPECT_EQ(copy->Position(params, q), expected);
  EXPECT_EQ(copy->PositionJacobian(params, q), expected_jacobian);
  const double* blocks[] = {params.data()};
  double r[3];
  ASSERT_TRUE(residual->Evaluate(blocks, r, nullptr));
  EXPECT_EQ(Eigen::Vector3d(r[0], r[1], r[2]), Eigen::Vector3d::Zero());
  // A different robot gives a different model: the copy kept the UR10's geometry.
  const auto other = CreateKinematicModel(GetParam(), Ur10eGeometry());
  EXPECT_NE(other->Position(other->NominalParameters(), q),
            copy->Position(copy->NominalParameters(), q));
}

TEST_P(ModelConformance, SizeMismatchIsAClearError) {
  const auto model = Make(Ur10Geometry());
  EXPECT_THROW(model->Position(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(6)),
               std::invalid_argument);
  EXPECT_THROW(model->Position(model->NominalParameters(), Eigen::VectorXd::Zero(5)),
               std::invalid_argument);
  EXPECT_THROW(model->Positions(model->NominalParameters(), Eigen::MatrixXd::Zero(4, 7)),
               std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(AllModels, ModelConformance,
                         ::testing::ValuesIn(KinematicModelNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

TEST(McpcModel, Ur10PresetReproducesTheDataSetNominalColumns) {
  const PoseDataset data = Ur10Data();
  const auto model = CreateKinematicModel("mcpc", Ur10Geometry());
  const Eigen::MatrixXd nominal = model->Positions(model->NominalParameters(), data.q);
  EXPECT_LE((nominal - *data.nominal).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ModelFactory, UnknownNameListsTheValidOnes) {
  try {
    CreateKinematicModel("hayati", Ur10Geometry());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const std::string& name : KinematicModelNames()) {
      EXPECT_NE(what.find(name), std::string::npos) << what;
    }
  }
}

TEST(ModelFactory, InvalidGeometryIsRejected) {
  RobotGeometry g = Ur10Geometry();
  g.d.pop_back();
  EXPECT_THROW(CreateKinematicModel("dh", g), InputError);
  g = Ur10Geometry();
  g.a[2] = NAN;
  EXPECT_THROW(CreateKinematicModel("poe", g), InputError);
}

}  // namespace
}  // namespace idcal
