#include "idcal/core/error_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace idcal {
namespace {

TEST(PositionErrorStatsTest, UsesRowNormsOfTheDifference) {
  Eigen::MatrixXd predicted(4, 3), measured(4, 3);
  predicted << 0, 0, 0,  //
      1, 1, 1,           //
      10, 20, 30,        //
      -5, 0, 2;
  // Differences with norms 5, 0, 13 and 2 (3-4-0, 0-0-0, 3-4-12, 0-0-2).
  measured << 3, 4, 0,  //
      1, 1, 1,          //
      13, 24, 42,       //
      -5, 0, 4;
  const ErrorStats stats = PositionErrorStats(predicted, measured);
  EXPECT_EQ(stats.n, 4);
  EXPECT_DOUBLE_EQ(stats.mean_mm, 5.0);
  EXPECT_DOUBLE_EQ(stats.max_mm, 13.0);
  EXPECT_DOUBLE_EQ(stats.rms_mm, std::sqrt((25.0 + 0.0 + 169.0 + 4.0) / 4.0));
  // Sorted 0, 2, 5, 13; position 0.95 * 3 = 2.85 -> 5 + 0.85 * 8.
  EXPECT_DOUBLE_EQ(stats.p95_mm, 11.8);
}

TEST(PositionErrorStatsTest, ShapeMismatchThrows) {
  EXPECT_THROW(PositionErrorStats(Eigen::MatrixXd::Zero(3, 3), Eigen::MatrixXd::Zero(2, 3)),
               std::invalid_argument);
  EXPECT_THROW(PositionErrorStats(Eigen::MatrixXd::Zero(3, 2), Eigen::MatrixXd::Zero(3, 2)),
               std::invalid_argument);
  EXPECT_THROW(PositionErrorStats(Eigen::MatrixXd::Zero(3, 3), Eigen::MatrixXd::Zero(3, 4)),
               std::invalid_argument);
}

TEST(PositionErrorStatsTest, EmptyGivesZeros) {
  const ErrorStats stats = PositionErrorStats(Eigen::MatrixXd(0, 3), Eigen::MatrixXd(0, 3));
  EXPECT_EQ(stats.n, 0);
  EXPECT_EQ(stats.mean_mm, 0.0);
  EXPECT_EQ(stats.max_mm, 0.0);
  EXPECT_EQ(stats.rms_mm, 0.0);
  EXPECT_EQ(stats.p95_mm, 0.0);
  EXPECT_EQ(PositionErrorStats(Eigen::MatrixXd(), Eigen::MatrixXd()).n, 0);
}

TEST(StatsOfNormsTest, PercentileMatchesNumpyLinearInterpolation) {
  // numpy.percentile(np.arange(1, 21), 95) == 19.05 (position 0.95 * 19 = 18.05).
  Eigen::VectorXd norms(20);
  for (int i = 0; i < 20; ++i) norms(i) = 20 - i;  // unsorted input
  const ErrorStats stats = StatsOfNorms(norms);
  EXPECT_EQ(stats.n, 20);
  EXPECT_NEAR(stats.p95_mm, 19.05, 1e-12);
  EXPECT_DOUBLE_EQ(stats.mean_mm, 10.5);
  EXPECT_DOUBLE_EQ(stats.max_mm, 20.0);
  EXPECT_DOUBLE_EQ(stats.rms_mm, std::sqrt(2870.0 / 20.0));  // sum of squares 1..20 = 2870
}

TEST(StatsOfNormsTest, SingleValue) {
  const ErrorStats stats = StatsOfNorms(Eigen::VectorXd::Constant(1, 2.5));
  EXPECT_EQ(stats.n, 1);
  EXPECT_EQ(stats.mean_mm, 2.5);
  EXPECT_EQ(stats.max_mm, 2.5);
  EXPECT_EQ(stats.rms_mm, 2.5);
  EXPECT_EQ(stats.p95_mm, 2.5);
}

TEST(StatsOfNormsTest, TwoValues) {
  Eigen::VectorXd norms(2);
  norms << 4.0, 2.0;
  EXPECT_DOUBLE_EQ(StatsOfNorms(norms).p95_mm, 3.9);  // 2 + 0.95 * 2
}

TEST(ErrorStatsJsonTest, HasTheFiveFieldsInOrder) {
  ErrorStats stats;
  stats.n = 3;
  stats.mean_mm = 1.25;
  stats.max_mm = 2.5;
  stats.rms_mm = 1.5;
  stats.p95_mm = 2.25;
  const JsonValue json = ToJson(stats);
  EXPECT_EQ(json.Keys(), (std::vector<std::string>{"n", "mean_mm", "max_mm", "rms_mm", "p95_mm"}));
  EXPECT_EQ(json.Find("n")->AsInteger(), 3);
  EXPECT_EQ(json.Find("mean_mm")->AsNumber(), 1.25);
  EXPECT_EQ(json.Find("max_mm")->AsNumber(), 2.5);
  EXPECT_EQ(json.Find("rms_mm")->AsNumber(), 1.5);
  EXPECT_EQ(json.Find("p95_mm")->AsNumber(), 2.25);
}

TEST(SummarizeTest, SampleStandardDeviation) {
  const MeanStd s = Summarize({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(32.0 / 7.0));  // squared deviations sum to 32
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
}

TEST(SummarizeTest, FewValues) {
  const MeanStd one = Summarize({3.5});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.mean, 3.5);
  EXPECT_EQ(one.std, 0.0);
  EXPECT_EQ(one.min, 3.5);
  EXPECT_EQ(one.max, 3.5);
  const MeanStd none = Summarize({});
  EXPECT_EQ(none.n, 0);
  EXPECT_EQ(none.mean, 0.0);
  EXPECT_EQ(none.std, 0.0);
}

TEST(SummarizeTest, Json) {
  const JsonValue json = ToJson(Summarize({1.0, 3.0}));
  EXPECT_EQ(json.Keys(), (std::vector<std::string>{"n", "mean", "std", "min", "max"}));
  EXPECT_EQ(json.Find("n")->AsInteger(), 2);
  EXPECT_EQ(json.Find("mean")->AsNumber(), 2.0);
  EXPECT_DOUBLE_EQ(json.Find("std")->AsNumber(), std::sqrt(2.0));
  EXPECT_EQ(json.Find("min")->AsNumber(), 1.0);
  EXPECT_EQ(json.Find("max")->AsNumber(), 3.0);
}

}  // namespace
}  // namespace idcal
