// A regressor wrapper: one copy of a single-output learner per output column.
#ifndef IDCAL_REGRESSION_PER_AXIS_REGRESSOR_H_
#define IDCAL_REGRESSION_PER_AXIS_REGRESSOR_H_

#include <memory>
#include <string>
#include <vector>

#include "idcal/regression/regressor.h"

namespace idcal {

// Trains an independent Clone() of `prototype` on each column of Y (the paper's one GBDT per
// axis), or of prototypes[k] on column k (per-axis hyper-parameters; Y must then have exactly
// that many columns). Each copy sees the same X and weights. The columns are trained (and
// predicted) concurrently on up to num_threads threads (0 = DefaultThreadCount()); each copy is
// trained exactly as it would be alone, so the model does not depend on the thread count.
class PerAxisRegressor final : public Regressor {
 public:
  explicit PerAxisRegressor(std::unique_ptr<Regressor> prototype);
  explicit PerAxisRegressor(std::vector<std::unique_ptr<Regressor>> prototypes);

  void Train(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
             const Eigen::VectorXd& weights = Eigen::VectorXd()) override;
  Eigen::MatrixXd Predict(const Eigen::MatrixXd& X) const override;
  std::string Name() const override;
  std::unique_ptr<Regressor> Clone() const override;
  bool SupportsWeights() const override;
  bool HasVariance() const override;
  Eigen::MatrixXd PredictVariance(const Eigen::MatrixXd& X) const override;
  bool IsTrained() const override { return !axes_.empty(); }
  int NumInputs() const override { return num_inputs_; }
  int NumOutputs() const override { return static_cast<int>(axes_.size()); }

  // The trained model of output column k.
  const Regressor& Axis(int k) const { return *axes_.at(k); }

  // Threads for the columns (0 = DefaultThreadCount(), the default; 1 = one after the other).
  // Clone() keeps it.
  void set_num_threads(int num_threads);
  int num_threads() const { return num_threads_; }

 private:
  const Regressor& PrototypeFor(Eigen::Index column) const;

  std::vector<std::unique_ptr<Regressor>> prototypes_;  // one, or one per column
  std::vector<std::unique_ptr<Regressor>> axes_;
  int num_inputs_ = 0;
  int num_threads_ = 0;
};

}  // namespace idcal

#endif  // IDCAL_REGRESSION_PER_AXIS_REGRESSOR_H_
