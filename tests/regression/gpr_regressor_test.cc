#include "idcal/regression/gpr_regressor.h"

#include <gtest/gtest.h>

#include <algorithm>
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

Eigen::MatrixXd SineInputs() {
  Eigen::MatrixXd X(25, 1);
  for (int i = 0; i < 25; ++i) X(i, 0) = -3.0 + 6.0 * i / 24.0;
  return X;
}

// Central differences of the LML against its analytic gradient, both kernels.
TEST(GprLmlTest, GradientMatchesFiniteDifferences) {
  const Eigen::MatrixXd X = UniformMatrix(15, 3, -1.5, 1.5, 1);
  const Eigen::VectorXd t =
      (X.col(0).array().sin() + 0.3 * X.col(1).array() + 0.1 * X.col(2).array().square()).matrix();
  const Eigen::VectorXd w = UniformMatrix(15, 1, 0.5, 2.0, 2).col(0);
  Eigen::VectorXd theta(5);
  theta << std::log(0.8), std::log(1.7), std::log(3.0), std::log(1.3), std::log(0.05);
  for (GprKernel kernel : {GprKernel::kRbf, GprKernel::kMatern52}) {
    Eigen::VectorXd gradient;
    const double lml = GprLogMarginalLikelihood(kernel, X, t, w, theta, &gradient);
    EXPECT_DOUBLE_EQ(lml, GprLogMarginalLikelihood(kernel, X, t, w, theta, nullptr));
    const double h = 1e-5;
    for (Eigen::Index j = 0; j < theta.size(); ++j) {
      Eigen::VectorXd plus = theta, minus = theta;
      plus(j) += h;
      minus(j) -= h;
      const double numeric = (GprLogMarginalLikelihood(kernel, X, t, w, plus, nullptr) -
                              GprLogMarginalLikelihood(kernel, X, t, w, minus, nullptr)) /
                             (2 * h);
      EXPECT_NEAR(gradient(j), numeric, 1e-6 * std::max(1.0, std::abs(numeric)))
          << GprKernelName(kernel) << " parameter " << j;
    }
  }
}

TEST(GprRegressorTest, FitsAConstant) {
  const Eigen::MatrixXd X = UniformMatrix(15, 2, -1, 1, 3);
  const Eigen::VectorXd y = Eigen::VectorXd::Constant(15, 2.5);
  const Eigen::MatrixXd X_test = UniformMatrix(10, 2, -1, 1, 4);
  for (bool normalize : {true, false}) {
    GprOptions options;
    options.normalize_y = normalize;
    auto model = NewGprRegressor(options);
    model->Train(X, y);
    const Eigen::MatrixXd prediction = model->Predict(X_test);
    EXPECT_LT((prediction.array() - 2.5).abs().maxCoeff(), 1e-2) << "normalize_y " << normalize;
  }
}

TEST(GprRegressorTest, RecoversSineAndReportsVariance) {
  const Eigen::MatrixXd X = SineInputs();
  const Eigen::VectorXd y = X.col(0).array().sin();
  GprOptions options;
  GprRegressor model(options);
  model.Train(X, y);
  const Eigen::MatrixXd X_test = UniformMatrix(40, 1, -2.9, 2.9, 5);
  const Eigen::VectorXd truth = X_test.col(0).array().sin();
  EXPECT_LT(Rmse(model.Predict(X_test).col(0), truth), 1e-3);

  // Latent variance: tiny at the training inputs, the prior's far away.
  const Eigen::VectorXd at_train = model.PredictVariance(X).col(0);
  Eigen::MatrixXd far(2, 1);
  far << -30.0, 40.0;
  const Eigen::VectorXd at_far = model.PredictVariance(far).col(0);
  EXPECT_GE(at_train.minCoeff(), 0.0);
  EXPECT_LT(at_train.maxCoeff(), 1e-4);
  EXPECT_GT(at_far.minCoeff(), 0.1);
  EXPECT_GT(at_far.minCoeff(), 1e3 * at_train.maxCoeff());

  // include_noise adds the (rescaled) noise variance.
  options.include_noise = true;
  GprRegressor noisy(options);
  noisy.Train(X, y);
  const double y_var = (y.array() - y.mean()).square().mean();
  EXPECT_NEAR((noisy.PredictVariance(X) - model.PredictVariance(X)).maxCoeff(),
              noisy.noise_variance() * y_var, 1e-12);
}

TEST(GprRegressorTest, RecoversSmooth2DFunctionWithMatern) {
  const Eigen::MatrixXd X = UniformMatrix(60, 2, -2, 2, 6);
  auto f = [](const Eigen::MatrixXd& P) -> Eigen::VectorXd {
    return (P.col(0).array().sin() * (0.5 * P.col(1).array()).cos()).matrix();
  };
  GprOptions options;
  options.kernel = GprKernel::kMatern52;
  GprRegressor model(options);
  model.Train(X, f(X));
  const Eigen::MatrixXd X_test = UniformMatrix(100, 2, -1.8, 1.8, 7);
  EXPECT_LT(Rmse(model.Predict(X_test).col(0), f(X_test)), 0.02);
  EXPECT_TRUE(model.PredictVariance(X_test).allFinite());
}

TEST(GprRegressorTest, FittedHyperParametersAreConsistent) {
  const Eigen::MatrixXd X = UniformMatrix(20, 2, -1, 1, 8);
  const Eigen::VectorXd y = (X.col(0).array() * 2.0).sin() + 0.1 * X.col(1).array();
  GprOptions options;
  options.normalize_y = false;
  GprRegressor model(options);
  model.Train(X, y);
  Eigen::VectorXd theta(4);
  theta << model.length_scales().array().log(), std::log(model.signal_variance()),
      std::log(model.noise_variance());
  EXPECT_NEAR(
      model.log_marginal_likelihood(),
      GprLogMarginalLikelihood(GprKernel::kRbf, X, y, Eigen::VectorXd::Ones(20), theta, nullptr),
      1e-9);
  EXPECT_EQ(model.jitter(), 0.0);

  // More restarts (the same first start plus extra ones) never end with a lower LML.
  options.n_restarts = 0;
  GprRegressor single(options);
  single.Train(X, y);
  options.n_restarts = 5;
  GprRegressor many(options);
  many.Train(X, y);
  EXPECT_GE(many.log_marginal_likelihood(), single.log_marginal_likelihood() - 1e-9);
}

TEST(GprRegressorTest, SameSeedGivesIdenticalPredictions) {
  const Eigen::MatrixXd X = UniformMatrix(20, 3, -1, 1, 9);
  const Eigen::VectorXd y = X.rowwise().sum().array().sin();
  GprOptions options;
  options.seed = 4;
  auto a = NewGprRegressor(options);
  auto b = a->Clone();
  EXPECT_FALSE(b->IsTrained());
  a->Train(X, y);
  b->Train(X, y);
  const Eigen::MatrixXd X_test = UniformMatrix(5, 3, -1, 1, 10);
  EXPECT_EQ(a->Predict(X_test), b->Predict(X_test));
  EXPECT_EQ(a->PredictVariance(X_test), b->PredictVariance(X_test));
}

// Fixed hyper-parameters: weight 2 is exactly the row duplicated, weight 0 the row removed.
TEST(GprRegressorTest, SampleWeightsActThroughTheNoise) {
  const Eigen::MatrixXd X = UniformMatrix(8, 2, -1, 1, 11);
  const Eigen::VectorXd y = UniformMatrix(8, 1, -1, 1, 12).col(0);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(8);
  w(2) = 2;
  w(5) = 0;
  const std::vector<int> rows = {0, 1, 2, 2, 3, 4, 6, 7};
  GprOptions options;
  options.optimize = false;
  options.normalize_y = false;  // the duplicated rows would change a weighted std differently
  options.noise_variance = 0.2;
  GprRegressor weighted(options), duplicated(options);
  weighted.Train(X, y, w);
  duplicated.Train(X(rows, Eigen::all), y(rows));
  const Eigen::MatrixXd X_test = UniformMatrix(6, 2, -1.5, 1.5, 13);
  EXPECT_LT((weighted.Predict(X_test) - duplicated.Predict(X_test)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(
      (weighted.PredictVariance(X_test) - duplicated.PredictVariance(X_test)).cwiseAbs().maxCoeff(),
      1e-12);
}

TEST(GprRegressorTest, ShapeErrors) {
  auto model = NewGprRegressor(GprOptions());
  EXPECT_EQ(model->Name(), "gpr");
  EXPECT_TRUE(model->HasVariance());
  EXPECT_THROW(model->Predict(Eigen::MatrixXd::Zero(1, 2)), std::logic_error);
  EXPECT_THROW(model->PredictVariance(Eigen::MatrixXd::Zero(1, 2)), std::logic_error);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(4, 2), Eigen::MatrixXd::Zero(4, 2)),
               std::invalid_argument);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(4, 2), Eigen::MatrixXd::Zero(4, 1),
                            -Eigen::VectorXd::Ones(4)),
               std::invalid_argument);
  model->Train(UniformMatrix(4, 2, 0, 1, 14), Eigen::MatrixXd::Ones(4, 1));
  EXPECT_THROW(model->Predict(Eigen::MatrixXd::Zero(1, 3)), std::invalid_argument);
  EXPECT_EQ(model->PredictVariance(Eigen::MatrixXd::Zero(3, 2)).rows(), 3);
  EXPECT_THROW(GprLogMarginalLikelihood(GprKernel::kRbf, Eigen::MatrixXd::Zero(3, 2),
                                        Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3),
                                        Eigen::VectorXd::Zero(3), nullptr),
               std::invalid_argument);
}

TEST(GprOptionsTest, FromParams) {
  const GprOptions defaults = GprOptions::FromParams(ParamMap());
  const std::vector<DescribedField> specs = DescribeObject(defaults);
  EXPECT_EQ(defaults.kernel, GprKernel::kRbf);
  EXPECT_TRUE(defaults.normalize_y);
  EXPECT_EQ(defaults.n_restarts, 2);
  EXPECT_FALSE(defaults.include_noise);
  EXPECT_EQ(specs.size(), 16u);
  EXPECT_EQ(defaults.hyper_prior_sd, 0.0);  // maximum likelihood unless asked
  EXPECT_EQ(defaults.approximation, GprApproximation::kAuto);

  const GprOptions set = GprOptions::FromParams({{"kernel", std::string("matern52")},
                                                 {"n_restarts", 0LL},
                                                 {"include_noise", true},
                                                 {"noise_variance", 1e-3},
                                                 {"seed", 9LL}});
  EXPECT_EQ(set.kernel, GprKernel::kMatern52);
  EXPECT_EQ(set.n_restarts, 0);
  EXPECT_TRUE(set.include_noise);
  EXPECT_DOUBLE_EQ(set.noise_variance, 1e-3);
  EXPECT_EQ(set.seed, 9u);

  const GprOptions sparse = GprOptions::FromParams({{"approximation", std::string("sparse")},
                                                    {"inducing_points", 50LL},
                                                    {"hyper_rows", 70LL},
                                                    {"exact_max_rows", 90LL}});
  EXPECT_EQ(sparse.approximation, GprApproximation::kSparse);
  EXPECT_EQ(sparse.inducing_points, 50);
  EXPECT_EQ(sparse.hyper_rows, 70);
  EXPECT_EQ(sparse.exact_max_rows, 90);
  EXPECT_STREQ(GprApproximationName(GprApproximation::kExact), "exact");
  EXPECT_THROW(GprOptions::FromParams({{"approximation", std::string("fitc")}}), InputError);
  EXPECT_THROW(GprOptions::FromParams({{"inducing_points", 0LL}}), InputError);

  EXPECT_THROW(GprOptions::FromParams({{"restarts", 3LL}}), InputError);
  EXPECT_THROW(GprOptions::FromParams({{"kernel", std::string("linear")}}), InputError);
  EXPECT_THROW(GprOptions::FromParams({{"noise_variance", 100.0}}), InputError);
  EXPECT_THROW(GprOptions::FromParams({{"n_restarts", -1LL}}), InputError);
  EXPECT_THROW(GprOptions::FromParams({{"normalize_y", std::string("yes")}}), InputError);

  GprOptions bad;
  bad.length_scale = 0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("length_scale"), std::string::npos);
  EXPECT_THROW(NewGprRegressor(bad), std::invalid_argument);
}

// --- The sparse GP (approximation sparse, or auto above exact_max_rows). ---

// A smooth 6-input function like the benchmark's residuals: RMS 0.22 over the cube (the terms
// are orthogonal: sqrt(sum c^2 / 2)), plus noise of std 0.03.
Eigen::VectorXd SixJointFunction(const Eigen::MatrixXd& q) {
  return (0.2 * q.col(0).array().sin() + 0.16 * (q.col(1) + q.col(2)).array().sin() +
          0.12 * q.col(2).array().cos() + 0.1 * (q.col(3) - q.col(4)).array().sin() +
          0.08 * (2.0 * q.col(1)).array().cos() + 0.06 * (q.col(4) + q.col(5)).array().sin())
      .matrix();
}

Eigen::VectorXd WithNoise(const Eigen::VectorXd& f, double sigma, uint64_t seed) {
  Rng rng(seed);
  Eigen::VectorXd y = f;
  for (Eigen::Index i = 0; i < y.size(); ++i) y(i) += rng.Normal(0, sigma);
  return y;
}

double Std(const Eigen::VectorXd& y) {
  return std::sqrt((y.array() - y.mean()).square().mean());
}

// Fixed hyper-parameters, every row an inducing input and in the subset: FITC is the exact
// posterior, so only the Kmm jitter (1e-8 s2) and rounding separate the two.
TEST(GprSparseTest, EveryRowInducingEqualsTheExactPosterior) {
  const Eigen::MatrixXd X = UniformMatrix(120, 3, -2, 2, 21);
  const Eigen::VectorXd y = WithNoise(X.col(0).array().sin() * X.col(1).array().cos(), 0.05, 22);
  GprOptions options;
  options.optimize = false;
  options.length_scale = 0.7;
  options.approximation = GprApproximation::kExact;
  GprRegressor exact(options);
  exact.Train(X, y);
  options.approximation = GprApproximation::kSparse;
  options.inducing_points = 120;
  GprRegressor sparse(options);
  sparse.Train(X, y);
  ASSERT_FALSE(exact.sparse());
  ASSERT_TRUE(sparse.sparse());
  EXPECT_EQ(sparse.inducing_inputs().rows(), 120);
  EXPECT_EQ(exact.inducing_inputs().rows(), 0);
  const Eigen::MatrixXd X_test = UniformMatrix(50, 3, -2.5, 2.5, 23);
  const double scale = Std(y);
  EXPECT_LT((sparse.Predict(X_test) - exact.Predict(X_test)).cwiseAbs().maxCoeff(), 1e-6 * scale);
  EXPECT_LT((sparse.PredictVariance(X_test) - exact.PredictVariance(X_test)).cwiseAbs().maxCoeff(),
            1e-6 * scale * scale);
}

// The approximation as a user gets it (hyper-parameters on a subset of 800 rows, FITC with 1,000
// inducing inputs on every row) against the exact GP with its own fitted hyper-parameters, on
// 1,500 rows of a 6-joint function.
TEST(GprSparseTest, CloseToTheExactGpOn1500Rows) {
  const Eigen::MatrixXd X = UniformMatrix(1500, 6, -3.14, 3.14, 24);
  const Eigen::VectorXd y = WithNoise(SixJointFunction(X), 0.03, 25);
  const Eigen::MatrixXd X_test = UniformMatrix(500, 6, -3.14, 3.14, 26);
  const Eigen::VectorXd truth = SixJointFunction(X_test);
  GprOptions options;
  options.n_restarts = 0;  // one start each keeps the exact fit on 1,500 rows affordable
  options.approximation = GprApproximation::kExact;
  GprRegressor exact(options);
  exact.Train(X, y);
  options.approximation = GprApproximation::kAuto;
  options.inducing_points = 1000;  // fewer than the rows, so FITC approximates
  GprRegressor sparse(options);
  sparse.Train(X, y);
  ASSERT_FALSE(exact.sparse());
  ASSERT_TRUE(sparse.sparse());
  ASSERT_EQ(sparse.inducing_inputs().rows(), 1000);
  const Eigen::VectorXd p_exact = exact.Predict(X_test).col(0);
  const Eigen::VectorXd p_sparse = sparse.Predict(X_test).col(0);
  const double scale = Std(y);
  // Measured (std(y) = 0.219): RMS(sparse - exact) = 0.073 std(y); held-out RMSE against the
  // noise-free function 0.0496 (sparse) vs 0.0464 (exact), i.e. 0.015 std(y) apart. The
  // tolerances are about twice those.
  EXPECT_LT(Rmse(p_sparse, p_exact), 0.15 * scale);
  EXPECT_LT(Rmse(p_sparse, truth), Rmse(p_exact, truth) + 0.03 * scale);
  RecordProperty("rms_sparse_minus_exact_over_std", std::to_string(Rmse(p_sparse, p_exact) / scale));
  RecordProperty("rmse_exact", std::to_string(Rmse(p_exact, truth)));
  RecordProperty("rmse_sparse", std::to_string(Rmse(p_sparse, truth)));
}

// auto: exact up to exact_max_rows rows of positive weight, sparse from one more.
TEST(GprSparseTest, AutoSwitchesAboveExactMaxRows) {
  GprOptions options;
  options.optimize = false;  // the switch, not the search, is under test
  const int limit = options.exact_max_rows;
  EXPECT_EQ(limit, 500);  // the documented default
  const Eigen::MatrixXd X = UniformMatrix(limit + 1, 2, -1, 1, 27);
  const Eigen::VectorXd y = X.col(0).array().sin();
  GprRegressor model(options);
  model.Train(X.topRows(limit), y.head(limit));
  EXPECT_FALSE(model.sparse());
  model.Train(X, y);
  EXPECT_TRUE(model.sparse());
  EXPECT_EQ(model.inducing_inputs().rows(), std::min(limit + 1, options.inducing_points));
  // Rows of weight 0 do not count.
  Eigen::VectorXd w = Eigen::VectorXd::Ones(limit + 1);
  w(3) = 0;
  model.Train(X, y, w);
  EXPECT_FALSE(model.sparse());
  // exact and sparse ignore the size.
  options.approximation = GprApproximation::kExact;
  GprRegressor exact(options);
  exact.Train(X, y);
  EXPECT_FALSE(exact.sparse());
  options.approximation = GprApproximation::kSparse;
  GprRegressor sparse(options);
  sparse.Train(X.topRows(10), y.head(10));
  EXPECT_TRUE(sparse.sparse());

  // A small threshold through the factory keys.
  const GprOptions small = GprOptions::FromParams({{"exact_max_rows", 30LL},
                                                   {"hyper_rows", 30LL},
                                                   {"inducing_points", 20LL},
                                                   {"optimize", false}});
  GprRegressor switching(small);
  switching.Train(X.topRows(30), y.head(30));
  EXPECT_FALSE(switching.sparse());
  switching.Train(X.topRows(31), y.head(31));
  EXPECT_TRUE(switching.sparse());
  EXPECT_EQ(switching.inducing_inputs().rows(), 20);
}

TEST(GprSparseTest, SeedMakesItDeterministic) {
  const Eigen::MatrixXd X = UniformMatrix(300, 4, -2, 2, 28);
  const Eigen::VectorXd y = WithNoise(X.col(0).array().sin() + X.col(2).array().cos(), 0.05, 29);
  GprOptions options;
  options.approximation = GprApproximation::kSparse;
  options.hyper_rows = 100;
  options.inducing_points = 40;
  options.n_restarts = 1;
  options.seed = 7;
  GprRegressor a(options), b(options);
  a.Train(X, y);
  b.Train(X, y);
  const Eigen::MatrixXd X_test = UniformMatrix(30, 4, -2, 2, 30);
  EXPECT_EQ(a.inducing_inputs(), b.inducing_inputs());
  EXPECT_EQ(a.Predict(X_test), b.Predict(X_test));
  EXPECT_EQ(a.PredictVariance(X_test), b.PredictVariance(X_test));
  EXPECT_EQ(a.length_scales(), b.length_scales());
  // Another seed draws another subset and other inducing inputs.
  options.seed = 8;
  GprRegressor c(options);
  c.Train(X, y);
  EXPECT_NE(a.inducing_inputs(), c.inducing_inputs());
  EXPECT_NE(a.Predict(X_test), c.Predict(X_test));
  // The inducing inputs are distinct training rows.
  for (Eigen::Index i = 0; i < a.inducing_inputs().rows(); ++i) {
    bool found = false;
    for (Eigen::Index r = 0; r < X.rows(); ++r) found = found || X.row(r) == a.inducing_inputs().row(i);
    EXPECT_TRUE(found) << "inducing input " << i;
    for (Eigen::Index j = 0; j < i; ++j) {
      EXPECT_NE(a.inducing_inputs().row(i), a.inducing_inputs().row(j));
    }
  }
}

TEST(GprSparseTest, VarianceStaysPositive) {
  const Eigen::MatrixXd X = UniformMatrix(400, 3, -2, 2, 31);
  const Eigen::VectorXd y = WithNoise(X.col(0).array().sin() * X.col(1).array(), 0.02, 32);
  GprOptions options;
  options.approximation = GprApproximation::kSparse;
  options.hyper_rows = 150;
  options.inducing_points = 30;
  GprRegressor model(options);
  model.Train(X, y);
  Eigen::MatrixXd far(2, 3);
  far << 30, -30, 30, -40, 40, 0;
  const Eigen::VectorXd at_train = model.PredictVariance(X).col(0);
  const Eigen::VectorXd at_test = model.PredictVariance(UniformMatrix(200, 3, -2.5, 2.5, 33)).col(0);
  const Eigen::VectorXd at_far = model.PredictVariance(far).col(0);
  EXPECT_GT(at_train.minCoeff(), 0.0);
  EXPECT_GT(at_test.minCoeff(), 0.0);
  EXPECT_TRUE(at_test.allFinite());
  // Far from the data: the prior variance s_y^2 s2.
  const double prior = model.signal_variance() * Std(y) * Std(y);
  EXPECT_NEAR(at_far(0), prior, 1e-9 * prior);
  EXPECT_NEAR(at_far(1), prior, 1e-9 * prior);
  EXPECT_GT(at_far.minCoeff(), 10 * at_train.maxCoeff());
}

TEST(GprRegressorTest, Ur10SmokeTest) {
  const PoseDataset data =
      ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
  ASSERT_TRUE(data.residual.has_value());
  const Eigen::MatrixXd X = data.q.topRows(42);
  const Eigen::MatrixXd Y = data.residual->topRows(42);
  PerAxisRegressor model(
      std::make_unique<StandardizedRegressor>(NewGprRegressor(GprOptions()), true));
  model.Train(X, Y);
  const Eigen::MatrixXd train_prediction = model.Predict(X);
  const Eigen::MatrixXd test_prediction = model.Predict(data.q.bottomRows(18));
  const Eigen::MatrixXd test_variance = model.PredictVariance(data.q.bottomRows(18));
  EXPECT_TRUE(train_prediction.allFinite());
  EXPECT_TRUE(test_prediction.allFinite());
  EXPECT_TRUE(test_variance.allFinite());
  EXPECT_GE(test_variance.minCoeff(), 0.0);
  for (int k = 0; k < 3; ++k) {
    const double variance = (Y.col(k).array() - Y.col(k).mean()).square().mean();
    const double mse = (train_prediction.col(k) - Y.col(k)).squaredNorm() / 42.0;
    EXPECT_LT(mse, 0.5 * variance) << "axis " << k;
  }
}

}  // namespace
}  // namespace idcal
