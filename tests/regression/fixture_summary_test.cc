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

struct FixtureSplit {
  FixtureSplit() {
    const PoseDataset data =
        ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
    X_train = data.q.topRows(42);
    Y_train = data.residual->topRows(42);
    X_test = data.q.bottomRows(18);
    Y_test = data.residual->bottomRows(18);
  }
  Eigen::MatrixXd X_train, Y_train, X_test, Y_test;
};

class SummaryParity : public ::testing::TestWithParam<std::string> {};

TEST_P(SummaryParity, DefaultLearnerReproducesTheReferenceScores) {
  const FixtureSplit split;
  auto model = CreatePerAxisRegressor(GetParam());
  model->Train(split.X_train, split.Y_train);
  const RegressionMetrics m = EvaluateRegression(split.Y_test, model->Predict(split.X_test));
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
  const FixtureSplit split;
  const RegressionMetrics m =
      EvaluateRegression(split.Y_test, Eigen::MatrixXd::Zero(split.Y_test.rows(), 3));
  EXPECT_NEAR(m.position.mean_mm, SummaryValue("uncompensated", "pos_mean"), 1e-12);
  EXPECT_NEAR(m.position.max_mm, SummaryValue("uncompensated", "pos_max"), 1e-12);
}

}  // namespace
}  // namespace idcal
