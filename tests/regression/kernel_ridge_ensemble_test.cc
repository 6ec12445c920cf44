// Kernel ridge regression against its closed form, and the ensemble as the mean of its members.
#include <cmath>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "idcal/core/error.h"
#include "idcal/core/random.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {
namespace {

Eigen::MatrixXd Inputs(int rows, uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd X(rows, 2);
  for (int i = 0; i < rows; ++i) X.row(i) << rng.Uniform(-1, 1), rng.Uniform(-1, 1);
  return X;
}

Eigen::MatrixXd Target(const Eigen::MatrixXd& X) {
  return (X.col(0).array().sin() + X.col(1).array() * X.col(0).array()).matrix();
}

// Without the standardisation step the model is  f(x*) = k(x*, X) (K + alpha I)^-1 y.
TEST(KernelRidge, EqualsTheClosedFormForEachKernel) {
  const Eigen::MatrixXd X = Inputs(25, 1), Xt = Inputs(7, 2);
  const Eigen::VectorXd y = Target(X);
  const double gamma = 0.7, alpha = 0.3;
  const auto kernel = [&](const std::string& name, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    if (name == "rbf") return std::exp(-gamma * (a - b).squaredNorm());
    if (name == "laplacian") return std::exp(-gamma * (a - b).cwiseAbs().sum());
    if (name == "polynomial") return std::pow(gamma * a.dot(b) + 1.0, 3);
    return a.dot(b);
  };
  for (const std::string name : {"rbf", "laplacian", "polynomial", "linear"}) {
    Eigen::MatrixXd K(25, 25), Ks(7, 25);
    for (int i = 0; i < 25; ++i)
      for (int j = 0; j < 25; ++j) K(i, j) = kernel(name, X.row(i), X.row(j));
    for (int i = 0; i < 7; ++i)
      for (int j = 0; j < 25; ++j) Ks(i, j) = kernel(name, Xt.row(i), X.row(j));
    K.diagonal().array() += alpha;
    const Eigen::VectorXd expected = Ks * K.ldlt().solve(y);
    auto model = CreateRegressor("kernel_ridge", {{"kernel", std::string(name)}, {"gamma", gamma},
                                                  {"alpha", alpha}, {"standardize", false},
                                                  {"scale_targets", false}});
    model->Train(X, y);
    EXPECT_LT((model->Predict(Xt).col(0) - expected).cwiseAbs().maxCoeff(), 1e-10) << name;
  }
  // gamma 0 = 1 / d.
  auto a = CreateRegressor("kernel_ridge", {{"gamma", 0.0}, {"standardize", false}, {"scale_targets", false}});
  auto b = CreateRegressor("kernel_ridge", {{"gamma", 0.5}, {"standardize", false}, {"scale_targets", false}});
  a->Train(X, y);
  b->Train(X, y);
  EXPECT_EQ(a->Predict(Xt), b->Predict(Xt));
  EXPECT_THROW(CreateRegressor("kernel_ridge", {{"alpha", 0.0}}), InputError);
  EXPECT_THROW(CreateRegressor("kernel_ridge", {{"kernel", std::string("sigmoid")}}), InputError);
}

TEST(Ensemble, PredictsTheMeanOfItsMembersWithTheirOwnKeys) {
  const Eigen::MatrixXd X = Inputs(30, 3), Xt = Inputs(9, 4);
  const Eigen::MatrixXd Y = Target(X);
  auto ensemble = CreateRegressor("ensemble", {{"members", std::string("svr, kernel_ridge")},
                                               {"svr.C", 3.0}, {"kernel_ridge.alpha", 0.1}});
  auto svr = CreateRegressor("svr", {{"C", 3.0}});
  auto krr = CreateRegressor("kernel_ridge", {{"alpha", 0.1}});
  ensemble->Train(X, Y);
  svr->Train(X, Y);
  krr->Train(X, Y);
  const Eigen::MatrixXd mean = (svr->Predict(Xt) + krr->Predict(Xt)) / 2.0;
  EXPECT_LT((ensemble->Predict(Xt) - mean).cwiseAbs().maxCoeff(), 1e-12);
  // The member keys matter: another C gives another ensemble.
  auto other = CreateRegressor("ensemble", {{"members", std::string("svr,kernel_ridge")},
                                            {"svr.C", 0.1}, {"kernel_ridge.alpha", 0.1}});
  other->Train(X, Y);
  EXPECT_GT((other->Predict(Xt) - ensemble->Predict(Xt)).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Ensemble, BadMembersAreInputErrors) {
  EXPECT_THROW(CreateRegressor("ensemble", {{"members", std::string("svr,forest")}}), InputError);
  EXPECT_THROW(CreateRegressor("ensemble", {{"members", std::string("svr,ensemble")}}), InputError);
  EXPECT_THROW(CreateRegressor("ensemble", {{"members", std::string("svr,svr")}}), InputError);
  EXPECT_THROW(CreateRegressor("ensemble", {{"members", std::string("")}}), InputError);
  EXPECT_THROW(CreateRegressor("ensemble", {{"members", std::string("svr")}, {"gpr.seed", 1LL}}),
               InputError);
  EXPECT_THROW(CreateRegressor("ensemble", {{"members", std::string("svr")}, {"svr.Q", 1.0}}),
               InputError);
}

}  // namespace
}  // namespace idcal
