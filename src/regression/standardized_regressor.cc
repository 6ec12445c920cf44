#include "idcal/regression/standardized_regressor.h"

#include <cmath>
#include <algorithm>
#include <stdexcept>
#include <utility>

namespace idcal {

void ColumnMeanAndScale(const Eigen::MatrixXd& X, const Eigen::VectorXd& w,
                        Eigen::RowVectorXd* mean, Eigen::RowVectorXd* scale) {
  const Eigen::VectorXd weights = WeightsOrOnes(w, X.rows());
  const double total = weights.sum();
  *mean = (weights.transpose() * X) / total;
  scale->resize(X.cols());
  for (Eigen::Index c = 0; c < X.cols(); ++c) {
    const Eigen::ArrayXd centred = X.col(c).array() - (*mean)(c);
    const double var = (weights.array() * centred.square()).sum() / total;
    const double sd = std::sqrt(var);
    // A constant column (up to round-off) is left unscaled.
    (*scale)(c) = sd > 1e-12 * std::max(1.0, std::abs((*mean)(c))) ? sd : 1.0;
  }
}

StandardizedRegressor::StandardizedRegressor(std::unique_ptr<Regressor> inner, bool scale_targets)
    : inner_(std::move(inner)), scale_targets_(scale_targets) {
  if (inner_ == nullptr) throw std::invalid_argument("StandardizedRegressor: null learner");
}

void StandardizedRegressor::Train(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                                  const Eigen::VectorXd& weights) {
  CheckTrainingData(Name(), X, Y, weights);
  ColumnMeanAndScale(X, weights, &x_mean_, &x_scale_);
  if (scale_targets_) {
    ColumnMeanAndScale(Y, weights, &y_mean_, &y_scale_);
  } else {
    y_mean_ = Eigen::RowVectorXd::Zero(Y.cols());
    y_scale_ = Eigen::RowVectorXd::Ones(Y.cols());
  }
  const Eigen::MatrixXd Xs = (X.rowwise() - x_mean_).array().rowwise() / x_scale_.array();
  const Eigen::MatrixXd Ys = (Y.rowwise() - y_mean_).array().rowwise() / y_scale_.array();
  inner_->Train(Xs, Ys, weights);
}

Eigen::MatrixXd StandardizedRegressor::Predict(const Eigen::MatrixXd& X) const {
  CheckPredictInput(Name(), IsTrained(), static_cast<int>(x_mean_.size()), X);
  const Eigen::MatrixXd Xs = (X.rowwise() - x_mean_).array().rowwise() / x_scale_.array();
  const Eigen::MatrixXd Ys = inner_->Predict(Xs);
  return (Ys.array().rowwise() * y_scale_.array()).rowwise() + y_mean_.array();
}

Eigen::MatrixXd StandardizedRegressor::PredictVariance(const Eigen::MatrixXd& X) const {
  CheckPredictInput(Name(), IsTrained(), static_cast<int>(x_mean_.size()), X);
  const Eigen::MatrixXd Xs = (X.rowwise() - x_mean_).array().rowwise() / x_scale_.array();
  return inner_->PredictVariance(Xs).array().rowwise() * y_scale_.array().square();
}

std::unique_ptr<Regressor> StandardizedRegressor::Clone() const {
  return std::make_unique<StandardizedRegressor>(inner_->Clone(), scale_targets_);
}

}  // namespace idcal
