#include "idcal/core/statistics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace idcal {
namespace {

TEST(Wilcoxon, MatchesScipyDocumentationExample) {
  // scipy.stats.wilcoxon(d) on this classic example: statistic 24, exact p 0.041259765625.
  const std::vector<double> d = {6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75};
  const std::vector<double> zero(d.size(), 0.0);
  const WilcoxonResult r = WilcoxonSignedRank(d, zero);
  EXPECT_EQ(r.n, 15);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_minus, 24.0);  // ranks 10 and 14
  EXPECT_DOUBLE_EQ(r.statistic, 24.0);
  EXPECT_DOUBLE_EQ(r.w_plus + r.w_minus, 120.0);
  EXPECT_NEAR(r.p_value, 0.041259765625, 1e-15);
}

TEST(Wilcoxon, AllOneSignGivesTheSmallestExactP) {
  const std::vector<double> a = {1, 2, 3, 4, 5}, b = {0, 0, 0, 0, 0};
  // W- = 0: only the empty subset, p = 2 / 2^5.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank(a, b).p_value, 2.0 / 32.0);
  // Symmetric differences: p = 1.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank({1, -1, 2, -2.5, 2.5, -2}, std::vector<double>(6, 0)).p_value,
                   1.0);
}

TEST(Wilcoxon, TiesUseTheCorrectedNormalApproximation) {
  const std::vector<double> d = {1, 1, 2, -2, 3, 3, 3, 4};  // tied |d|
  const WilcoxonResult r = WilcoxonSignedRank(d, std::vector<double>(d.size(), 0.0));
  EXPECT_FALSE(r.exact);
  // Ranks: |1|,|1| -> 1.5; |2|,|-2| -> 3.5; 3,3,3 -> 6; 4 -> 8. W- = 3.5.
  EXPECT_DOUBLE_EQ(r.w_minus, 3.5);
  const double n = 8, mean = n * (n + 1) / 4;
  const double var = n * (n + 1) * (2 * n + 1) / 24 - (6.0 + 6.0 + 24.0) / 48.0;
  const double z = (3.5 - mean) / std::sqrt(var);
  EXPECT_NEAR(r.p_value, std::erfc(std::abs(z) / std::sqrt(2.0)), 1e-15);
}

TEST(Wilcoxon, ZerosAreDroppedAndSizesChecked) {
  const WilcoxonResult r = WilcoxonSignedRank({1, 2, 3}, {1, 2, 3});
  EXPECT_EQ(r.n, 0);
  EXPECT_DOUBLE_EQ(r.p_value, 1.0);
  EXPECT_THROW(WilcoxonSignedRank({1, 2}, {1}), std::invalid_argument);
}

TEST(ComparePaired, CountsWinsWhereLowerIsBetter) {
  const PairedComparison c = ComparePaired({1, 2, 3, 4}, {2, 2, 1, 5});
  EXPECT_EQ(c.wins_a, 2);
  EXPECT_EQ(c.wins_b, 1);
  EXPECT_EQ(c.ties, 1);
  EXPECT_DOUBLE_EQ(c.mean_difference, 0.0);
  EXPECT_DOUBLE_EQ(c.median_difference, -0.5);
  EXPECT_DOUBLE_EQ(Median({3, 1, 2}), 2.0);
}

}  // namespace
}  // namespace idcal
