#include "idcal/core/error_stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "idcal/core/statistics.h"

namespace idcal {

ErrorStats PositionErrorStats(const Eigen::MatrixXd& predicted, const Eigen::MatrixXd& measured) {
  const bool same_shape =
      predicted.rows() == measured.rows() && predicted.cols() == measured.cols();
  if (same_shape && predicted.rows() == 0) return ErrorStats();  // 0 x 3 or default 0 x 0
  if (!same_shape || predicted.cols() != 3) {
    throw std::invalid_argument(
        "PositionErrorStats: expected two m x 3 matrices, got " + std::to_string(predicted.rows()) +
        "x" + std::to_string(predicted.cols()) + " and " + std::to_string(measured.rows()) + "x" +
        std::to_string(measured.cols()));
  }
  return StatsOfNorms((measured - predicted).rowwise().norm());
}

ErrorStats StatsOfNorms(const Eigen::VectorXd& norms) {
  ErrorStats stats;
  stats.n = static_cast<int>(norms.size());
  if (stats.n == 0) return stats;
  stats.mean_mm = norms.mean();
  stats.max_mm = norms.maxCoeff();
  stats.rms_mm = std::sqrt(norms.squaredNorm() / stats.n);
  stats.p95_mm = Quantile(std::vector<double>(norms.data(), norms.data() + norms.size()), 0.95);
  return stats;
}

JsonValue ToJson(const ErrorStats& stats) {
  JsonValue json = JsonValue::Object();
  json.Set("n", stats.n)
      .Set("mean_mm", stats.mean_mm)
      .Set("max_mm", stats.max_mm)
      .Set("rms_mm", stats.rms_mm)
      .Set("p95_mm", stats.p95_mm);
  return json;
}

MeanStd Summarize(const std::vector<double>& values) {
  MeanStd summary;
  summary.n = static_cast<int>(values.size());
  if (values.empty()) return summary;
  double sum = 0.0;
  for (double v : values) sum += v;
  summary.mean = sum / summary.n;
  double squares = 0.0;
  for (double v : values) squares += (v - summary.mean) * (v - summary.mean);
  summary.std = summary.n < 2 ? 0.0 : std::sqrt(squares / (summary.n - 1));
  summary.min = *std::min_element(values.begin(), values.end());
  summary.max = *std::max_element(values.begin(), values.end());
  return summary;
}

JsonValue ToJson(const MeanStd& summary) {
  JsonValue json = JsonValue::Object();
  json.Set("n", summary.n)
      .Set("mean", summary.mean)
      .Set("std", summary.std)
      .Set("min", summary.min)
      .Set("max", summary.max);
  return json;
}

}  // namespace idcal
