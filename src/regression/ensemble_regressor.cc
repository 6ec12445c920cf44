#include "idcal/regression/ensemble_regressor.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace idcal {
namespace {

class EnsembleRegressor final : public Regressor {
 public:
  explicit EnsembleRegressor(std::vector<std::unique_ptr<Regressor>> members)
      : members_(std::move(members)) {
    if (members_.empty()) throw std::invalid_argument("ensemble: needs at least one member");
  }

  void Train(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
             const Eigen::VectorXd& weights) override {
    CheckTrainingData("ensemble", X, Y, weights);
    if (!SupportsWeights()) RequireUnitWeights("ensemble", weights);
    for (auto& member : members_) member->Train(X, Y, weights);
    inputs_ = static_cast<int>(X.cols());
    outputs_ = static_cast<int>(Y.cols());
  }

  Eigen::MatrixXd Predict(const Eigen::MatrixXd& X) const override {
    CheckPredictInput("ensemble", IsTrained(), inputs_, X);
    Eigen::MatrixXd sum = members_.front()->Predict(X);
    for (size_t k = 1; k < members_.size(); ++k) sum += members_[k]->Predict(X);
    return sum / static_cast<double>(members_.size());
  }

  std::string Name() const override { return "ensemble"; }

  std::unique_ptr<Regressor> Clone() const override {
    std::vector<std::unique_ptr<Regressor>> copies;
    for (const auto& member : members_) copies.push_back(member->Clone());
    return std::make_unique<EnsembleRegressor>(std::move(copies));
  }

  bool SupportsWeights() const override {
    for (const auto& member : members_) {
      if (!member->SupportsWeights()) return false;
    }
    return true;
  }
  bool IsTrained() const override { return outputs_ > 0; }
  int NumInputs() const override { return inputs_; }
  int NumOutputs() const override { return outputs_; }

 private:
  std::vector<std::unique_ptr<Regressor>> members_;
  int inputs_ = 0, outputs_ = 0;
};

}  // namespace

std::unique_ptr<Regressor> NewEnsembleRegressor(std::vector<std::unique_ptr<Regressor>> members) {
  return std::make_unique<EnsembleRegressor>(std::move(members));
}

}  // namespace idcal
