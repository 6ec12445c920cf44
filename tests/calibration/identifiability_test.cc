#include "idcal/calibration/identifiability.h"

#include <algorithm>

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
