#include "idcal/regression/per_axis_regressor.h"

#include <cmath>
#include <stdexcept>

#include "idcal/core/parallel.h"

namespace idcal {

PerAxisRegressor::PerAxisRegressor(std::unique_ptr<Regressor> prototype) {
  prototypes_.push_back(std::move(prototype));
  if (prototypes_[0] == nullptr) throw std::invalid_argument("PerAxisRegressor: null prototype");
}

PerAxisRegressor::PerAxisRegressor(std::vector<std::unique_ptr<Regressor>> prototypes)
    : prototypes_(std::move(prototypes)) {
  if (prototypes_.empty()) throw std::invalid_argument("PerAxisRegressor: no prototype");
  for (const auto& p : prototypes_) {
    if (p == nullptr) throw std::invalid_argument("PerAxisRegressor: null prototype");
  }
}

const Regressor& PerAxisRegressor::PrototypeFor(Eigen::Index column) const {
  return prototypes_.size() == 1 ? *prototypes_[0] : *prototypes_.at(column);
}

bool PerAxisRegressor::SupportsWeights() const {
  for (const auto& p : prototypes_) {
    if (!p->SupportsWeights()) return false;
  }
  return true;
}

bool PerAxisRegressor::HasVariance() const {
  for (const auto& p : prototypes_) {
    if (!p->HasVariance()) return false;
  }
  return true;
}

void PerAxisRegressor::Train(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                             const Eigen::VectorXd& weights) {
  CheckTrainingData(Name(), X, Y, weights);
  if (prototypes_.size() > 1 && static_cast<Eigen::Index>(prototypes_.size()) != Y.cols()) {
    throw std::invalid_argument(Name() + ": " + std::to_string(prototypes_.size()) +
                                " per-axis learners for " + std::to_string(Y.cols()) +
                                " target columns");
  }
  std::vector<std::unique_ptr<Regressor>> axes;
  for (Eigen::Index k = 0; k < Y.cols(); ++k) axes.push_back(PrototypeFor(k).Clone());
  // Each task touches only its own copy; an exception of the lowest column is rethrown.
  ParallelFor(static_cast<int>(Y.cols()), num_threads_, [&](int k) {
    const Eigen::MatrixXd column = Y.col(k);
    axes[static_cast<size_t>(k)]->Train(X, column, weights);
  });
  axes_ = std::move(axes);
  num_inputs_ = static_cast<int>(X.cols());
}

// Predictions of fewer rows than this run the axes one after the other: starting threads costs
// more than predicting a few rows (one pose: 0.067 ms in threads, 0.005 ms without, GBDT).
namespace {

constexpr Eigen::Index kParallelPredictRows = 64;

int PredictThreads(Eigen::Index rows, int num_threads) {
  return rows < kParallelPredictRows ? 1 : num_threads;
}

}  // namespace

Eigen::MatrixXd PerAxisRegressor::Predict(const Eigen::MatrixXd& X) const {
  CheckPredictInput(Name(), IsTrained(), num_inputs_, X);
  Eigen::MatrixXd out(X.rows(), static_cast<Eigen::Index>(axes_.size()));
  std::vector<Eigen::MatrixXd> columns(axes_.size());
  ParallelFor(static_cast<int>(axes_.size()), PredictThreads(X.rows(), num_threads_),
              [&](int k) { columns[static_cast<size_t>(k)] = axes_[k]->Predict(X); });
  for (size_t k = 0; k < axes_.size(); ++k) out.col(k) = columns[k].col(0);
  return out;
}

Eigen::MatrixXd PerAxisRegressor::PredictVariance(const Eigen::MatrixXd& X) const {
  CheckPredictInput(Name(), IsTrained(), num_inputs_, X);
  Eigen::MatrixXd out(X.rows(), static_cast<Eigen::Index>(axes_.size()));
  std::vector<Eigen::MatrixXd> columns(axes_.size());
  ParallelFor(static_cast<int>(axes_.size()), PredictThreads(X.rows(), num_threads_),
              [&](int k) { columns[static_cast<size_t>(k)] = axes_[k]->PredictVariance(X); });
  for (size_t k = 0; k < axes_.size(); ++k) out.col(k) = columns[k].col(0);
  return out;
}

void PerAxisRegressor::set_num_threads(int num_threads) {
  if (num_threads < 0) throw std::invalid_argument("PerAxisRegressor: num_threads < 0");
  num_threads_ = num_threads;
}

std::string PerAxisRegressor::Name() const { return "per_axis(" + prototypes_[0]->Name() + ")"; }

std::unique_ptr<Regressor> PerAxisRegressor::Clone() const {
  std::vector<std::unique_ptr<Regressor>> copies;
  for (const auto& p : prototypes_) copies.push_back(p->Clone());
  auto copy = std::make_unique<PerAxisRegressor>(std::move(copies));
  copy->num_threads_ = num_threads_;
  return copy;
}

}  // namespace idcal
