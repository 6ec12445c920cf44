// Internal: the regression tree shared by the GBDT and random-forest learners.
//
// A faithful re-implementation of scikit-learn 1.2's DecisionTreeRegressor with splitter="best"
// and depth-first building (max_leaf_nodes=None), so that models trained here reproduce
// scikit-learn's trees node for node:
//   - X is cast to float32; a row goes left when double(x[f]) <= threshold (threshold is double);
//   - at each node the features are drawn in a random order (Fisher-Yates driven by scikit-learn's
//     xorshift "rand_r"), up to max_features non-constant ones; for each, the node's rows are
//     sorted by x[f] (scikit-learn's introsort, so rows with equal values end up in the same order)
//     and every boundary p with x_p > x_{p-1} + 1e-7 (the sum in float32, so float32 values one
//     ulp apart near 1 count as equal) is a candidate;
//   - the candidate with the largest proxy improvement wins, the first one found on ties:
//       squared_error: S_L^2 / W_L + S_R^2 / W_R
//       friedman_mse:  (W_R S_L - W_L S_R)^2 / (W_L W_R)
//     where S = sum(w y) and W = sum(w) over a child;
//   - threshold = x_lo / 2 + x_hi / 2 (the two neighbouring float32 values, in double), or x_lo
//     when that rounds to x_hi;
//   - a node is a leaf when depth >= max_depth, n < min_samples_split, n < 2 min_samples_leaf,
//     W < 2 min_weight_leaf, impurity <= DBL_EPSILON (impurity = sum(w y^2)/W - (S/W)^2), or no
//     candidate passes min_samples_leaf / min_weight_leaf;
//   - leaf value = S / W (weighted mean of y).
// Rows with weight 0 take no part in the build (as in scikit-learn).
//
// The random draws are numpy's: NumpyRandomState is the legacy numpy.random.RandomState
// (MT19937), from which each tree draws one randint(0, 2^31 - 1) to seed its rand_r generator.
#ifndef IDCAL_SRC_REGRESSION_DECISION_TREE_H_
#define IDCAL_SRC_REGRESSION_DECISION_TREE_H_

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace idcal {
namespace internal {

// numpy.random.RandomState(seed) for the draws scikit-learn's trees and ensembles make. MT19937
// seeded by init_genrand(seed) is exactly std::mt19937(seed), which the C++ standard specifies.
class NumpyRandomState {
 public:
  explicit NumpyRandomState(uint32_t seed) : engine_(seed) {}

  uint32_t NextU32() { return static_cast<uint32_t>(engine_()); }
  // random_sample(): (a >> 5) 2^26 + (b >> 6), divided by 2^53, from two 32-bit outputs.
  double RandomSample();
  // randint(low, high): uniform in [low, high) by masked rejection sampling of 32-bit outputs
  // (v = next & mask, retry while v > high - 1 - low). Requires 0 < high - low <= 2^32.
  int64_t RandInt(int64_t low, int64_t high);

 private:
  std::mt19937 engine_;
};

enum class SplitCriterion { kSquaredError, kFriedmanMse };

struct TreeOptions {
  SplitCriterion criterion = SplitCriterion::kSquaredError;
  int max_depth = 0;             // 0 = unlimited
  int min_samples_split = 2;     // a node needs this many rows to be split
  int min_samples_leaf = 1;      // every child keeps at least this many rows
  double min_weight_leaf = 0.0;  // every child keeps at least this total weight
  int max_features = 0;          // non-constant features examined per split; 0 = all
  // Take a node's order from the columns sorted once per build where it is unique (the same
  // tree, bit for bit; false sorts every node, as scikit-learn does, for tests).
  bool presort = true;
  // With presort: ties too take the presorted order (rows in index order within a value)
  // instead of scikit-learn's sort order. The same candidate splits; sums over tied rows are
  // added in another order, so values differ from scikit-learn's at round-off.
  bool presort_ties = false;
};

struct TreeNode {
  int feature = -1;        // split feature; -1 for a leaf
  double threshold = 0.0;  // a row goes left when double(float(x[feature])) <= threshold
  int left = -1;           // child node ids; -1 for a leaf
  int right = -1;
  double value = 0.0;     // weighted mean of y over the node (GBDT may overwrite leaf values)
  double impurity = 0.0;  // weighted variance of y over the node
  int num_samples = 0;    // rows with positive weight
  double weighted_num_samples = 0.0;

  bool IsLeaf() const { return left < 0; }
};

// A fitted tree. Nodes are numbered in depth-first pre-order (root 0, left subtree first), like
// scikit-learn's tree_ arrays.
class RegressionTree {
 public:
  const std::vector<TreeNode>& nodes() const { return nodes_; }
  int NumNodes() const { return static_cast<int>(nodes_.size()); }
  int NumLeaves() const;
  int Depth() const;

  // Leaf reached by row `row` of X (float32, one column per feature).
  int Apply(const Eigen::MatrixXf& X, Eigen::Index row) const {
    int node = 0;
    while (nodes_[node].left >= 0) {
      const TreeNode& n = nodes_[node];
      node = static_cast<double>(X(row, n.feature)) <= n.threshold ? n.left : n.right;
    }
    return node;
  }
  double Predict(const Eigen::MatrixXf& X, Eigen::Index row) const {
    return nodes_[Apply(X, row)].value;
  }
  // Replaces the value of leaf `node` (GBDT line search).
  void SetLeafValue(int node, double value) { nodes_.at(node).value = value; }

 private:
  friend class TreeBuilder;
  std::vector<TreeNode> nodes_;
};

// Builds trees; keeps its work buffers between builds so that an ensemble allocates them once.
class TreeBuilder {
 public:
  explicit TreeBuilder(const TreeOptions& options);

  // Fits `tree` to rows of X (m x d) with targets y[0..m) and weights w[0..m) (w >= 0; rows with
  // w = 0 are left out). Draws the splitter seed (one randint(0, 2^31 - 1)) from random_state.
  // When row_leaf is given it receives the leaf of every row (rows left out included).
  // Consecutive builds on the same X object with the same positive-weight rows reuse the
  // columns' sort orders: X must not be modified in between.
  // Throws std::invalid_argument when no row has a positive weight.
  void Build(const Eigen::MatrixXf& X, const double* y, const double* w,
             NumpyRandomState* random_state, RegressionTree* tree,
             std::vector<int>* row_leaf = nullptr);

 private:
  struct Split {
    int pos = 0;  // rows [start, pos) go left
    int feature = 0;
    double threshold = 0.0;
    double impurity_left = 0.0;
    double impurity_right = 0.0;
  };

  // Criterion: weighted sums over samples_[start_, end_) and the left part [start_, pos_).
  void NodeReset(int start, int end);
  double NodeImpurity() const;
  void ResetLeft();
  void ReverseResetLeft();
  void UpdateLeft(int new_pos);
  double ProxyImprovement() const;
  void ChildrenImpurity(double* left, double* right) const;

  // partition_presort: the children can be split, so the presorted columns are partitioned
  // with the rows.
  Split NodeSplit(int* n_constant_features, bool partition_presort);
  // Rows of the node sorted by feature f when that order is unique (no two equal values):
  // presorted_[f * n + p], p in [start_, end_), kept partitioned like samples_.
  bool PresortedIsUnique(int f) const;
  int* PresortedColumn(int f) { return presorted_.data() + static_cast<size_t>(f) * samples_.size(); }
  const int* PresortedColumn(int f) const {
    return presorted_.data() + static_cast<size_t>(f) * samples_.size();
  }
  void PartitionPresorted(int pos, int feature, double threshold);
  uint32_t RandRInt(uint32_t low, uint32_t high);

  TreeOptions options_;
  const Eigen::MatrixXf* X_ = nullptr;
  const double* y_ = nullptr;
  const double* w_ = nullptr;
  int max_features_ = 0;
  uint32_t rand_r_state_ = 1;

  std::vector<int> samples_;
  std::vector<int> features_;
  std::vector<int> constant_features_;
  std::vector<uint64_t> entries_;  // (order key of x[f], row) of the node's rows, for sorting
  std::vector<float> xf_;          // x[f] of the node's rows in sorted order
  // Every column's rows sorted once per build (or reused while X and the rows are the same):
  // a node whose values of f are distinct takes its order from there instead of sorting (the
  // ascending order is then unique, so it is the order scikit-learn's sort gives); a node with
  // ties sorts as scikit-learn does.
  std::vector<int> presorted_;
  std::vector<int> presort_scratch_;
  std::vector<char> goes_left_;
  const Eigen::MatrixXf* presort_X_ = nullptr;
  std::vector<int> presort_rows_;      // samples_ the presort was made for
  std::vector<int> presort_root_;      // the columns' orders over all rows, before partitioning

  int start_ = 0, end_ = 0, pos_ = 0;
  double sum_total_ = 0.0, sq_sum_total_ = 0.0, weighted_n_node_ = 0.0;
  double sum_left_ = 0.0, sum_right_ = 0.0;
  double weighted_n_left_ = 0.0, weighted_n_right_ = 0.0;
};

}  // namespace internal
}  // namespace idcal

#endif  // IDCAL_SRC_REGRESSION_DECISION_TREE_H_
