#include "idcal/regression/metrics.h"

#include <gtest/gtest.h>

namespace idcal {
namespace {

TEST(RegressionMetrics, MatchHandComputedValues) {
  Eigen::MatrixXd truth(4, 2), pred(4, 2);
  truth << 1, 0, 2, 0, 3, 0, 4, 0;
  pred << 1, 0, 2, 1, 4, 0, 4, -1;
  const RegressionMetrics m = EvaluateRegression(truth, pred);
  EXPECT_DOUBLE_EQ(m.mae(0), 0.25);
  EXPECT_DOUBLE_EQ(m.mse(0), 0.25);
  EXPECT_DOUBLE_EQ(m.r2(0), 1.0 - 1.0 / 5.0);  // SS_res 1, SS_tot 5
  EXPECT_DOUBLE_EQ(m.mae(1), 0.5);
  EXPECT_DOUBLE_EQ(m.r2(1), 0.0);  // constant truth, imperfect prediction
  EXPECT_DOUBLE_EQ(m.mean_mae, 0.375);
  EXPECT_DOUBLE_EQ(m.mean_r2, 0.4);
  EXPECT_EQ(m.position.n, 4);
  EXPECT_DOUBLE_EQ(m.position.max_mm, 1.0);
  EXPECT_DOUBLE_EQ(m.position.mean_mm, 0.75);
}

TEST(RegressionMetrics, PerfectPredictionAndErrors) {
  const Eigen::MatrixXd truth = Eigen::MatrixXd::Constant(3, 3, 2.0);
  const RegressionMetrics m = EvaluateRegression(truth, truth);
  EXPECT_DOUBLE_EQ(m.mean_r2, 1.0);
  EXPECT_DOUBLE_EQ(m.mean_mse, 0.0);
  EXPECT_THROW(EvaluateRegression(truth, Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  EXPECT_THROW(EvaluateRegression(Eigen::MatrixXd(0, 3), Eigen::MatrixXd(0, 3)),
               std::invalid_argument);
  const JsonValue json = ToJson(m);
  EXPECT_DOUBLE_EQ(json.Find("r2")->AsNumber(), 1.0);
  EXPECT_EQ(json.Find("mae_per_axis")->Size(), 3u);
}

}  // namespace
}  // namespace idcal
