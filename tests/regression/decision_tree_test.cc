// Tests of the internal regression tree (src/regression/decision_tree.h). Reference values marked
// "scikit-learn 1.2.1" were computed with that version's DecisionTreeRegressor / numpy 1.24.
#include "regression/decision_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idcal/data/csv_reader.h"

namespace idcal {
namespace internal {
namespace {

struct Fitted {
  RegressionTree tree;
  std::vector<int> row_leaf;
};

Fitted Fit(const Eigen::MatrixXf& X, const std::vector<double>& y, const std::vector<double>& w,
           const TreeOptions& options, uint32_t seed) {
  TreeBuilder builder(options);
  NumpyRandomState random_state(seed);
  Fitted fitted;
  builder.Build(X, y.data(), w.data(), &random_state, &fitted.tree, &fitted.row_leaf);
  return fitted;
}

PoseDataset Ur10() {
  return ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
}

TEST(NumpyRandomStateTest, MatchesNumpyRandomState) {
  // numpy: RandomState(0).randint(0, 2**31 - 1) five times.
  NumpyRandomState a(0);
  const int64_t expected_a[] = {209652396, 398764591, 924231285, 1478610112, 441365315};
  for (int64_t v : expected_a) EXPECT_EQ(a.RandInt(0, 2147483647), v);
  // RandomState(42).randint(0, 10) five times; RandomState(7).randint(0, 42, 6).
  NumpyRandomState b(42);
  for (int64_t v : {6, 3, 7, 4, 6}) EXPECT_EQ(b.RandInt(0, 10), v);
  NumpyRandomState c(7);
  for (int64_t v : {4, 25, 3, 19, 23, 39}) EXPECT_EQ(c.RandInt(0, 42), v);
  // RandomState(123).random_sample() twice.
  NumpyRandomState d(123);
  EXPECT_EQ(d.RandomSample(), 0.6964691855978616);
  EXPECT_EQ(d.RandomSample(), 0.28613933495037946);
  EXPECT_EQ(d.RandInt(5, 6), 5);
  EXPECT_THROW(d.RandInt(3, 3), std::invalid_argument);
}

TEST(RegressionTreeTest, StepFunctionSplitsAtMidpoint) {
  Eigen::MatrixXf X(6, 1);
  X << 1, 2, 3, 10, 11, 12;
  const std::vector<double> y = {0, 0, 0, 5, 5, 5}, w(6, 1.0);
  const Fitted f = Fit(X, y, w, TreeOptions(), 0);
  ASSERT_EQ(f.tree.NumNodes(), 3);
  const TreeNode& root = f.tree.nodes()[0];
  EXPECT_EQ(root.feature, 0);
  EXPECT_EQ(root.threshold, 6.5);
  EXPECT_EQ(root.value, 2.5);
  EXPECT_EQ(f.tree.nodes()[root.left].value, 0.0);
  EXPECT_EQ(f.tree.nodes()[root.right].value, 5.0);
  EXPECT_EQ(f.tree.Depth(), 1);
  EXPECT_EQ(f.tree.NumLeaves(), 2);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f.tree.Predict(X, i), y[i]);
}

// Issue 30, item 10: a split between -inf and +inf (values beyond float32, as 1e39 becomes) had a
// NaN threshold that sent no row left; the presorted partition then wrote past its column (heap
// corruption under ASan: heap-buffer-overflow in PartitionPresorted). The threshold is now the
// lower value, so the rows split as the candidate said, sorted or presorted.
TEST(RegressionTreeTest, SplitsBesideInfiniteValuesSendTheirRowsLeft) {
  const float inf = std::numeric_limits<float>::infinity();
  Eigen::MatrixXf X(8, 2);
  X << -inf, 0.1f, inf, 0.2f, -inf, 0.3f, inf, 0.4f, -inf, 0.5f, inf, 0.6f, 1.0f, 0.7f, -inf, 0.8f;
  const std::vector<double> y = {0, 5, 0, 5, 0, 5, 2, 0}, w(8, 1.0);
  for (const bool presort : {true, false}) {
    TreeOptions options;
    options.presort = presort;
    const Fitted f = Fit(X, y, w, options, 0);
    for (const TreeNode& node : f.tree.nodes()) {
      if (!node.IsLeaf()) {
        EXPECT_FALSE(std::isnan(node.threshold));
      }
    }
    for (int i = 0; i < 8; ++i) EXPECT_EQ(f.tree.Predict(X, i), y[i]) << "row " << i;
  }
}

TEST(RegressionTreeTest, ValuesWithin1e7AreOneValue) {
  // float32 neighbours 1 and 1 + 2^-23 differ by less than 1e-7 (in float32 arithmetic): no split
  // (scikit-learn 1.2.1 gives a single node). 1 and 1 + 2.5e-7 are split at their midpoint.
  Eigen::MatrixXf X(4, 1);
  const float up = std::nextafter(1.0f, 2.0f);
  X << 1.0f, 1.0f, up, up;
  const std::vector<double> y = {0, 0, 1, 1}, w(4, 1.0);
  EXPECT_EQ(Fit(X, y, w, TreeOptions(), 0).tree.NumNodes(), 1);
  X << 1.0f, 1.0f, 1.0f + 2.5e-7f, 1.0f + 2.5e-7f;
  const Fitted f = Fit(X, y, w, TreeOptions(), 0);
  ASSERT_EQ(f.tree.NumNodes(), 3);
  EXPECT_EQ(f.tree.nodes()[0].threshold, 1.0000001192092896);
}

TEST(RegressionTreeTest, TiedFeaturesFollowScikitLearnsVisitingOrder) {
  // Columns 0 and 1 are identical, so both give the best split; the first visited wins.
  Eigen::MatrixXf X(10, 3);
  std::vector<double> y(10), w(10, 1.0);
  for (int i = 0; i < 10; ++i) {
    X(i, 0) = X(i, 1) = static_cast<float>(i);
    X(i, 2) = static_cast<float>((3 * i) % 10);
    y[i] = i < 5 ? 0.0 : 1.0;
  }
  TreeOptions options;
  options.max_depth = 1;
  // scikit-learn 1.2.1: DecisionTreeRegressor(max_depth=1, random_state=s).tree_.feature[0].
  const int expected[] = {1, 0, 0, 1, 1, 0, 1, 0};
  for (uint32_t seed = 0; seed < 8; ++seed) {
    const Fitted f = Fit(X, y, w, options, seed);
    EXPECT_EQ(f.tree.nodes()[0].feature, expected[seed]) << "seed " << seed;
    EXPECT_EQ(f.tree.nodes()[0].threshold, 4.5);
  }
}

TEST(RegressionTreeTest, MatchesScikitLearnOnUr10) {
  // scikit-learn 1.2.1: DecisionTreeRegressor(max_depth=2, random_state=0) on the first 42 poses,
  // target residual_x. Columns: left, right, feature, threshold, value, n_samples.
  const PoseDataset data = Ur10();
  const Eigen::MatrixXf X = data.q.topRows(42).cast<float>();
  std::vector<double> y(42), w(42, 1.0);
  for (int i = 0; i < 42; ++i) y[i] = (*data.residual)(i, 0);
  TreeOptions options;
  options.max_depth = 2;
  const Fitted f = Fit(X, y, w, options, 0);
  struct Expected {
    int left, right, feature;
    double threshold, value;
    int n;
  };
  const Expected expected[] = {
      {1, 4, 3, -0.46147778630256653, -0.08567680952380952, 42},
      {2, 3, 4, 0.18985619395971298, -0.31574951851851857, 27},
      {-1, -1, -1, 0, -0.17832557142857142, 21},
      {-1, -1, -1, 0, -0.7967333333333332, 6},
      {5, 6, 1, -1.8549116849899292, 0.3284540666666667, 15},
      {-1, -1, -1, 0, 1.2816366666666668, 3},
      {-1, -1, -1, 0, 0.09015841666666667, 12},
  };
  ASSERT_EQ(f.tree.NumNodes(), 7);
  for (int n = 0; n < 7; ++n) {
    const TreeNode& node = f.tree.nodes()[n];
    EXPECT_EQ(node.left, expected[n].left) << n;
    EXPECT_EQ(node.right, expected[n].right) << n;
    EXPECT_EQ(node.feature, expected[n].feature) << n;
    if (!node.IsLeaf()) {
      EXPECT_EQ(node.threshold, expected[n].threshold) << n;
    }
    EXPECT_NEAR(node.value, expected[n].value, 1e-15) << n;
    EXPECT_EQ(node.num_samples, expected[n].n) << n;
  }
  for (int i = 0; i < 42; ++i) EXPECT_EQ(f.row_leaf[i], f.tree.Apply(X, i));
}

TEST(RegressionTreeTest, RespectsDepthAndLeafSizeLimits) {
  const PoseDataset data = Ur10();
  const Eigen::MatrixXf X = data.q.cast<float>();
  const int m = static_cast<int>(X.rows());
  std::vector<double> y(m), w(m, 1.0);
  for (int i = 0; i < m; ++i) y[i] = (*data.residual)(i, 1);
  for (int depth : {1, 2, 4}) {
    for (int min_leaf : {1, 3, 7}) {
      TreeOptions options;
      options.max_depth = depth;
      options.min_samples_leaf = min_leaf;
      const Fitted f = Fit(X, y, w, options, 3);
      EXPECT_LE(f.tree.Depth(), depth);
      for (const TreeNode& node : f.tree.nodes()) {
        if (node.IsLeaf()) {
          EXPECT_GE(node.num_samples, min_leaf);
        }
      }
    }
  }
  // Unlimited depth on distinct rows fits the training targets exactly.
  const Fitted full = Fit(X, y, w, TreeOptions(), 0);
  for (int i = 0; i < m; ++i) EXPECT_EQ(full.tree.Predict(X, i), y[i]);
  // min_samples_split larger than the data: a single leaf holding the mean.
  TreeOptions no_split;
  no_split.min_samples_split = m + 1;
  EXPECT_EQ(Fit(X, y, w, no_split, 0).tree.NumNodes(), 1);
}

TEST(RegressionTreeTest, WeightsEnterTheSumsAndZeroWeightRowsAreLeftOut) {
  Eigen::MatrixXf X(5, 1);
  X << 1, 2, 3, 4, 100;
  const std::vector<double> y = {1, 2, 3, 10, 1000};
  std::vector<double> w = {1, 1, 2, 0.5, 0};
  TreeOptions stump;
  stump.max_depth = 0;
  stump.min_samples_split = 100;  // root only: value = weighted mean over positive weights
  const Fitted root = Fit(X, y, w, stump, 0);
  EXPECT_NEAR(root.tree.nodes()[0].value, (1 + 2 + 6 + 5) / 4.5, 1e-15);
  EXPECT_EQ(root.tree.nodes()[0].num_samples, 4);
  EXPECT_EQ(root.tree.nodes()[0].weighted_num_samples, 4.5);
  // The zero-weight row still gets a leaf (the one its x falls in).
  const Fitted full = Fit(X, y, w, TreeOptions(), 0);
  EXPECT_EQ(full.row_leaf[4], full.tree.Apply(X, 4));
  EXPECT_EQ(full.tree.Predict(X, 4), 10.0);
  // min_weight_leaf: no child may weigh less than 1.5, so {1}, {2} and {4} cannot be alone.
  TreeOptions heavy;
  heavy.min_weight_leaf = 1.5;
  const Fitted limited = Fit(X, y, w, heavy, 0);
  for (const TreeNode& node : limited.tree.nodes()) {
    if (node.IsLeaf()) {
      EXPECT_GE(node.weighted_num_samples, 1.5);
    }
  }
  w.assign(5, 0.0);
  TreeBuilder builder((TreeOptions()));
  NumpyRandomState random_state(0);
  RegressionTree tree;
  EXPECT_THROW(builder.Build(X, y.data(), w.data(), &random_state, &tree), std::invalid_argument);
}

TEST(RegressionTreeTest, MaxFeaturesLimitsTheFeaturesExamined) {
  // Only column 2 carries signal; with max_features = 1 the root examines one random column, so
  // over several seeds the root feature varies, while with all features it is always column 2.
  Eigen::MatrixXf X(12, 3);
  std::vector<double> y(12), w(12, 1.0);
  for (int i = 0; i < 12; ++i) {
    X(i, 0) = static_cast<float>((5 * i) % 12);
    X(i, 1) = static_cast<float>((7 * i) % 12);
    X(i, 2) = static_cast<float>(i);
    y[i] = i < 6 ? -1.0 : 1.0;
  }
  TreeOptions one;
  one.max_depth = 1;
  one.max_features = 1;
  TreeOptions all = one;
  all.max_features = 0;
  std::vector<int> roots;
  for (uint32_t seed = 0; seed < 10; ++seed) {
    roots.push_back(Fit(X, y, w, one, seed).tree.nodes()[0].feature);
    EXPECT_EQ(Fit(X, y, w, all, seed).tree.nodes()[0].feature, 2);
  }
  EXPECT_NE(std::count(roots.begin(), roots.end(), 2), 10);
}

TEST(RegressionTreeTest, FriedmanCriterionAndDeterminism) {
  const PoseDataset data = Ur10();
  const Eigen::MatrixXf X = data.q.cast<float>();
  const int m = static_cast<int>(X.rows());
  std::vector<double> y(m), w(m, 1.0);
  for (int i = 0; i < m; ++i) y[i] = (*data.residual)(i, 2);
  TreeOptions options;
  options.criterion = SplitCriterion::kFriedmanMse;
  options.max_depth = 3;
  options.max_features = 3;
  const Fitted a = Fit(X, y, w, options, 11), b = Fit(X, y, w, options, 11);
  ASSERT_EQ(a.tree.NumNodes(), b.tree.NumNodes());
  for (int n = 0; n < a.tree.NumNodes(); ++n) {
    EXPECT_EQ(a.tree.nodes()[n].feature, b.tree.nodes()[n].feature);
    EXPECT_EQ(a.tree.nodes()[n].threshold, b.tree.nodes()[n].threshold);
    EXPECT_EQ(a.tree.nodes()[n].value, b.tree.nodes()[n].value);
  }
  EXPECT_EQ(a.row_leaf, b.row_leaf);
}

void ExpectSameTree(const RegressionTree& a, const RegressionTree& b, const std::string& what) {
  ASSERT_EQ(a.NumNodes(), b.NumNodes()) << what;
  for (int n = 0; n < a.NumNodes(); ++n) {
    const TreeNode &x = a.nodes()[n], &y = b.nodes()[n];
    EXPECT_EQ(x.feature, y.feature) << what << " node " << n;
    EXPECT_EQ(x.threshold, y.threshold) << what << " node " << n;
    EXPECT_EQ(x.left, y.left) << what << " node " << n;
    EXPECT_EQ(x.value, y.value) << what << " node " << n;  // bit-equal: same summation order
    EXPECT_EQ(x.impurity, y.impurity) << what << " node " << n;
    EXPECT_EQ(x.weighted_num_samples, y.weighted_num_samples) << what << " node " << n;
  }
}

// Taking a node's order from the presorted columns must build the tree sorting every node
// builds (scikit-learn's way), bit for bit: on distinct values, on columns full of ties (which
// fall back to the sort), with zero weights, deep trees, and one builder reused over builds with
// changing targets (the GBDT case) and changing rows (the random-forest case).
TEST(RegressionTreeTest, PresortedColumnsBuildTheTreeSortingBuilds) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  for (const int m : {7, 60, 400}) {
    for (const bool ties : {false, true}) {
      Eigen::MatrixXf X(m, 5);
      for (int i = 0; i < m; ++i) {
        for (int f = 0; f < 5; ++f) {
          const double v = normal(rng);
          // Ties: columns 1 and 3 take few values (and -0/+0 in column 3).
          X(i, f) = static_cast<float>(!ties || f % 2 == 0 ? v : std::round(2 * v) / 2);
          if (ties && f == 3 && X(i, f) == 0) X(i, f) = (i % 2 == 0) ? -0.0f : 0.0f;
        }
      }
      for (const int depth : {3, 0}) {
        TreeOptions sorting;
        sorting.criterion = SplitCriterion::kFriedmanMse;
        sorting.max_depth = depth;
        sorting.presort = false;
        TreeOptions presorting = sorting;
        presorting.presort = true;
        TreeBuilder with_sort(sorting), with_presort(presorting);
        std::vector<double> w(m, 1.0);
        for (int round = 0; round < 4; ++round) {
          std::vector<double> y(m);
          for (int i = 0; i < m; ++i) y[i] = std::sin(X(i, 0) * (round + 1)) + 0.1 * normal(rng);
          if (round == 2) {
            for (int i = 0; i < m; i += 3) w[i] = 0.0;  // other rows: the presort is rebuilt
          }
          NumpyRandomState s1(round), s2(round);
          RegressionTree a, b;
          std::vector<int> leaf_a, leaf_b;
          with_sort.Build(X, y.data(), w.data(), &s1, &a, &leaf_a);
          with_presort.Build(X, y.data(), w.data(), &s2, &b, &leaf_b);
          const std::string what = "m " + std::to_string(m) + (ties ? " ties" : "") + " depth " +
                                   std::to_string(depth) + " round " + std::to_string(round);
          ExpectSameTree(a, b, what);
          EXPECT_EQ(leaf_a, leaf_b) << what;
          EXPECT_GT(a.NumNodes(), 1) << what;
        }
      }
    }
  }
}

}  // namespace
}  // namespace internal
}  // namespace idcal
