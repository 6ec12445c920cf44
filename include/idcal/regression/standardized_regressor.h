// A regressor wrapper: input/output standardisation as a step in front of a learner.
#ifndef IDCAL_REGRESSION_STANDARDIZED_REGRESSOR_H_
#define IDCAL_REGRESSION_STANDARDIZED_REGRESSOR_H_

#include <memory>

#include "idcal/regression/regressor.h"

namespace idcal {

// Standardises inputs (and optionally targets) with the training mean and population standard
// deviation (scikit-learn's StandardScaler: a constant column is centred, not scaled), trains the
// inner learner on the scaled data, and maps predictions back.
//   x' = (x - mean_x) / std_x,   y' = (y - mean_y) / std_y,   prediction = mean_y + std_y * inner(x')
// The means and deviations are weighted when weights are given.
class StandardizedRegressor final : public Regressor {
 public:
  StandardizedRegressor(std::unique_ptr<Regressor> inner, bool scale_targets);

  void Train(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
             const Eigen::VectorXd& weights = Eigen::VectorXd()) override;
  Eigen::MatrixXd Predict(const Eigen::MatrixXd& X) const override;
  std::string Name() const override { return inner_->Name(); }
  std::unique_ptr<Regressor> Clone() const override;
  bool SupportsWeights() const override { return inner_->SupportsWeights(); }
  bool HasVariance() const override { return inner_->HasVariance(); }
  Eigen::MatrixXd PredictVariance(const Eigen::MatrixXd& X) const override;
  bool IsTrained() const override { return inner_->IsTrained(); }
  int NumInputs() const override { return inner_->NumInputs(); }
  int NumOutputs() const override { return inner_->NumOutputs(); }

  const Eigen::RowVectorXd& input_mean() const { return x_mean_; }
  const Eigen::RowVectorXd& input_scale() const { return x_scale_; }
  const Regressor& inner() const { return *inner_; }

 private:
  std::unique_ptr<Regressor> inner_;
  bool scale_targets_;
  Eigen::RowVectorXd x_mean_, x_scale_, y_mean_, y_scale_;
};

// Column means and population standard deviations (weighted when w is non-empty); a deviation
// below 1e-12 relative to the column's magnitude is replaced by 1, as scikit-learn does.
void ColumnMeanAndScale(const Eigen::MatrixXd& X, const Eigen::VectorXd& w,
                        Eigen::RowVectorXd* mean, Eigen::RowVectorXd* scale);

}  // namespace idcal

#endif  // IDCAL_REGRESSION_STANDARDIZED_REGRESSOR_H_
