// Summary statistics of position errors and of repeated-experiment results.
#ifndef IDCAL_CORE_ERROR_STATS_H_
#define IDCAL_CORE_ERROR_STATS_H_

#include <Eigen/Core>
#include <vector>

#include "idcal/core/json_writer.h"

namespace idcal {

// Statistics of a set of error norms [mm].
struct ErrorStats {
  int n = 0;
  double mean_mm = 0, max_mm = 0, rms_mm = 0, p95_mm = 0;
};

// Statistics of the per-row Euclidean norms of (measured - predicted), both m x 3. Throws
// std::invalid_argument when the shapes differ or are not m x 3. No rows (m x 3 or 0 x 0 inputs)
// give n = 0 and zeros.
ErrorStats PositionErrorStats(const Eigen::MatrixXd& predicted, const Eigen::MatrixXd& measured);

// Statistics of the given norms. p95 is the linearly interpolated percentile (numpy's default: the
// sorted values at position 0.95 * (n - 1)). Empty input gives n = 0 and zeros.
ErrorStats StatsOfNorms(const Eigen::VectorXd& norms);

// {"n", "mean_mm", "max_mm", "rms_mm", "p95_mm"}.
JsonValue ToJson(const ErrorStats& stats);

// Mean, sample standard deviation (divisor n - 1; 0 when n < 2), minimum and maximum.
struct MeanStd {
  double mean = 0, std = 0, min = 0, max = 0;
  int n = 0;
};

// Summary of values; empty input gives n = 0 and zeros.
MeanStd Summarize(const std::vector<double>& values);

// {"n", "mean", "std", "min", "max"}.
JsonValue ToJson(const MeanStd& summary);

}  // namespace idcal

#endif  // IDCAL_CORE_ERROR_STATS_H_
