#include "idcal/core/statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace idcal {

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double Quantile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = p * static_cast<double>(values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("Wilcoxon: " + std::to_string(a.size()) + " against " +
                                std::to_string(b.size()) + " values");
  }
  std::vector<double> d;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] - b[i] != 0.0) d.push_back(a[i] - b[i]);
  }
  WilcoxonResult result;
  result.n = static_cast<int>(d.size());
  if (d.empty()) return result;
  const int n = result.n;

  // Average ranks of |d|.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int x, int y) { return std::abs(d[x]) < std::abs(d[y]); });
  std::vector<double> rank(n);
  double tie_term = 0.0;
  bool ties = false;
  for (int start = 0; start < n;) {
    int end = start;
    while (end + 1 < n && std::abs(d[order[end + 1]]) == std::abs(d[order[start]])) ++end;
    const double average = 0.5 * (start + end) + 1.0;
    for (int k = start; k <= end; ++k) rank[order[k]] = average;
    const double t = end - start + 1;
    if (t > 1) {
      ties = true;
      tie_term += t * t * t - t;
    }
    start = end + 1;
  }
  for (int i = 0; i < n; ++i) (d[i] > 0 ? result.w_plus : result.w_minus) += rank[i];
  result.statistic = std::min(result.w_plus, result.w_minus);

  if (n <= 50 && !ties) {
    // counts[s] = number of subsets of {1..n} whose ranks sum to s (= ways W+ = s under H0).
    const int max_sum = n * (n + 1) / 2;
    std::vector<double> counts(max_sum + 1, 0.0);
    counts[0] = 1.0;
    for (int r = 1; r <= n; ++r) {
      for (int s = max_sum; s >= r; --s) counts[s] += counts[s - r];
    }
    const int t = static_cast<int>(std::lround(result.statistic));
    double below = 0.0;
    for (int s = 0; s <= t; ++s) below += counts[s];
    result.p_value = std::min(1.0, 2.0 * below / std::ldexp(1.0, n));
    result.exact = true;
  } else {
    const double mean = n * (n + 1) / 4.0;
    const double var = n * (n + 1) * (2.0 * n + 1) / 24.0 - tie_term / 48.0;
    const double z = var > 0 ? (result.statistic - mean) / std::sqrt(var) : 0.0;
    result.p_value = std::min(1.0, std::erfc(std::abs(z) / std::sqrt(2.0)));
  }
  return result;
}

PairedComparison ComparePaired(const std::vector<double>& a, const std::vector<double>& b) {
  PairedComparison c;
  c.wilcoxon = WilcoxonSignedRank(a, b);
  c.n = static_cast<int>(a.size());
  std::vector<double> diff;
  for (size_t i = 0; i < a.size(); ++i) {
    diff.push_back(a[i] - b[i]);
    if (a[i] < b[i]) ++c.wins_a;
    else if (b[i] < a[i]) ++c.wins_b;
    else ++c.ties;
  }
  if (!diff.empty()) {
    c.mean_difference = std::accumulate(diff.begin(), diff.end(), 0.0) / diff.size();
    c.median_difference = Median(diff);
  }
  return c;
}

}  // namespace idcal
