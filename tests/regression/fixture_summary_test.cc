// End-to-end parity with tests/fixtures/sklearn/summary.json: the factory's default learners on
// the fixture split, scored by idcal's metrics, reproduce scikit-learn's MAE, MSE, R^2 and the
// position error of the compensated residual.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "fixture_table.h"
#include "idcal/data/csv_reader.h"
#include "idcal/regression/metrics.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {
namespace {

// The number after "key": inside the object of `section` in summary.json (flat, known layout).
double SummaryValue(const std::string& section, const std::string& key) {
  std::ifstream in(testing_util::FixturePath("summary.json"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const size_t start = text.find("\"" + section + "\"");
  const size_t at = text.find("\"" + key + "\"", start);
  if (start == std::string::npos || at == std::string::npos) {
    throw std::runtime_error("summary.json has no " + section + "." + key);
  }
  return std::strtod(text.c_str() + text.find(':', at) + 1, nullptr);
}


class SummaryParity : public ::testing::TestWithParam<std::string> {};

TEST_P(SummaryParity, DefaultLearnerReproducesTheReferenceScores) {
  const testing_util::Ur10Split split = testing_util::LoadSplit();
  auto model = CreatePerAxisRegressor(GetParam());
  model->Train(split.x_train, split.y_train);
  const RegressionMetrics m = EvaluateRegression(split.y_test, model->Predict(split.x_test));
  const auto near = [](double actual, double expected) {
    EXPECT_NEAR(actual, expected, 1e-9 * std::max(1.0, std::abs(expected)));
  };
  near(m.mean_mae, SummaryValue(GetParam(), "mae"));
  near(m.mean_mse, SummaryValue(GetParam(), "mse"));
  near(m.mean_r2, SummaryValue(GetParam(), "r2"));
  near(m.position.mean_mm, SummaryValue(GetParam(), "pos_mean"));
  near(m.position.max_mm, SummaryValue(GetParam(), "pos_max"));
}

INSTANTIATE_TEST_SUITE_P(Fixtures, SummaryParity,
                         ::testing::Values("gbdt", "bayesian_ridge", "svr"));

TEST(SummaryParity, UncompensatedResidualNorm) {
  const testing_util::Ur10Split split = testing_util::LoadSplit();
  const RegressionMetrics m =
      EvaluateRegression(split.y_test, Eigen::MatrixXd::Zero(split.y_test.rows(), 3));
  EXPECT_NEAR(m.position.mean_mm, SummaryValue("uncompensated", "pos_mean"), 1e-12);
  EXPECT_NEAR(m.position.max_mm, SummaryValue("uncompensated", "pos_max"), 1e-12);
}

}  // namespace
}  // namespace idcal
