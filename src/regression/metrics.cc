#include "idcal/regression/metrics.h"

#include <stdexcept>
#include <vector>

namespace idcal {

RegressionMetrics EvaluateRegression(const Eigen::MatrixXd& truth,
                                     const Eigen::MatrixXd& predicted) {
  if (truth.rows() != predicted.rows() || truth.cols() != predicted.cols() || truth.rows() == 0) {
    throw std::invalid_argument("EvaluateRegression: truth is " + std::to_string(truth.rows()) +
                                " x " + std::to_string(truth.cols()) + ", predictions " +
                                std::to_string(predicted.rows()) + " x " +
                                std::to_string(predicted.cols()));
  }
  const Eigen::Index k = truth.cols();
  const double n = static_cast<double>(truth.rows());
  const Eigen::ArrayXXd error = truth - predicted;
  RegressionMetrics m;
  m.mae = error.abs().colwise().sum().transpose() / n;
  m.mse = error.square().colwise().sum().transpose() / n;
  m.r2.resize(k);
  for (Eigen::Index c = 0; c < k; ++c) {
    const double residual = error.col(c).square().sum();
    const double total = (truth.col(c).array() - truth.col(c).mean()).square().sum();
    if (total > 0) {
      m.r2(c) = 1.0 - residual / total;
    } else {
      m.r2(c) = residual == 0 ? 1.0 : 0.0;
    }
  }
  m.mean_mae = m.mae.mean();
  m.mean_mse = m.mse.mean();
  m.mean_r2 = m.r2.mean();
  m.position = StatsOfNorms((truth - predicted).rowwise().norm());
  return m;
}

namespace {
JsonValue Array(const Eigen::VectorXd& v) {
  return JsonValue::NumberArray(std::vector<double>(v.data(), v.data() + v.size()));
}
}  // namespace

JsonValue ToJson(const RegressionMetrics& metrics) {
  JsonValue out = JsonValue::Object();
  out.Set("mae", metrics.mean_mae);
  out.Set("mse", metrics.mean_mse);
  out.Set("r2", metrics.mean_r2);
  out.Set("mae_per_axis", Array(metrics.mae));
  out.Set("mse_per_axis", Array(metrics.mse));
  out.Set("r2_per_axis", Array(metrics.r2));
  out.Set("position", ToJson(metrics.position));
  return out;
}

}  // namespace idcal
