#include "idcal/core/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace idcal {
namespace {

TEST(RngTest, MatchesStandardMersenneTwisterSequence) {
  // The standard fixes the output of mt19937_64 for the default seed 5489: the first value, and the
  // 10000th value of a default-constructed engine ([rand.predef]).
  Rng rng(5489);
  EXPECT_EQ(rng.NextU64(), 14514284786278117030ULL);
  for (int i = 2; i < 10000; ++i) rng.NextU64();
  EXPECT_EQ(rng.NextU64(), 9981545732273789042ULL);
}

TEST(RngTest, SameSeedGivesSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs_from_other_seed = false;
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    differs_from_other_seed |= x != c.NextU64();
  }
  EXPECT_TRUE(differs_from_other_seed);
  EXPECT_EQ(a.Uniform(), b.Uniform());
  EXPECT_EQ(a.Normal(), b.Normal());
  EXPECT_EQ(a.Normal(), b.Normal());
  EXPECT_EQ(a.UniformInt(1000), b.UniformInt(1000));
  EXPECT_EQ(a.Permutation(20), b.Permutation(20));
}

TEST(RngTest, UniformUsesThe53HighBits) {
  Rng rng(5489);
  const double expected = static_cast<double>(14514284786278117030ULL >> 11) / 9007199254740992.0;
  EXPECT_EQ(rng.Uniform(), expected);
}

TEST(RngTest, UniformStaysInRangeWithPlausibleMean) {
  Rng rng(7);
  double sum = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.01);
  for (int i = 0; i < 1000; ++i) {
    const double x = rng.Uniform(-3.0, 5.0);
    ASSERT_GE(x, -3.0);
    ASSERT_LT(x, 5.0);
  }
}

TEST(RngTest, UniformIntCoversRangeEvenly) {
  Rng rng(11);
  std::vector<int> counts(6, 0);
  const int n = 60000;
  for (int i = 0; i < n; ++i) {
    const uint64_t k = rng.UniformInt(6);
    ASSERT_LT(k, 6u);
    ++counts[k];
  }
  for (int count : counts) EXPECT_NEAR(count, n / 6, 500);
  EXPECT_EQ(rng.UniformInt(1), 0u);
  EXPECT_THROW(rng.UniformInt(0), std::invalid_argument);
}

TEST(RngTest, UniformIntRejectsBiasedOutputs) {
  // For n = 2^63 + 1 the threshold 2^64 mod n is 2^63 - 1, so about half the raw outputs are
  // rejected; accepted results must equal (raw output) mod n for a raw output >= the threshold.
  const uint64_t n = (1ULL << 63) + 1;
  const uint64_t threshold = (1ULL << 63) - 1;
  Rng rng(3), raw(3);
  for (int i = 0; i < 50; ++i) {
    const uint64_t k = rng.UniformInt(n);
    uint64_t x;
    do {
      x = raw.NextU64();
    } while (x < threshold);
    EXPECT_EQ(k, x % n);
  }
}

TEST(RngTest, NormalHasUnitMomentsAndCachesPairs) {
  Rng rng(2024);
  const int n = 40000;
  double sum = 0.0, squares = 0.0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.Normal();
    ASSERT_TRUE(std::isfinite(z));
    sum += z;
    squares += z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.03);
  EXPECT_NEAR(squares / n, 1.0, 0.03);
  // The second value of a pair comes from the cache without consuming engine output.
  Rng a(9), b(9);
  a.Normal();
  b.Normal();
  a.Normal();
  EXPECT_EQ(a.NextU64(), b.NextU64());
  EXPECT_EQ(Rng(5).Normal(10.0, 0.0), 10.0);
}

TEST(RngTest, NormalFollowsThePolarMethod) {
  // Reproduce the first pair by hand from a twin generator.
  Rng rng(123), twin(123);
  double u, v, s;
  do {
    u = 2.0 * twin.Uniform() - 1.0;
    v = 2.0 * twin.Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  EXPECT_EQ(rng.Normal(), u * factor);
  EXPECT_EQ(rng.Normal(), v * factor);
}

TEST(RngTest, ShuffleIsAPermutation) {
  Rng rng(99);
  std::vector<std::string> v = {"a", "b", "c", "d", "e", "f", "g", "h"};
  std::vector<std::string> shuffled = v;
  rng.Shuffle(shuffled);
  EXPECT_NE(shuffled, v);  // fixed seed: this particular shuffle is not the identity
  std::sort(shuffled.begin(), shuffled.end());
  EXPECT_EQ(shuffled, v);
  std::vector<int> empty;
  rng.Shuffle(empty);
  EXPECT_TRUE(empty.empty());
}

TEST(RngTest, PermutationContainsEachIndexOnce) {
  Rng rng(1);
  std::vector<int> p = rng.Permutation(50);
  ASSERT_EQ(p.size(), 50u);
  std::vector<int> sorted = p;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> expected(50);
  std::iota(expected.begin(), expected.end(), 0);
  EXPECT_EQ(sorted, expected);
  EXPECT_NE(p, expected);
  EXPECT_TRUE(rng.Permutation(0).empty());
  EXPECT_THROW(rng.Permutation(-1), std::invalid_argument);
}

TEST(RngTest, ShuffleFollowsFisherYatesWithUniformInt) {
  // Reproduce the shuffle by hand from a twin generator.
  Rng rng(17), twin(17);
  std::vector<int> v = {0, 1, 2, 3, 4};
  rng.Shuffle(v);
  std::vector<int> expected = {0, 1, 2, 3, 4};
  for (std::size_t i = expected.size(); i > 1; --i) {
    std::swap(expected[i - 1], expected[twin.UniformInt(i)]);
  }
  EXPECT_EQ(v, expected);
}

}  // namespace
}  // namespace idcal
