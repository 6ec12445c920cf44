#include "idcal/data/split.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "idcal/core/random.h"

namespace idcal {
namespace {

TEST(RandomSplitsTest, PartsAreSortedDisjointAndComplete) {
  const std::vector<TrainTestSplit> splits = RandomSplits(60, 40, 5, 123);
  ASSERT_EQ(splits.size(), 5u);
  std::vector<int> all(60);
  std::iota(all.begin(), all.end(), 0);
  for (const TrainTestSplit& split : splits) {
    ASSERT_EQ(split.train.size(), 40u);
    ASSERT_EQ(split.test.size(), 20u);
    EXPECT_TRUE(std::is_sorted(split.train.begin(), split.train.end()));
    EXPECT_TRUE(std::is_sorted(split.test.begin(), split.test.end()));
    std::vector<int> joined = split.train;
    joined.insert(joined.end(), split.test.begin(), split.test.end());
    std::sort(joined.begin(), joined.end());
    EXPECT_EQ(joined, all);
  }
  EXPECT_NE(splits[0].train, splits[1].train);
}

TEST(RandomSplitsTest, FollowsSequentialPermutationsOfOneRng) {
  const std::vector<TrainTestSplit> splits = RandomSplits(10, 3, 2, 77);
  Rng rng(77);
  for (const TrainTestSplit& split : splits) {
    std::vector<int> order = rng.Permutation(10);
    std::vector<int> train(order.begin(), order.begin() + 3);
    std::vector<int> test(order.begin() + 3, order.end());
    std::sort(train.begin(), train.end());
    std::sort(test.begin(), test.end());
    EXPECT_EQ(split.train, train);
    EXPECT_EQ(split.test, test);
  }
}

TEST(RandomSplitsTest, DeterministicForASeed) {
  const auto a = RandomSplits(30, 10, 3, 5);
  const auto b = RandomSplits(30, 10, 3, 5);
  const auto c = RandomSplits(30, 10, 3, 6);
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(a[r].train, b[r].train);
    EXPECT_EQ(a[r].test, b[r].test);
  }
  EXPECT_NE(a[0].train, c[0].train);
  // A longer run starts with the same splits.
  EXPECT_EQ(RandomSplits(30, 10, 5, 5)[2].train, a[2].train);
}

TEST(RandomSplitsTest, InvalidArgumentsThrow) {
  EXPECT_THROW(RandomSplits(10, 0, 1, 1), std::invalid_argument);
  EXPECT_THROW(RandomSplits(10, 10, 1, 1), std::invalid_argument);
  EXPECT_THROW(RandomSplits(10, 11, 1, 1), std::invalid_argument);
  EXPECT_THROW(RandomSplits(10, -1, 1, 1), std::invalid_argument);
  EXPECT_THROW(RandomSplits(10, 5, 0, 1), std::invalid_argument);
  EXPECT_THROW(RandomSplits(1, 1, 1, 1), std::invalid_argument);
  EXPECT_EQ(RandomSplits(2, 1, 1, 1)[0].test.size(), 1u);
}

}  // namespace
}  // namespace idcal
