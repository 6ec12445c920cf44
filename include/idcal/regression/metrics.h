// Regression metrics for residual learning, as scikit-learn defines them, plus the position error
// of the compensated robot.
//   MAE_k = mean_i |y_ik - p_ik|,   MSE_k = mean_i (y_ik - p_ik)^2,
//   R2_k  = 1 - sum_i (y_ik - p_ik)^2 / sum_i (y_ik - mean_k)^2
// (a constant target column gives R2 = 1 for a perfect prediction and 0 otherwise, as
// scikit-learn's force_finite); the mean_* figures are the uniform averages over the columns.
// The position error is the per-row Euclidean norm (any k; k = 3 for residuals) |y_i - p_i| (mm), summarised by ErrorStats.
#ifndef IDCAL_REGRESSION_METRICS_H_
#define IDCAL_REGRESSION_METRICS_H_

#include <Eigen/Core>

#include "idcal/core/error_stats.h"
#include "idcal/core/json_writer.h"

namespace idcal {

struct RegressionMetrics {
  Eigen::VectorXd mae, mse, r2;  // per output column
  double mean_mae = 0, mean_mse = 0, mean_r2 = 0;
  ErrorStats position;  // of the row norms of (truth - predicted)
};

// truth and predicted: n x k, n >= 1. Throws std::invalid_argument on a shape mismatch.
RegressionMetrics EvaluateRegression(const Eigen::MatrixXd& truth, const Eigen::MatrixXd& predicted);

// {"mae", "mse", "r2", "mae_per_axis": [...], "mse_per_axis", "r2_per_axis", "position": {...}}
JsonValue ToJson(const RegressionMetrics& metrics);

}  // namespace idcal

#endif  // IDCAL_REGRESSION_METRICS_H_
