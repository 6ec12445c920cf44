#include "idcal/regression/bayesian_ridge_regressor.h"

#include <gtest/gtest.h>

#include "fixture_table.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "idcal/core/error.h"
#include "idcal/core/random.h"
#include "idcal/data/csv_reader.h"
#include "idcal/regression/per_axis_regressor.h"

namespace idcal {
namespace {

const std::string kSourceDir = IDCAL_SOURCE_DIR;

using testing_util::ReadPredictions;

Eigen::MatrixXd RandomNormal(Rng& rng, int rows, int cols) {
  Eigen::MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) M(i, j) = rng.Normal();
  }
  return M;
}

TEST(BayesianRidgeTest, MatchesScikitLearnOnFixtureSplit) {
  const PoseDataset data = ReadPoseCsv(kSourceDir + "/data/ur10/ur10_laser_tracker.csv");
  ASSERT_TRUE(data.residual.has_value());
  const int m = data.NumPoses(), train = 42, test = m - train;
  ASSERT_EQ(test, 18);
  std::vector<long long> ids;
  const Eigen::MatrixXd expected =
      ReadPredictions(kSourceDir + "/tests/fixtures/sklearn/bayesian_ridge_test_predictions.csv",
                      &ids);
  ASSERT_EQ(expected.rows(), test);
  for (int i = 0; i < test; ++i) ASSERT_EQ(ids[i], data.ids[train + i]);

  PerAxisRegressor model(NewBayesianRidgeRegressor());
  model.Train(data.q.topRows(train), data.residual->topRows(train));
  const Eigen::MatrixXd predicted = model.Predict(data.q.bottomRows(test));
  for (int k = 0; k < 3; ++k) {
    const double diff = (predicted.col(k) - expected.col(k)).cwiseAbs().maxCoeff();
    std::printf("bayesian_ridge parity axis %d: max |diff| = %.3g\n", k, diff);
    EXPECT_LT(diff, 1e-6) << "axis " << k;
  }
}

TEST(BayesianRidgeTest, RecoversLinearFunctionAndNoiseLevel) {
  Rng rng(7);
  const int m = 400;
  const Eigen::MatrixXd X = RandomNormal(rng, m, 4);
  const Eigen::Vector4d a(1.5, -2.0, 0.25, 0.0);
  const double noise = 0.01;
  Eigen::VectorXd y = (X * a).array() + 3.0;
  for (int i = 0; i < m; ++i) y(i) += noise * rng.Normal();

  auto model = NewBayesianRidgeRegressor();
  model->Train(X, y);
  ASSERT_TRUE(model->HasVariance());
  const Eigen::MatrixXd Xt = RandomNormal(rng, 20, 4);
  const Eigen::VectorXd truth = (Xt * a).array() + 3.0;
  EXPECT_LT((model->Predict(Xt).col(0) - truth).cwiseAbs().maxCoeff(), 5e-3);
  // Predictive variance ~ noise^2 near the data (the posterior part is O(noise^2 / m)).
  const Eigen::VectorXd var = model->PredictVariance(Xt).col(0);
  EXPECT_GT(var.minCoeff(), 0.7 * noise * noise);
  EXPECT_LT(var.maxCoeff(), 1.5 * noise * noise);
}

TEST(BayesianRidgeTest, FitsThroughOriginWithoutIntercept) {
  Rng rng(3);
  const Eigen::MatrixXd X = RandomNormal(rng, 50, 3).array() + 5.0;
  const Eigen::Vector3d a(0.5, -1.0, 2.0);
  const Eigen::VectorXd y = X * a;
  BayesianRidgeOptions options;
  options.fit_intercept = false;
  auto model = NewBayesianRidgeRegressor(options);
  model->Train(X, y);
  const Eigen::MatrixXd probe = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_LT((model->Predict(probe).col(0) - a).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(model->Predict(Eigen::MatrixXd::Zero(1, 3))(0, 0), 0.0, 1e-12);
}

TEST(BayesianRidgeTest, VarianceIsSmallestNearTheTrainingMean) {
  Rng rng(11);
  const Eigen::MatrixXd X = (RandomNormal(rng, 60, 2).array() + 10.0).matrix();
  Eigen::VectorXd y = X.col(0) - X.col(1);
  for (int i = 0; i < y.size(); ++i) y(i) += 0.1 * rng.Normal();
  auto model = NewBayesianRidgeRegressor();
  model->Train(X, y);
  Eigen::MatrixXd probes(3, 2);
  probes << X.colwise().mean(), 0.0, 0.0, 20.0, 0.0;
  const Eigen::VectorXd var = model->PredictVariance(probes).col(0);
  EXPECT_LT(var(0), var(1));
  EXPECT_LT(var(0), var(2));
}

TEST(BayesianRidgeTest, FewerRowsThanColumnsKeepsPriorVarianceOffTheData) {
  Rng rng(5);
  Eigen::MatrixXd X = RandomNormal(rng, 3, 6);
  X.col(5).setConstant(1.0);  // e_5 is orthogonal to every centred row
  const Eigen::VectorXd y = X.col(0);
  auto model = NewBayesianRidgeRegressor();
  model->Train(X, y);
  EXPECT_LT((model->Predict(X).col(0) - y).cwiseAbs().maxCoeff(), 0.05);
  // Off the data the variance grows like 100 / lambda (the prior), not like 1 / alpha alone.
  const Eigen::RowVectorXd mean = X.colwise().mean();
  Eigen::RowVectorXd off = mean;
  off(5) += 10.0;
  EXPECT_GT(model->PredictVariance(off)(0, 0), model->PredictVariance(mean)(0, 0) + 1.0);
}

TEST(BayesianRidgeTest, IntegerWeightsEqualDuplicatedRows) {
  Rng rng(21);
  const int m = 25;
  const Eigen::MatrixXd X = RandomNormal(rng, m, 3);
  Eigen::VectorXd y(m), w(m);
  for (int i = 0; i < m; ++i) {
    y(i) = X(i, 0) - 0.5 * X(i, 2) + 0.3 * rng.Normal();
    w(i) = static_cast<double>(i % 4);  // 0, 1, 2, 3: includes dropped rows
  }
  std::vector<int> rows;
  for (int i = 0; i < m; ++i) {
    for (int c = 0; c < static_cast<int>(w(i)); ++c) rows.push_back(i);
  }
  Eigen::MatrixXd Xd(static_cast<Eigen::Index>(rows.size()), 3);
  Eigen::VectorXd yd(static_cast<Eigen::Index>(rows.size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    Xd.row(static_cast<Eigen::Index>(r)) = X.row(rows[r]);
    yd(static_cast<Eigen::Index>(r)) = y(rows[r]);
  }
  auto weighted = NewBayesianRidgeRegressor();
  auto duplicated = NewBayesianRidgeRegressor();
  weighted->Train(X, y, w);
  duplicated->Train(Xd, yd);
  const Eigen::MatrixXd probe = RandomNormal(rng, 10, 3);
  EXPECT_LT((weighted->Predict(probe) - duplicated->Predict(probe)).cwiseAbs().maxCoeff(), 1e-10);
  const Eigen::MatrixXd vw = weighted->PredictVariance(probe);
  const Eigen::MatrixXd vd = duplicated->PredictVariance(probe);
  EXPECT_LT(((vw - vd).array() / vd.array()).abs().maxCoeff(), 1e-9);
}

TEST(BayesianRidgeTest, UnitWeightsEqualNoWeights) {
  Rng rng(2);
  const Eigen::MatrixXd X = RandomNormal(rng, 30, 2);
  const Eigen::VectorXd y = RandomNormal(rng, 30, 1).col(0) + X.col(1);
  auto a = NewBayesianRidgeRegressor();
  auto b = NewBayesianRidgeRegressor();
  a->Train(X, y);
  b->Train(X, y, Eigen::VectorXd::Ones(30));
  EXPECT_EQ(a->Predict(X), b->Predict(X));
  EXPECT_TRUE(a->SupportsWeights());
}

TEST(BayesianRidgeTest, ConstantTargetGivesConstantPrediction) {
  Rng rng(4);
  const Eigen::MatrixXd X = RandomNormal(rng, 10, 2);
  auto model = NewBayesianRidgeRegressor();
  model->Train(X, Eigen::VectorXd::Constant(10, 2.5));
  EXPECT_LT((model->Predict(X).array() - 2.5).abs().maxCoeff(), 1e-9);
}

TEST(BayesianRidgeTest, CloneIsUntrainedWithSameOptions) {
  Rng rng(8);
  const Eigen::MatrixXd X = RandomNormal(rng, 20, 2);
  const Eigen::VectorXd y = X.col(0) + 0.1 * RandomNormal(rng, 20, 1).col(0);
  BayesianRidgeOptions options;
  options.lambda_init = 5.0;
  options.max_iter = 3;
  auto model = NewBayesianRidgeRegressor(options);
  model->Train(X, y);
  auto copy = model->Clone();
  EXPECT_FALSE(copy->IsTrained());
  EXPECT_EQ(copy->Name(), "bayesian_ridge");
  copy->Train(X, y);
  EXPECT_EQ(copy->Predict(X), model->Predict(X));
}

TEST(BayesianRidgeTest, FromParamsReadsAndRejects) {
  const BayesianRidgeOptions defaults = BayesianRidgeOptions::FromParams(ParamMap());
  const std::vector<DescribedField> specs = DescribeObject(defaults);
  EXPECT_EQ(defaults.max_iter, 300);
  EXPECT_EQ(defaults.tol, 1e-3);
  EXPECT_EQ(defaults.alpha_init, 0.0);
  EXPECT_TRUE(defaults.fit_intercept);
  ASSERT_EQ(specs.size(), 9u);
  EXPECT_EQ(specs[0].path, "max_iter");

  const BayesianRidgeOptions set = BayesianRidgeOptions::FromParams(
      {{"max_iter", 50LL}, {"lambda_2", 1e-3}, {"alpha_init", 2LL}, {"fit_intercept", false}});
  EXPECT_EQ(set.max_iter, 50);
  EXPECT_EQ(set.lambda_2, 1e-3);
  EXPECT_EQ(set.alpha_init, 2.0);
  EXPECT_FALSE(set.fit_intercept);

  EXPECT_THROW(BayesianRidgeOptions::FromParams({{"n_iter", 10LL}}), InputError);
  EXPECT_THROW(BayesianRidgeOptions::FromParams({{"max_iter", 0LL}}), InputError);
  EXPECT_THROW(BayesianRidgeOptions::FromParams({{"tol", -1.0}}), InputError);
  EXPECT_THROW(BayesianRidgeOptions::FromParams({{"lambda_init", 0.0}}), InputError);
  EXPECT_THROW(BayesianRidgeOptions::FromParams({{"alpha_1", std::string("x")}}), InputError);
  EXPECT_THROW(BayesianRidgeOptions::FromParams({{"fit_intercept", 1LL}}), InputError);
}

TEST(BayesianRidgeTest, RejectsBadShapesAndOptions) {
  auto model = NewBayesianRidgeRegressor();
  EXPECT_THROW(model->Predict(Eigen::MatrixXd::Zero(2, 2)), std::logic_error);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(3, 2), Eigen::VectorXd::Zero(4)),
               std::invalid_argument);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(3, 2), Eigen::MatrixXd::Zero(3, 2)),
               std::invalid_argument);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(3, 2), Eigen::VectorXd::Zero(3),
                            Eigen::VectorXd::Constant(3, -1.0)),
               std::invalid_argument);
  model->Train(Eigen::MatrixXd::Random(5, 2), Eigen::VectorXd::Random(5));
  EXPECT_THROW(model->Predict(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  BayesianRidgeOptions bad;
  bad.tol = -1.0;
  EXPECT_THROW(NewBayesianRidgeRegressor(bad), std::invalid_argument);
}

}  // namespace
}  // namespace idcal
