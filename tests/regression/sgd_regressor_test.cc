#include "idcal/regression/sgd_regressor.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/QR>

#include "idcal/core/error.h"
#include "idcal/core/random.h"
#include "idcal/data/csv_reader.h"
#include "idcal/regression/metrics.h"
#include "idcal/regression/per_axis_regressor.h"
#include "idcal/regression/standardized_regressor.h"

namespace idcal {
namespace {

struct LinearData {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
};

// y = X a + b + noise * N(0, 1), X standard normal.
LinearData MakeLinear(uint64_t seed, int m, const Eigen::VectorXd& a, double b, double noise) {
  Rng rng(seed);
  LinearData data;
  data.X.resize(m, a.size());
  data.y.resize(m);
  for (int i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < a.size(); ++j) data.X(i, j) = rng.Normal();
    data.y(i) = data.X.row(i).dot(a) + b + noise * rng.Normal();
  }
  return data;
}

// Slope of each input and the intercept read back from predictions at 0 and at e_j.
Eigen::VectorXd SlopesAndIntercept(const Regressor& model, Eigen::Index d) {
  Eigen::MatrixXd probes = Eigen::MatrixXd::Zero(d + 1, d);
  probes.bottomRows(d).setIdentity();
  const Eigen::VectorXd p = model.Predict(probes).col(0);
  Eigen::VectorXd out(d + 1);
  out.head(d) = p.tail(d).array() - p(0);
  out(d) = p(0);
  return out;
}

const Eigen::Vector3d kSlopes(1.5, -2.0, 0.5);

TEST(SgdTest, RecoversLinearFunctionWithDefaults) {
  const LinearData data = MakeLinear(1, 300, kSlopes, 0.7, 0.01);
  auto model = NewSgdRegressor();
  model->Train(data.X, data.y);
  const Eigen::VectorXd fit = SlopesAndIntercept(*model, 3);
  EXPECT_LT((fit.head(3) - kSlopes).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_NEAR(fit(3), 0.7, 0.05);
}

TEST(SgdTest, RecoversLinearFunctionTightlyWithSmallTolerance) {
  const LinearData data = MakeLinear(2, 300, kSlopes, -1.0, 0.0);
  SgdOptions options;
  options.tol = 1e-9;
  options.penalty = SgdPenalty::kNone;
  auto model = NewSgdRegressor(options);
  model->Train(data.X, data.y);
  const Eigen::VectorXd fit = SlopesAndIntercept(*model, 3);
  EXPECT_LT((fit.head(3) - kSlopes).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_NEAR(fit(3), -1.0, 1e-4);
}

TEST(SgdTest, EverySchedulePenaltyAndAveragingFitsTheLine) {
  const LinearData data = MakeLinear(3, 200, kSlopes, 0.3, 0.01);
  const std::vector<std::string> penalties = {"l2", "l1", "elasticnet", "none"};
  for (const char* rate : {"invscaling", "constant", "adaptive"}) {
    for (const std::string& penalty : penalties) {
      for (bool average : {false, true}) {
        SgdOptions options;
        ASSERT_TRUE(NameToEnum(SgdLearningRateNames(), rate, &options.learning_rate)) << rate;
        ASSERT_TRUE(NameToEnum(SgdPenaltyNames(), penalty, &options.penalty)) << penalty;
        options.average = average;
        // The average starts at the zero initial model; it forgets it like 1 / t, so give it
        // a fixed 200 epochs.
        if (average) {
          options.tol = -1.0;
          options.max_iter = 200;
        }
        auto model = NewSgdRegressor(options);
        model->Train(data.X, data.y);
        const Eigen::VectorXd fit = SlopesAndIntercept(*model, 3);
        EXPECT_LT((fit.head(3) - kSlopes).cwiseAbs().maxCoeff(), 0.05)
            << rate << " " << penalty << " average " << average;
      }
    }
  }
  // The optimal schedule eta = 1 / (alpha (t0 + t - 1)) starts at sqrt(1 / sqrt(alpha)); with
  // alpha = 1 (and no penalty, so no shrinkage bias) that is eta = 1 / t.
  SgdOptions options;
  options.learning_rate = SgdLearningRate::kOptimal;
  options.penalty = SgdPenalty::kNone;
  options.alpha = 1.0;
  auto model = NewSgdRegressor(options);
  model->Train(data.X, data.y);
  EXPECT_LT((SlopesAndIntercept(*model, 3).head(3) - kSlopes).cwiseAbs().maxCoeff(), 0.05);
}

TEST(SgdTest, L1PenaltyZeroesAnIrrelevantInput) {
  const LinearData data = MakeLinear(9, 200, Eigen::Vector3d(1.5, -2.0, 0.0), 0.0, 0.05);
  SgdOptions options;
  options.alpha = 0.01;
  options.penalty = SgdPenalty::kL1;
  auto sparse = NewSgdRegressor(options);
  sparse->Train(data.X, data.y);
  EXPECT_EQ(SlopesAndIntercept(*sparse, 3)(2), 0.0);
  options.penalty = SgdPenalty::kL2;
  auto dense = NewSgdRegressor(options);
  dense->Train(data.X, data.y);
  EXPECT_NE(SlopesAndIntercept(*dense, 3)(2), 0.0);
}

TEST(SgdTest, SameSeedIsBitIdenticalAndSeedMatters) {
  const LinearData data = MakeLinear(4, 100, kSlopes, 0.0, 0.1);
  SgdOptions options;
  options.seed = 17;
  auto a = NewSgdRegressor(options);
  auto b = NewSgdRegressor(options);
  a->Train(data.X, data.y);
  b->Train(data.X, data.y);
  EXPECT_EQ(a->Predict(data.X), b->Predict(data.X));
  options.seed = 18;
  auto c = NewSgdRegressor(options);
  c->Train(data.X, data.y);
  EXPECT_NE(a->Predict(data.X), c->Predict(data.X));
  // A clone trains to the same model, and without shuffling the seed is irrelevant.
  auto clone = a->Clone();
  EXPECT_FALSE(clone->IsTrained());
  clone->Train(data.X, data.y);
  EXPECT_EQ(clone->Predict(data.X), a->Predict(data.X));
  options.shuffle = false;
  auto d = NewSgdRegressor(options);
  options.seed = 99;
  auto e = NewSgdRegressor(options);
  d->Train(data.X, data.y);
  e->Train(data.X, data.y);
  EXPECT_EQ(d->Predict(data.X), e->Predict(data.X));
}

TEST(SgdTest, ToleranceStopsBeforeMaxIter) {
  // The default run equals a run of exactly k epochs with the stopping rule off, for some k
  // between n_iter_no_change + 1 and max_iter - 1.
  const LinearData data = MakeLinear(5, 60, kSlopes, 0.2, 0.05);
  auto reference = NewSgdRegressor();
  reference->Train(data.X, data.y);
  const Eigen::MatrixXd expected = reference->Predict(data.X);
  int epochs = 0;
  for (int k = 1; k < 1000 && epochs == 0; ++k) {
    SgdOptions options;
    options.tol = -1.0;
    options.max_iter = k;
    auto model = NewSgdRegressor(options);
    model->Train(data.X, data.y);
    if (model->Predict(data.X) == expected) epochs = k;
  }
  EXPECT_GE(epochs, 6);
  EXPECT_LT(epochs, 1000);
}

TEST(SgdTest, WeightsScaleTheGradient) {
  // Without penalty and with a constant step, weight 2 at step e is the same run as weight 1 at
  // step 2 e (the stopping losses scale by 2 with their threshold).
  const LinearData data = MakeLinear(6, 80, kSlopes, 0.5, 0.1);
  SgdOptions options;
  options.penalty = SgdPenalty::kNone;
  options.learning_rate = SgdLearningRate::kConstant;
  options.eta0 = 0.005;
  auto weighted = NewSgdRegressor(options);
  weighted->Train(data.X, data.y, Eigen::VectorXd::Constant(80, 2.0));
  options.eta0 = 0.01;
  auto plain = NewSgdRegressor(options);
  plain->Train(data.X, data.y);
  EXPECT_EQ(weighted->Predict(data.X), plain->Predict(data.X));
  EXPECT_TRUE(plain->SupportsWeights());

  auto ones = NewSgdRegressor();
  auto none = NewSgdRegressor();
  ones->Train(data.X, data.y, Eigen::VectorXd::Ones(80));
  none->Train(data.X, data.y);
  EXPECT_EQ(ones->Predict(data.X), none->Predict(data.X));
}

TEST(SgdTest, ZeroWeightRowsDoNotPull) {
  LinearData data = MakeLinear(7, 200, kSlopes, 0.0, 0.01);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(200);
  for (int i = 0; i < 200; i += 10) {
    data.y(i) += 50.0;  // gross outliers...
    w(i) = 0.0;         // ...that weigh nothing
  }
  auto model = NewSgdRegressor();
  model->Train(data.X, data.y, w);
  const Eigen::VectorXd fit = SlopesAndIntercept(*model, 3);
  EXPECT_LT((fit.head(3) - kSlopes).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_NEAR(fit(3), 0.0, 0.05);
}

// A real fit of the UR10 residuals on the joint angles, not merely a small one: in sample, each
// axis's R^2 must clear the mean predictor's (0 by definition; the zero predictor's is -0.024,
// -0.010 and -0.0002 on x, y, z), and the fitted values must follow the least-squares plane of the
// same rows. The SGD defaults (which stop on a loss plateau) measured 0.138, 0.080, 0.295 (mean
// 0.171; least squares: 0.177, 0.250, 0.436) and correlations 0.90, 0.59, 0.85 with the
// least-squares fit; required: R^2 above 0.10, 0.05, 0.20 (mean 0.12) and correlations above 0.4.
// (Held out, no linear model of q beats the mean on these 18 poses: least squares has R^2 -5.2,
// -11.3, -0.43 there, so that is not asked.)
TEST(SgdTest, TrainsPerAxisOnTheUr10Residuals) {
  const PoseDataset data =
      ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
  ASSERT_TRUE(data.residual.has_value());
  const Eigen::MatrixXd X = data.q.topRows(42), Y = data.residual->topRows(42);
  StandardizedRegressor model(std::make_unique<PerAxisRegressor>(NewSgdRegressor()), false);
  model.Train(X, Y);
  const Eigen::MatrixXd predicted = model.Predict(data.q.bottomRows(18));
  EXPECT_EQ(predicted.rows(), 18);
  EXPECT_EQ(predicted.cols(), 3);
  EXPECT_TRUE(predicted.allFinite());
  const Eigen::MatrixXd fitted = model.Predict(X);
  ASSERT_TRUE(fitted.allFinite());
  const RegressionMetrics in_sample = EvaluateRegression(Y, fitted);
  const double min_r2[3] = {0.10, 0.05, 0.20};
  for (int k = 0; k < 3; ++k) EXPECT_GT(in_sample.r2(k), min_r2[k]) << "axis " << k;
  EXPECT_GT(in_sample.mean_r2, 0.12);
  // Ordinary least squares with an intercept on the same rows, by QR.
  Eigen::MatrixXd A(42, 7);
  A << X, Eigen::VectorXd::Ones(42);
  const Eigen::MatrixXd least_squares = A * A.colPivHouseholderQr().solve(Y);
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd a = fitted.col(k).array() - fitted.col(k).mean();
    const Eigen::VectorXd b = least_squares.col(k).array() - least_squares.col(k).mean();
    // A constant prediction has no variance: NaN, which fails the comparison too.
    EXPECT_GT(a.dot(b) / (a.norm() * b.norm()), 0.4) << "axis " << k;
    EXPECT_LE(in_sample.r2(k), EvaluateRegression(Y.col(k), least_squares.col(k)).r2(0) + 1e-12)
        << "axis " << k << ": no linear model fits the training rows better than least squares";
  }
}

TEST(SgdTest, DivergenceIsReported) {
  const LinearData data = MakeLinear(8, 50, kSlopes, 0.0, 0.0);
  // Steps are clipped at eta * 1e12 |x|, so only an absurd step size overflows.
  SgdOptions options;
  options.learning_rate = SgdLearningRate::kConstant;
  options.penalty = SgdPenalty::kNone;
  options.eta0 = 1e300;
  auto model = NewSgdRegressor(options);
  EXPECT_THROW(model->Train(data.X, data.y), std::runtime_error);
  EXPECT_FALSE(model->IsTrained());
}

TEST(SgdTest, FromParamsReadsAndRejects) {
  const SgdOptions defaults = SgdOptions::FromParams(ParamMap());
  const std::vector<DescribedField> specs = DescribeObject(defaults);
  EXPECT_EQ(defaults.penalty, SgdPenalty::kL2);
  EXPECT_EQ(defaults.learning_rate, SgdLearningRate::kInvScaling);
  EXPECT_EQ(defaults.eta0, 0.01);
  EXPECT_EQ(defaults.power_t, 0.25);
  EXPECT_EQ(defaults.max_iter, 1000);
  EXPECT_EQ(defaults.n_iter_no_change, 5);
  EXPECT_EQ(defaults.seed, 0u);
  EXPECT_EQ(specs.size(), 13u);

  const SgdOptions set = SgdOptions::FromParams({{"learning_rate", std::string("constant")},
                                                 {"eta0", 0.1},
                                                 {"seed", 5LL},
                                                 {"average", true},
                                                 {"tol", -1LL}});
  EXPECT_EQ(set.learning_rate, SgdLearningRate::kConstant);
  EXPECT_EQ(set.eta0, 0.1);
  EXPECT_EQ(set.seed, 5u);
  EXPECT_TRUE(set.average);
  EXPECT_EQ(set.tol, -1.0);

  EXPECT_THROW(SgdOptions::FromParams({{"random_state", 0LL}}), InputError);
  EXPECT_THROW(SgdOptions::FromParams({{"penalty", std::string("l3")}}), InputError);
  EXPECT_THROW(SgdOptions::FromParams({{"learning_rate", std::string("pa1")}}), InputError);
  EXPECT_THROW(SgdOptions::FromParams({{"eta0", 0.0}}), InputError);
  EXPECT_THROW(SgdOptions::FromParams({{"alpha", -1.0}}), InputError);
  EXPECT_THROW(SgdOptions::FromParams({{"learning_rate", std::string("optimal")}, {"alpha", 0.0}}),
               InputError);
  EXPECT_THROW(SgdOptions::FromParams({{"max_iter", 0LL}}), InputError);
  EXPECT_THROW(SgdOptions::FromParams({{"l1_ratio", 1.5}}), InputError);
  EXPECT_THROW(SgdOptions::FromParams({{"shuffle", std::string("yes")}}), InputError);
  // eta0 = 0 is fine where it is unused.
  EXPECT_NO_THROW(SgdOptions::FromParams({{"learning_rate", std::string("optimal")},
                                          {"eta0", 0.0}}));
}

TEST(SgdTest, RejectsBadShapesAndOptions) {
  auto model = NewSgdRegressor();
  EXPECT_EQ(model->Name(), "sgd");
  EXPECT_THROW(model->Predict(Eigen::MatrixXd::Zero(1, 3)), std::logic_error);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(4, 3), Eigen::VectorXd::Zero(5)),
               std::invalid_argument);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(4, 3), Eigen::MatrixXd::Zero(4, 2)),
               std::invalid_argument);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(4, 3), Eigen::VectorXd::Zero(4),
                            Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
  model->Train(Eigen::MatrixXd::Ones(4, 3), Eigen::VectorXd::Ones(4));
  EXPECT_THROW(model->Predict(Eigen::MatrixXd::Zero(1, 2)), std::invalid_argument);
  SgdOptions bad;
  bad.n_iter_no_change = 0;
  EXPECT_THROW(NewSgdRegressor(bad), std::invalid_argument);
}

}  // namespace
}  // namespace idcal
