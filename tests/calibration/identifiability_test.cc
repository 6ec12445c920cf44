#include "idcal/calibration/identifiability.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include <gtest/gtest.h>

#include "idcal/core/error.h"
#include "idcal/data/csv_reader.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/synthetic_robot.h"

namespace idcal {
namespace {

PoseDataset Ur10Data() {
  return ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
}

class CompleteModels : public ::testing::TestWithParam<std::string> {};

// Position-only data on a 6R arm identify 27 parameters (4 per joint + 3 for the base
// position/orientation left after the first axis + the tool point); every complete model must
// find exactly that many on the shipped poses.
TEST_P(CompleteModels, FindRank27OnTheUr10Data) {
  const PoseDataset data = Ur10Data();
  const auto model = CreateKinematicModel(GetParam(), Ur10Geometry());
  const IdentifiabilityReport report =
      AnalyzeIdentifiability(*model, model->NominalParameters(), data.q);
  EXPECT_EQ(report.rank, 27);
  EXPECT_EQ(report.free.size(), 27u);
  EXPECT_EQ(report.fixed.size() + report.free.size(), static_cast<size_t>(model->NumParameters()));
  EXPECT_LT(report.condition_number, 1e4);
  EXPECT_GT(report.o1, 0);
  EXPECT_NEAR(report.o2, 1.0 / report.condition_number, 1e-12);
  EXPECT_NEAR(report.o4, report.o3 * report.o2, 1e-12);
  // The tool point is visited first and is identifiable in every model.
  for (const char* name : {"tool_x", "tool_y", "tool_z", "p0_x", "p0_y", "p0_z"}) {
    const int k = model->FindParameter(name);
    if (k < 0) continue;
    EXPECT_EQ(std::count(report.fixed.begin(), report.fixed.end(), k), 0) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Ur10, CompleteModels, ::testing::Values("mdh", "poe", "cpc", "mcpc"));

TEST(Identifiability, DhLacksTheParallelAxisParameters) {
  const PoseDataset data = Ur10Data();
  const auto model = CreateKinematicModel("dh", Ur10Geometry());
  const IdentifiabilityReport report =
      AnalyzeIdentifiability(*model, model->NominalParameters(), data.q);
  EXPECT_EQ(report.rank, 25);
  EXPECT_EQ(report.free.size(), 25u);
  // Offsets along parallel axes 2, 3, 4 add up: only one of d2, d3, d4 survives.
  int kept_d = 0;
  for (const char* name : {"d2", "d3", "d4"}) {
    const int k = model->FindParameter(name);
    kept_d += std::count(report.free.begin(), report.free.end(), k);
  }
  EXPECT_EQ(kept_d, 1);
}

// The greedy rule by its definition: one eigendecomposition per candidate (what
// AnalyzeIdentifiability did before it tested Schur complements of a growing Cholesky factor).
std::vector<int> FreeByEigenvalues(const KinematicModel& model, const Eigen::VectorXd& params,
                                   const MeasurementSet& data, const IdentifiabilityOptions& options) {
  const Eigen::MatrixXd raw = IdentificationGram(model, params, data);
  const Eigen::VectorXd norms = raw.diagonal().cwiseMax(0.0).cwiseSqrt();
  const int n = model.NumParameters();
  Eigen::VectorXd scale(n);
  for (int c = 0; c < n; ++c) {
    scale(c) = norms(c) > options.zero_column_tolerance * norms.maxCoeff() ? 1.0 / norms(c) : 0.0;
  }
  const Eigen::MatrixXd gram = scale.asDiagonal() * raw * scale.asDiagonal();
  const double s1 = std::sqrt(std::max(
      0.0, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gram, Eigen::EigenvaluesOnly).eigenvalues()(n - 1)));
  const double floor = options.rank_tolerance * s1;
  std::vector<int> kept;
  for (int index : model.IdentificationPriority()) {
    if (scale(index) == 0) continue;
    std::vector<int> trial = kept;
    trial.push_back(index);
    Eigen::MatrixXd sub(trial.size(), trial.size());
    for (size_t r = 0; r < trial.size(); ++r) {
      for (size_t c = 0; c < trial.size(); ++c) sub(r, c) = gram(trial[r], trial[c]);
    }
    const double lambda =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sub, Eigen::EigenvaluesOnly).eigenvalues()(0);
    if (lambda > floor * floor) kept = trial;
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

TEST(Identifiability, GreedyChoiceEqualsTheEigenvalueRule) {
  const PoseDataset data = Ur10Data();
  int cases = 0, rank_deficient = 0;
  for (const std::string name : {"dh", "mdh", "poe", "cpc", "mcpc"}) {
    const auto model = CreateKinematicModel(name, Ur10Geometry());
    for (int poses : {1, 2, 3, 5, 8, 13, 20, 60}) {
      for (double tolerance : {1e-2, 1e-4, 1e-6}) {
        IdentifiabilityOptions options;
        options.rank_tolerance = tolerance;
        const MeasurementSet set =
            MeasurementSet::Positions(data.q.topRows(poses), data.measured.topRows(poses));
        const IdentifiabilityReport report =
            AnalyzeIdentifiability(*model, model->NominalParameters(), set, options);
        EXPECT_EQ(report.free, FreeByEigenvalues(*model, model->NominalParameters(), set, options))
            << name << ", " << poses << " poses, rank tolerance " << tolerance;
        rank_deficient += static_cast<int>(report.free.size()) < 27;
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 120);
  EXPECT_GT(rank_deficient, 40);  // the comparison covers many rejections, not only full rank
}

TEST(Identifiability, FewPosesLowerTheRank) {
  const PoseDataset data = Ur10Data();
  const auto model = CreateKinematicModel("mdh", Ur10Geometry());
  // Three poses give 9 equations: at most 9 parameters can be determined.
  const IdentifiabilityReport report =
      AnalyzeIdentifiability(*model, model->NominalParameters(), data.q.topRows(3));
  EXPECT_LE(report.rank, 9);
  EXPECT_EQ(static_cast<int>(report.free.size()), report.rank);
}

TEST(Identifiability, ForcedParametersAreFixed) {
  const PoseDataset data = Ur10Data();
  const auto model = CreateKinematicModel("mdh", Ur10Geometry());
  IdentifiabilityOptions options;
  options.force_fixed = {"a2", "tool_z"};
  const IdentifiabilityReport report =
      AnalyzeIdentifiability(*model, model->NominalParameters(), data.q, options);
  for (const char* name : {"a2", "tool_z"}) {
    EXPECT_EQ(std::count(report.fixed.begin(), report.fixed.end(), model->FindParameter(name)), 1);
  }
  // Nothing can stand in for a2, so the free set shrinks by one; tool_z's role is taken over by
  // the offset along the last axis (d6), which the rule then keeps.
  EXPECT_EQ(report.free.size(), 26u);
  EXPECT_EQ(std::count(report.free.begin(), report.free.end(), model->FindParameter("d6")), 1);
  options.force_fixed = {"nonexistent"};
  EXPECT_THROW(AnalyzeIdentifiability(*model, model->NominalParameters(), data.q, options),
               InputError);
}

TEST(Identifiability, JacobianIsStackedPerPose) {
  const PoseDataset data = Ur10Data();
  const auto model = CreateKinematicModel("cpc", Ur10Geometry());
  const Eigen::MatrixXd J = StackedPositionJacobian(*model, model->NominalParameters(), data.q);
  ASSERT_EQ(J.rows(), 3 * data.NumPoses());
  EXPECT_EQ(J.middleRows(3 * 5, 3),
            model->PositionJacobian(model->NominalParameters(), data.q.row(5).transpose()));
}

TEST(Identifiability, OptionsAreValidated) {
  IdentifiabilityOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.rank_tolerance = 0;
  EXPECT_FALSE(options.IsValid(&error));
  const auto model = CreateKinematicModel("dh", Ur10Geometry());
  EXPECT_THROW(AnalyzeIdentifiability(*model, model->NominalParameters(), Eigen::MatrixXd(0, 6)),
               std::invalid_argument);
}

}  // namespace
}  // namespace idcal
