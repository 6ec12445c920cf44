#include "idcal/regression/mlp_regressor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "idcal/core/error.h"
#include "idcal/core/random.h"
#include "idcal/data/csv_reader.h"
#include "idcal/regression/per_axis_regressor.h"
#include "idcal/regression/standardized_regressor.h"

namespace idcal {
namespace {

Eigen::MatrixXd UniformMatrix(int rows, int cols, double lo, double hi, uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd X(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) X(i, j) = rng.Uniform(lo, hi);
  }
  return X;
}

double Rmse(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return std::sqrt((a - b).squaredNorm() / static_cast<double>(a.size()));
}

// Central differences (L(p + h e_j) - L(p - h e_j)) / 2h against the back-propagated gradient.
TEST(MlpLossTest, GradientMatchesFiniteDifferences) {
  const Eigen::MatrixXd X = UniformMatrix(12, 3, -2, 2, 1);
  const Eigen::VectorXd y = UniformMatrix(12, 1, -1, 1, 2).col(0);
  const Eigen::VectorXd w = UniformMatrix(12, 1, 0.2, 3, 3).col(0);
  for (MlpActivation activation :
       {MlpActivation::kRelu, MlpActivation::kTanh, MlpActivation::kLogistic}) {
    for (int hidden2 : {0, 4}) {
      MlpOptions options;
      options.hidden1 = 5;
      options.hidden2 = hidden2;
      options.activation = activation;
      options.alpha = 0.3;
      options.seed = 7;
      const Eigen::VectorXd p = MlpInitialParameters(options, 3);
      ASSERT_EQ(p.size(), MlpNumParameters(options, 3));
      Eigen::VectorXd gradient;
      const double loss = MlpLoss(options, X, y, w, p, &gradient);
      EXPECT_DOUBLE_EQ(loss, MlpLoss(options, X, y, w, p, nullptr));
      const double h = 1e-6;
      for (Eigen::Index j = 0; j < p.size(); ++j) {
        Eigen::VectorXd plus = p, minus = p;
        plus(j) += h;
        minus(j) -= h;
        const double numeric =
            (MlpLoss(options, X, y, w, plus, nullptr) - MlpLoss(options, X, y, w, minus, nullptr)) /
            (2 * h);
        EXPECT_NEAR(gradient(j), numeric, 1e-6 * std::max(1.0, std::abs(numeric)))
            << MlpActivationName(activation) << " hidden2=" << hidden2 << " parameter " << j;
      }
    }
  }
}

TEST(MlpLossTest, WeightTwoEqualsDuplicatedRowAndZeroWeightDropsRow) {
  MlpOptions options;
  options.hidden1 = 4;
  options.alpha = 0.5;
  const Eigen::MatrixXd X = UniformMatrix(5, 2, -1, 1, 4);
  const Eigen::VectorXd y = UniformMatrix(5, 1, -1, 1, 5).col(0);
  const Eigen::VectorXd p = MlpInitialParameters(options, 2);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(5);
  w(1) = 2;
  w(3) = 0;
  // Rows 0, 1, 1, 2, 4: row 1 duplicated, row 3 dropped.
  const std::vector<int> rows = {0, 1, 1, 2, 4};
  const double duplicated =
      MlpLoss(options, X(rows, Eigen::all), y(rows), Eigen::VectorXd::Ones(5), p, nullptr);
  EXPECT_NEAR(MlpLoss(options, X, y, w, p, nullptr), duplicated, 1e-14);
}

MlpOptions SmallTanhNet() {
  MlpOptions options;
  options.hidden1 = 16;
  options.activation = MlpActivation::kTanh;
  options.max_iter = 2000;
  options.tol = 1e-7;
  options.gtol = 1e-7;
  return options;
}

TEST(MlpRegressorTest, FitsAConstant) {
  const Eigen::MatrixXd X = UniformMatrix(20, 2, -1, 1, 6);
  const Eigen::VectorXd y = Eigen::VectorXd::Constant(20, 3.0);
  for (MlpSolver solver : {MlpSolver::kLbfgs, MlpSolver::kAdam}) {
    MlpOptions options = SmallTanhNet();
    options.solver = solver;
    options.learning_rate_init = 0.01;
    options.n_iter_no_change = 50;
    auto model = NewMlpRegressor(options);
    model->Train(X, y);
    const Eigen::MatrixXd prediction = model->Predict(UniformMatrix(10, 2, -1, 1, 7));
    EXPECT_LT((prediction.array() - 3.0).abs().maxCoeff(), 0.05) << MlpSolverName(solver);
  }
}

TEST(MlpRegressorTest, RecoversSineWithLbfgs) {
  Eigen::MatrixXd X(40, 1);
  for (int i = 0; i < 40; ++i) X(i, 0) = -3.0 + 6.0 * i / 39.0;
  const Eigen::VectorXd y = X.col(0).array().sin();
  auto model = NewMlpRegressor(SmallTanhNet());
  model->Train(X, y);
  const Eigen::MatrixXd X_test = UniformMatrix(50, 1, -2.9, 2.9, 8);
  const Eigen::VectorXd truth = X_test.col(0).array().sin();
  EXPECT_LT(Rmse(model->Predict(X_test).col(0), truth), 0.03);
}

TEST(MlpRegressorTest, RecoversSmooth2DFunctionWithTwoLayersAndAdam) {
  const Eigen::MatrixXd X = UniformMatrix(150, 2, -2, 2, 9);
  auto f = [](const Eigen::MatrixXd& P) -> Eigen::VectorXd {
    return (P.col(0).array().sin() * (0.5 * P.col(1).array()).cos()).matrix();
  };
  MlpOptions options;
  options.hidden1 = 24;
  options.hidden2 = 12;
  options.activation = MlpActivation::kTanh;
  options.solver = MlpSolver::kAdam;
  options.learning_rate_init = 0.01;
  options.batch_size = 32;
  options.max_iter = 400;
  options.tol = 1e-6;
  options.n_iter_no_change = 20;
  auto model = NewMlpRegressor(options);
  model->Train(X, f(X));
  const Eigen::MatrixXd X_test = UniformMatrix(100, 2, -1.8, 1.8, 10);
  EXPECT_LT(Rmse(model->Predict(X_test).col(0), f(X_test)), 0.08);
}

TEST(MlpRegressorTest, SameSeedGivesIdenticalPredictions) {
  const Eigen::MatrixXd X = UniformMatrix(30, 3, -1, 1, 11);
  const Eigen::VectorXd y = X.rowwise().sum().array().sin();
  const Eigen::MatrixXd X_test = UniformMatrix(10, 3, -1, 1, 12);
  for (MlpSolver solver : {MlpSolver::kLbfgs, MlpSolver::kAdam}) {
    MlpOptions options;
    options.hidden1 = 8;
    options.solver = solver;
    options.batch_size = 8;
    options.max_iter = 100;
    options.seed = 5;
    auto a = NewMlpRegressor(options);
    auto b = a->Clone();
    EXPECT_FALSE(b->IsTrained());
    a->Train(X, y);
    b->Train(X, y);
    EXPECT_EQ(a->Predict(X_test), b->Predict(X_test)) << MlpSolverName(solver);
    options.seed = 6;
    auto c = NewMlpRegressor(options);
    c->Train(X, y);
    EXPECT_NE(a->Predict(X_test), c->Predict(X_test)) << MlpSolverName(solver);
  }
}

// With a huge tol no epoch after the first counts as an improvement, so n_iter_no_change = 1
// stops Adam after exactly two epochs.
TEST(MlpRegressorTest, AdamStopsEarlyWithoutImprovement) {
  const Eigen::MatrixXd X = UniformMatrix(30, 2, -1, 1, 13);
  const Eigen::VectorXd y = X.col(0);
  MlpOptions options;
  options.hidden1 = 6;
  options.solver = MlpSolver::kAdam;
  options.batch_size = 10;
  options.tol = 1e3;
  options.n_iter_no_change = 1;
  options.max_iter = 100;
  auto early = NewMlpRegressor(options);
  early->Train(X, y);
  options.tol = 0;
  options.max_iter = 2;
  auto two_epochs = NewMlpRegressor(options);
  two_epochs->Train(X, y);
  EXPECT_EQ(early->Predict(X), two_epochs->Predict(X));
}

TEST(MlpRegressorTest, SampleWeightsPullTheFit) {
  // Two conflicting targets at the same input: the weighted mean wins.
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(2, 1);
  Eigen::VectorXd y(2), w(2);
  y << 0.0, 1.0;
  w << 1.0, 3.0;
  MlpOptions options = SmallTanhNet();
  options.hidden1 = 3;
  auto model = NewMlpRegressor(options);
  model->Train(X, y, w);
  EXPECT_NEAR(model->Predict(Eigen::MatrixXd::Zero(1, 1))(0, 0), 0.75, 1e-3);
}

TEST(MlpRegressorTest, ShapeErrors) {
  auto model = NewMlpRegressor(MlpOptions());
  EXPECT_EQ(model->Name(), "mlp");
  EXPECT_THROW(model->Predict(Eigen::MatrixXd::Zero(1, 2)), std::logic_error);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(4, 2), Eigen::MatrixXd::Zero(4, 2)),
               std::invalid_argument);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(4, 2), Eigen::MatrixXd::Zero(3, 1)),
               std::invalid_argument);
  model->Train(UniformMatrix(4, 2, 0, 1, 14), Eigen::MatrixXd::Ones(4, 1));
  EXPECT_THROW(model->Predict(Eigen::MatrixXd::Zero(1, 3)), std::invalid_argument);
  EXPECT_EQ(model->Predict(Eigen::MatrixXd::Zero(3, 2)).rows(), 3);
}

TEST(MlpOptionsTest, FromParams) {
  const MlpOptions defaults = MlpOptions::FromParams(ParamMap());
  const std::vector<DescribedField> specs = DescribeObject(defaults);
  EXPECT_EQ(defaults.hidden1, 32);
  EXPECT_EQ(defaults.hidden2, 0);
  EXPECT_EQ(defaults.activation, MlpActivation::kRelu);
  EXPECT_EQ(defaults.solver, MlpSolver::kLbfgs);
  EXPECT_EQ(defaults.EffectiveMaxIter(), 500);
  EXPECT_EQ(specs.size(), 16u);

  const MlpOptions set = MlpOptions::FromParams({{"hidden1", 10LL},
                                                 {"hidden2", 5.0},
                                                 {"activation", std::string("logistic")},
                                                 {"solver", std::string("adam")},
                                                 {"alpha", 0.01},
                                                 {"shuffle", false},
                                                 {"seed", 3LL}});
  EXPECT_EQ(set.hidden1, 10);
  EXPECT_EQ(set.hidden2, 5);
  EXPECT_EQ(set.activation, MlpActivation::kLogistic);
  EXPECT_EQ(set.solver, MlpSolver::kAdam);
  EXPECT_EQ(set.EffectiveMaxIter(), 200);
  EXPECT_DOUBLE_EQ(set.alpha, 0.01);
  EXPECT_FALSE(set.shuffle);
  EXPECT_EQ(set.seed, 3u);

  EXPECT_THROW(MlpOptions::FromParams({{"hidden_layers", 2LL}}), InputError);
  EXPECT_THROW(MlpOptions::FromParams({{"hidden1", 0LL}}), InputError);
  EXPECT_THROW(MlpOptions::FromParams({{"activation", std::string("sigmoid")}}), InputError);
  EXPECT_THROW(MlpOptions::FromParams({{"alpha", -1.0}}), InputError);
  EXPECT_THROW(MlpOptions::FromParams({{"beta_1", 1.0}}), InputError);
  EXPECT_THROW(MlpOptions::FromParams({{"shuffle", 1LL}}), InputError);

  MlpOptions bad;
  bad.learning_rate_init = 0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("learning_rate_init"), std::string::npos);
  EXPECT_THROW(NewMlpRegressor(bad), std::invalid_argument);
}

TEST(MlpRegressorTest, Ur10SmokeTest) {
  const PoseDataset data =
      ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
  ASSERT_TRUE(data.residual.has_value());
  const Eigen::MatrixXd X = data.q.topRows(42);
  const Eigen::MatrixXd Y = data.residual->topRows(42);
  PerAxisRegressor model(
      std::make_unique<StandardizedRegressor>(NewMlpRegressor(MlpOptions()), true));
  model.Train(X, Y);
  const Eigen::MatrixXd train_prediction = model.Predict(X);
  const Eigen::MatrixXd test_prediction = model.Predict(data.q.bottomRows(18));
  EXPECT_TRUE(train_prediction.allFinite());
  EXPECT_TRUE(test_prediction.allFinite());
  for (int k = 0; k < 3; ++k) {
    const double variance = (Y.col(k).array() - Y.col(k).mean()).square().mean();
    const double mse = (train_prediction.col(k) - Y.col(k)).squaredNorm() / 42.0;
    EXPECT_LT(mse, 0.05 * variance) << "axis " << k;
  }
}

}  // namespace
}  // namespace idcal
