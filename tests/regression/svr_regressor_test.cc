#include "idcal/regression/svr_regressor.h"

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
#include "idcal/regression/standardized_regressor.h"

namespace idcal {
namespace {

const std::string kSourceDir = IDCAL_SOURCE_DIR;

using testing_util::ReadPredictions;

Eigen::MatrixXd RandomNormal(Rng& rng, int rows, int cols, double scale = 1.0) {
  Eigen::MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) M(i, j) = scale * rng.Normal();
  }
  return M;
}

TEST(SvrTest, MatchesScikitLearnOnFixtureSplit) {
  const PoseDataset data = ReadPoseCsv(kSourceDir + "/data/ur10/ur10_laser_tracker.csv");
  ASSERT_TRUE(data.residual.has_value());
  const int train = 42, test = data.NumPoses() - train;
  ASSERT_EQ(test, 18);
  std::vector<long long> ids;
  const Eigen::MatrixXd expected =
      ReadPredictions(kSourceDir + "/tests/fixtures/sklearn/svr_test_predictions.csv", &ids);
  ASSERT_EQ(expected.rows(), test);
  for (int i = 0; i < test; ++i) ASSERT_EQ(ids[i], data.ids[train + i]);

  // StandardScaler (training mean, population std) on q, then SVR(rbf, C=1, epsilon=0.1,
  // gamma='scale') per axis, targets unscaled.
  PerAxisRegressor model(
      std::make_unique<StandardizedRegressor>(NewSvrRegressor(SvrOptions()), false));
  model.Train(data.q.topRows(train), data.residual->topRows(train));
  const Eigen::MatrixXd predicted = model.Predict(data.q.bottomRows(test));
  for (int k = 0; k < 3; ++k) {
    const double diff = (predicted.col(k) - expected.col(k)).cwiseAbs().maxCoeff();
    std::printf("svr parity axis %d: max |diff| = %.3g\n", k, diff);
    EXPECT_LT(diff, 1e-6) << "axis " << k;
  }
}

TEST(SvrTest, LinearKernelRecoversLinearFunction) {
  Rng rng(1);
  const Eigen::MatrixXd X = RandomNormal(rng, 120, 3);
  const Eigen::Vector3d a(0.8, -1.2, 0.3);
  const Eigen::VectorXd y = (X * a).array() + 0.4;
  SvrOptions options;
  options.kernel = SvrKernel::kLinear;
  options.c = 100.0;
  options.epsilon = 0.01;
  auto model = NewSvrRegressor(options);
  model->Train(X, y);
  const Eigen::MatrixXd Xt = RandomNormal(rng, 30, 3);
  const Eigen::VectorXd truth = (Xt * a).array() + 0.4;
  EXPECT_LT((model->Predict(Xt).col(0) - truth).cwiseAbs().maxCoeff(), 0.02);
  // Training targets are fitted within the tube (plus the solver tolerance).
  EXPECT_LT((model->Predict(X).col(0) - y).cwiseAbs().maxCoeff(), 0.011);
}

TEST(SvrTest, RbfKernelFitsSmoothCurve) {
  const int m = 60;
  Eigen::MatrixXd X(m, 1);
  Eigen::VectorXd y(m);
  for (int i = 0; i < m; ++i) {
    X(i, 0) = -3.0 + 6.0 * i / (m - 1);
    y(i) = std::sin(X(i, 0));
  }
  SvrOptions options;
  options.c = 10.0;
  options.epsilon = 0.01;
  auto model = NewSvrRegressor(options);
  model->Train(X, y);
  Eigen::MatrixXd grid(25, 1);
  for (int i = 0; i < 25; ++i) grid(i, 0) = -2.8 + 5.6 * i / 24.0;
  const Eigen::VectorXd truth = grid.col(0).array().sin();
  EXPECT_LT((model->Predict(grid).col(0) - truth).cwiseAbs().maxCoeff(), 0.05);
}

TEST(SvrTest, GammaModesMatchTheirFormulas) {
  Rng rng(2);
  const Eigen::MatrixXd X = RandomNormal(rng, 40, 4, 3.0);
  const Eigen::VectorXd y = X.col(0).array().sin() + 0.1 * X.col(1).array();
  const auto predict = [&](const SvrOptions& options) {
    auto model = NewSvrRegressor(options);
    model->Train(X, y);
    return Eigen::MatrixXd(model->Predict(X));
  };
  const double var = (X.array() - X.mean()).square().mean();
  SvrOptions scale, value_scale, automatic, value_auto;
  value_scale.gamma_mode = SvrGammaMode::kValue;
  value_scale.gamma = 1.0 / (4.0 * var);
  automatic.gamma_mode = SvrGammaMode::kAuto;
  value_auto.gamma_mode = SvrGammaMode::kValue;
  value_auto.gamma = 0.25;
  EXPECT_EQ(predict(scale), predict(value_scale));
  EXPECT_EQ(predict(automatic), predict(value_auto));
  EXPECT_NE(predict(scale), predict(automatic));  // Var(X) = 9, not 1
}

// Each kernel fits what it can represent: the linear kernel a linear target to within its
// epsilon tube, the polynomial and RBF kernels a quadratic one closely on held-out points, and the
// kernels give different models.
TEST(SvrTest, EveryKernelFitsWhatItCanRepresent) {
  Rng rng(3);
  const Eigen::MatrixXd X = RandomNormal(rng, 80, 2), Xt = RandomNormal(rng, 40, 2);
  const auto linear = [](const Eigen::MatrixXd& x) {
    return Eigen::VectorXd(2.0 * x.col(0) - x.col(1));
  };
  const auto quadratic = [](const Eigen::MatrixXd& x) {
    return Eigen::VectorXd(x.col(0).array().square() - x.col(1).array());
  };
  const auto r2 = [](const Eigen::VectorXd& y, const Eigen::MatrixXd& p) {
    return 1.0 - (y - p.col(0)).squaredNorm() / (y.array() - y.mean()).square().sum();
  };
  std::vector<Eigen::MatrixXd> predictions;
  for (const char* kernel : {"rbf", "linear", "poly", "sigmoid"}) {
    SvrOptions options;
    ASSERT_TRUE(NameToEnum(SvrKernelNames(), kernel, &options.kernel)) << kernel;
    options.coef0 = 1.0;
    options.c = 10.0;
    const std::string k = kernel;
    auto model = NewSvrRegressor(options);
    model->Train(X, k == "linear" ? linear(X) : quadratic(X));
    const Eigen::MatrixXd p = model->Predict(Xt);
    ASSERT_TRUE(p.allFinite()) << kernel;
    predictions.push_back(p);
    if (k == "linear") {
      // epsilon = 0.1 plus the solver's tolerance.
      EXPECT_LT((p.col(0) - linear(Xt)).cwiseAbs().maxCoeff(), 0.12);
    } else if (k == "poly") {
      EXPECT_GT(r2(quadratic(Xt), p), 0.99);  // degree 3 with coef0 contains the quadratic
    } else if (k == "rbf") {
      EXPECT_GT(r2(quadratic(Xt), p), 0.9);
    }
  }
  EXPECT_NE(predictions[3], predictions[0]);  // sigmoid is a different model
}

TEST(SvrTest, DeterministicRetrainableAndClonesAreIndependent) {
  Rng rng(4);
  const Eigen::MatrixXd X = RandomNormal(rng, 50, 3);
  const Eigen::VectorXd y = X.rowwise().sum().array().tanh();
  const Eigen::VectorXd y2 = -y;
  auto model = NewSvrRegressor();
  model->Train(X, y);
  const Eigen::MatrixXd first = model->Predict(X);
  std::unique_ptr<Regressor> clone = model->Clone();
  EXPECT_FALSE(clone->IsTrained());
  EXPECT_EQ(clone->Name(), "svr");
  // Retraining replaces the model (and the node buffer its support vectors point into); the
  // mirrored problem has the mirrored solution up to the solver tolerance.
  model->Train(X, y2);
  EXPECT_LT((model->Predict(X) + first).cwiseAbs().maxCoeff(), 1e-2);
  model->Train(X, y);
  EXPECT_EQ(model->Predict(X), first);
  clone->Train(X, y);
  model.reset();
  EXPECT_EQ(clone->Predict(X), first);
  // Rejected data leave the trained model alone.
  EXPECT_THROW(clone->Train(X, Eigen::VectorXd::Constant(50, NAN)), std::invalid_argument);
  EXPECT_EQ(clone->Predict(X), first);
}

TEST(SvrTest, RejectsSampleWeights) {
  Rng rng(5);
  const Eigen::MatrixXd X = RandomNormal(rng, 10, 2);
  const Eigen::VectorXd y = X.col(0);
  auto model = NewSvrRegressor();
  EXPECT_FALSE(model->SupportsWeights());
  EXPECT_THROW(model->Train(X, y, Eigen::VectorXd::Constant(10, 2.0)), std::invalid_argument);
  EXPECT_NO_THROW(model->Train(X, y, Eigen::VectorXd::Ones(10)));
  StandardizedRegressor wrapped(NewSvrRegressor(), false);
  EXPECT_FALSE(wrapped.SupportsWeights());
  Eigen::VectorXd w = Eigen::VectorXd::Ones(10);
  w(3) = 0.5;
  EXPECT_THROW(wrapped.Train(X, y, w), std::invalid_argument);
}

TEST(SvrTest, FromParamsReadsAndRejects) {
  const SvrOptions defaults = SvrOptions::FromParams(ParamMap());
  const std::vector<DescribedField> specs = DescribeObject(defaults);
  EXPECT_EQ(defaults.kernel, SvrKernel::kRbf);
  EXPECT_EQ(defaults.c, 1.0);
  EXPECT_EQ(defaults.epsilon, 0.1);
  EXPECT_EQ(defaults.gamma_mode, SvrGammaMode::kScale);
  EXPECT_EQ(defaults.gamma, 0.0);
  EXPECT_EQ(defaults.degree, 3);
  EXPECT_EQ(defaults.tol, 1e-3);
  EXPECT_TRUE(defaults.shrinking);
  EXPECT_EQ(defaults.cache_size, 200.0);
  ASSERT_EQ(specs.size(), 10u);
  EXPECT_EQ(specs[1].path, "C");

  const SvrOptions gamma_only = SvrOptions::FromParams({{"gamma", 0.5}, {"C", 10LL}});
  EXPECT_EQ(gamma_only.gamma_mode, SvrGammaMode::kValue);
  EXPECT_EQ(gamma_only.gamma, 0.5);
  EXPECT_EQ(gamma_only.c, 10.0);
  const SvrOptions automatic = SvrOptions::FromParams({{"gamma_mode", std::string("auto")}});
  EXPECT_EQ(automatic.gamma_mode, SvrGammaMode::kAuto);
  const SvrOptions both =
      SvrOptions::FromParams({{"gamma_mode", std::string("value")}, {"gamma", 2LL}});
  EXPECT_EQ(both.gamma, 2.0);

  EXPECT_THROW(SvrOptions::FromParams({{"c", 1.0}}), InputError);  // the key is "C"
  EXPECT_THROW(SvrOptions::FromParams({{"C", 0.0}}), InputError);
  EXPECT_THROW(SvrOptions::FromParams({{"epsilon", -0.1}}), InputError);
  EXPECT_THROW(SvrOptions::FromParams({{"kernel", std::string("precomputed")}}), InputError);
  EXPECT_THROW(SvrOptions::FromParams({{"gamma", 0.0}}), InputError);
  EXPECT_THROW(SvrOptions::FromParams({{"gamma", 0.5}, {"gamma_mode", std::string("scale")}}),
               InputError);
  EXPECT_THROW(SvrOptions::FromParams({{"gamma_mode", std::string("value")}}), InputError);
  EXPECT_THROW(SvrOptions::FromParams({{"tol", 0.0}}), InputError);
  EXPECT_THROW(SvrOptions::FromParams({{"degree", 2.5}}), InputError);
  EXPECT_THROW(SvrOptions::FromParams({{"cache_size", 0.0}}), InputError);
}

TEST(SvrTest, RejectsBadShapesAndOptions) {
  auto model = NewSvrRegressor();
  EXPECT_THROW(model->Predict(Eigen::MatrixXd::Zero(1, 2)), std::logic_error);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(3, 2), Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(0, 2), Eigen::VectorXd::Zero(0)),
               std::invalid_argument);
  EXPECT_THROW(model->Train(Eigen::MatrixXd::Zero(3, 2), Eigen::MatrixXd::Zero(3, 3)),
               std::invalid_argument);
  model->Train(Eigen::MatrixXd::Identity(3, 2), Eigen::VectorXd::Ones(3));
  EXPECT_THROW(model->Predict(Eigen::MatrixXd::Zero(1, 3)), std::invalid_argument);
  SvrOptions bad;
  bad.c = -1.0;
  EXPECT_THROW(NewSvrRegressor(bad), std::invalid_argument);
  bad = SvrOptions();
  bad.gamma = 0.3;  // without gamma_mode "value"
  EXPECT_THROW(NewSvrRegressor(bad), std::invalid_argument);
}

}  // namespace
}  // namespace idcal
