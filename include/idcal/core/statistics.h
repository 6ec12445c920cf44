// Paired comparisons of two pipelines over the same splits.
#ifndef IDCAL_CORE_STATISTICS_H_
#define IDCAL_CORE_STATISTICS_H_

#include <vector>

namespace idcal {

// Wilcoxon signed-rank test of the paired differences d_i = a_i - b_i, two-sided, as scipy.stats
// .wilcoxon's defaults (zero_method "wilcox": zero differences are dropped; no continuity
// correction): ranks of |d| with ties averaged, W+ / W- = rank sums of the positive / negative
// differences, statistic T = min(W+, W-). The p-value is exact (the null distribution of W+ by
// counting subsets of ranks) when 1 <= n <= 50 and no |d| are tied, else from the normal
// approximation with the tie correction
//   z = (T - n(n+1)/4) / sqrt(n(n+1)(2n+1)/24 - sum_ties (t^3 - t)/48),  p = 2 Phi(-|z|).
struct WilcoxonResult {
  int n = 0;  // pairs with a non-zero difference
  double w_plus = 0, w_minus = 0, statistic = 0;
  double p_value = 1.0;  // 1 when n = 0
  bool exact = false;
};
// Throws std::invalid_argument when the sizes differ.
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& a, const std::vector<double>& b);

// a against b where lower is better (errors): mean and median of a - b, how many splits each
// wins (strictly lower), ties, and the Wilcoxon test.
struct PairedComparison {
  int n = 0;
  double mean_difference = 0, median_difference = 0;
  int wins_a = 0, wins_b = 0, ties = 0;
  WilcoxonResult wilcoxon;
};
PairedComparison ComparePaired(const std::vector<double>& a, const std::vector<double>& b);

double Median(std::vector<double> values);
// The p-quantile, p in [0, 1], linearly interpolated between the sorted values around position
// p (n - 1) (numpy's default percentile); 0 for no values.
double Quantile(std::vector<double> values, double p);

}  // namespace idcal

#endif  // IDCAL_CORE_STATISTICS_H_
