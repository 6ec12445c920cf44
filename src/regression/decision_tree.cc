#include "decision_tree.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

namespace idcal {
namespace internal {

namespace {

// Values closer than this are treated as equal when looking for split points. It is a float32
// constant and x + kFeatureThreshold is rounded to float32 (so neighbouring float32 values one ulp
// apart near 1.0 count as equal), as in scikit-learn.
constexpr float kFeatureThreshold = 1e-7f;
// A node whose impurity is at most this is pure.
constexpr double kEpsilon = DBL_EPSILON;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr uint32_t kRandRMax = 0x7FFFFFFFu;

// a + b in float32 arithmetic (the sum is rounded to float before any comparison).
inline float AddFloat(float a, float b) { return a + b; }

// ---- Sorting rows by feature value: introsort with a median-of-3 pivot and a 3-way partition,
// falling back to heapsort past depth 2 floor(log2 n). Kept identical to scikit-learn's so that
// rows with equal values end up in the same order (it fixes the summation order of the sums).
//
// Each (value, row) pair is one 64-bit entry (OrderKey(value) << 32) | row, where OrderKey maps
// float32 to uint32 preserving <, == and > (-0 is first made +0, NaN never occurs). Comparing
// values is then an integer comparison of entry >> 32, and a 3-way comparison with a pivot key k
// is entry < (k << 32) or entry > (k << 32 | 0xFFFFFFFF).

inline uint32_t OrderKey(float value) {
  value += 0.0f;  // -0 -> +0
  uint32_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  return (bits & 0x80000000u) != 0 ? ~bits : (bits | 0x80000000u);
}

inline uint64_t MakeEntry(float value, int row) {
  return (static_cast<uint64_t>(OrderKey(value)) << 32) | static_cast<uint32_t>(row);
}

inline int EntryRow(uint64_t entry) { return static_cast<int>(static_cast<uint32_t>(entry)); }

inline uint32_t EntryKey(uint64_t entry) { return static_cast<uint32_t>(entry >> 32); }

// Median of the keys of e[0], e[n/2], e[n-1].
inline uint32_t MedianOfThree(const uint64_t* e, int n) {
  const uint32_t a = EntryKey(e[0]), b = EntryKey(e[n / 2]), c = EntryKey(e[n - 1]);
  if (a < b) {
    if (b < c) return b;
    return a < c ? c : a;
  }
  if (b < c) return a < c ? a : c;
  return b;
}

// Moves the largest of e[root..end) down the heap rooted at `root`.
void SiftDown(uint64_t* e, int root, int end) {
  for (;;) {
    const int child = 2 * root + 1;
    int largest = root;
    if (child < end && EntryKey(e[largest]) < EntryKey(e[child])) largest = child;
    if (child + 1 < end && EntryKey(e[largest]) < EntryKey(e[child + 1])) largest = child + 1;
    if (largest == root) return;
    std::swap(e[root], e[largest]);
    root = largest;
  }
}

void HeapSort(uint64_t* e, int n) {
  for (int start = (n - 2) / 2;; --start) {
    SiftDown(e, start, n);
    if (start == 0) break;
  }
  for (int end = n - 1; end > 0; --end) {
    std::swap(e[0], e[end]);
    SiftDown(e, 0, end);
  }
}

class SmallSortTable;
void IntroSort(uint64_t* e, int n, int max_depth, const SmallSortTable* small);

// For n <= kSmallSort the permutation IntroSort applies depends only on the rank vector
// r_i = #{j : key_j < key_i}, coded as sum_i r_i n^i; SmallSortTable holds the permutation of
// every consistent code (computed once by running IntroSort on keys = ranks).
constexpr int kSmallSort = 5;

class SmallSortTable {
 public:
  SmallSortTable() {
    for (int n = 2; n <= kSmallSort; ++n) {
      int codes = 1;
      for (int k = 0; k < n; ++k) codes *= n;
      source_[n].assign(static_cast<std::size_t>(codes) * n, 0);
      for (int code = 0; code < codes; ++code) {
        int rank[kSmallSort];
        for (int k = 0, c = code; k < n; ++k, c /= n) rank[k] = c % n;
        bool consistent = true;
        for (int a = 0; a < n; ++a) {
          int below = 0;
          for (int b = 0; b < n; ++b) below += rank[b] < rank[a];
          consistent = consistent && below == rank[a];
        }
        if (!consistent) continue;
        uint64_t e[kSmallSort];
        for (int k = 0; k < n; ++k) e[k] = (static_cast<uint64_t>(rank[k]) << 32) | k;
        IntroSort(e, n, n, nullptr);  // depth n never reaches the heapsort fallback
        for (int k = 0; k < n; ++k) source_[n][code * n + k] = static_cast<uint8_t>(e[k]);
      }
    }
  }
  void Sort(uint64_t* e, int n) const {
    uint32_t key[kSmallSort];
    for (int k = 0; k < n; ++k) key[k] = EntryKey(e[k]);
    int code = 0;
    for (int a = 0, scale = 1; a < n; ++a, scale *= n) {
      int below = 0;
      for (int b = 0; b < n; ++b) below += key[b] < key[a];
      code += below * scale;
    }
    const uint8_t* source = &source_[n][code * n];
    uint64_t sorted[kSmallSort];
    for (int k = 0; k < n; ++k) sorted[k] = e[source[k]];
    std::copy(sorted, sorted + n, e);
  }

 private:
  std::vector<uint8_t> source_[kSmallSort + 1];
};

const SmallSortTable& SmallSorts() {
  static const SmallSortTable table;
  return table;
}

// `small` (may be null) sorts short segments by table lookup, with the same result.
void IntroSort(uint64_t* e, int n, int max_depth, const SmallSortTable* small) {
  while (n > 1) {
    // A segment of n elements recurses at most n - 1 levels deep.
    if (n <= kSmallSort && max_depth >= n - 1 && small != nullptr) {
      small->Sort(e, n);
      return;
    }
    if (max_depth <= 0) {
      HeapSort(e, n);
      return;
    }
    --max_depth;
    const uint64_t pivot = MedianOfThree(e, n);
    const uint64_t below = pivot << 32, above = below | 0xFFFFFFFFu;
    // Invariant: [0, lo) < pivot, [lo, i) == pivot, [hi, n) > pivot. Each step is one of
    //   x < pivot: swap(i, lo), ++i, ++lo;   x > pivot: --hi, swap(i, hi);   else ++i,
    // written without branches: the swap partner j is lo, hi - 1 or i itself.
    int i = 0, lo = 0, hi = n;
    while (i < hi) {
      const uint64_t x = e[i];
      const int less = x < below;
      const int greater = x > above;
      const int j = i + ((lo - i) & -less) + ((hi - 1 - i) & -greater);
      e[i] = e[j];
      e[j] = x;
      lo += less;
      hi -= greater;
      i += 1 - greater;
    }
    IntroSort(e, lo, max_depth, small);
    e += hi;
    n -= hi;
  }
}

// Introsort's depth limit for n elements: 2 floor(log2 n), log2 computed as ln(n) / ln(2) as
// scikit-learn does.
int SortDepthLimit(int n) {
  return n == 0 ? 0 : 2 * static_cast<int>(std::log(static_cast<double>(n)) / std::log(2.0));
}

void SortByValue(uint64_t* e, int n, int depth_limit) {
  if (n > 0) IntroSort(e, n, depth_limit, &SmallSorts());
}

struct StackEntry {
  int start, end, depth, parent;
  bool is_left;
  double impurity;
  int n_constant_features;
};

}  // namespace

double NumpyRandomState::RandomSample() {
  const uint32_t a = NextU32() >> 5, b = NextU32() >> 6;
  return (a * 67108864.0 + b) / 9007199254740992.0;
}

int64_t NumpyRandomState::RandInt(int64_t low, int64_t high) {
  if (!(high > low) || high - low > (int64_t{1} << 32)) {
    throw std::invalid_argument("NumpyRandomState::RandInt: need 0 < high - low <= 2^32");
  }
  const uint32_t range = static_cast<uint32_t>(high - low - 1);
  if (range == 0) return low;
  if (range == 0xFFFFFFFFu) return low + NextU32();
  uint32_t mask = range;  // smallest 2^k - 1 >= range
  mask |= mask >> 1;
  mask |= mask >> 2;
  mask |= mask >> 4;
  mask |= mask >> 8;
  mask |= mask >> 16;
  uint32_t v;
  do {
    v = NextU32() & mask;
  } while (v > range);
  return low + v;
}

int RegressionTree::NumLeaves() const {
  int leaves = 0;
  for (const TreeNode& node : nodes_) leaves += node.IsLeaf() ? 1 : 0;
  return leaves;
}

int RegressionTree::Depth() const {
  // Pre-order numbering: a child's id is larger than its parent's.
  std::vector<int> depth(nodes_.size(), 0);
  int deepest = 0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    deepest = std::max(deepest, depth[i]);
    if (!nodes_[i].IsLeaf()) {
      depth[nodes_[i].left] = depth[nodes_[i].right] = depth[i] + 1;
    }
  }
  return deepest;
}

TreeBuilder::TreeBuilder(const TreeOptions& options) : options_(options) {}

// ---- Criterion. With S = sum(w y), Q = sum(w y^2), W = sum(w) over the node:
// impurity = Q / W - (S / W)^2. The left sums are updated incrementally from the current
// position, walking from whichever end is nearer (as scikit-learn does, for the same rounding).

void TreeBuilder::NodeReset(int start, int end) {
  start_ = start;
  end_ = end;
  sum_total_ = sq_sum_total_ = weighted_n_node_ = 0.0;
  for (int p = start; p < end; ++p) {
    const int i = samples_[p];
    const double wy = w_[i] * y_[i];
    sum_total_ += wy;
    sq_sum_total_ += wy * y_[i];
    weighted_n_node_ += w_[i];
  }
  ResetLeft();
}

double TreeBuilder::NodeImpurity() const {
  const double mean = sum_total_ / weighted_n_node_;
  return sq_sum_total_ / weighted_n_node_ - mean * mean;
}

void TreeBuilder::ResetLeft() {
  pos_ = start_;
  weighted_n_left_ = 0.0;
  weighted_n_right_ = weighted_n_node_;
  sum_left_ = 0.0;
  sum_right_ = sum_total_;
}

void TreeBuilder::ReverseResetLeft() {
  pos_ = end_;
  weighted_n_left_ = weighted_n_node_;
  weighted_n_right_ = 0.0;
  sum_left_ = sum_total_;
  sum_right_ = 0.0;
}

void TreeBuilder::UpdateLeft(int new_pos) {
  if (new_pos - pos_ <= end_ - new_pos) {
    for (int p = pos_; p < new_pos; ++p) {
      const int i = samples_[p];
      sum_left_ += w_[i] * y_[i];
      weighted_n_left_ += w_[i];
    }
  } else {
    ReverseResetLeft();
    for (int p = end_ - 1; p >= new_pos; --p) {
      const int i = samples_[p];
      sum_left_ -= w_[i] * y_[i];
      weighted_n_left_ -= w_[i];
    }
  }
  weighted_n_right_ = weighted_n_node_ - weighted_n_left_;
  sum_right_ = sum_total_ - sum_left_;
  pos_ = new_pos;
}

double TreeBuilder::ProxyImprovement() const {
  if (options_.criterion == SplitCriterion::kFriedmanMse) {
    // (W_R S_L - W_L S_R)^2 / (W_L W_R)
    const double diff = weighted_n_right_ * sum_left_ - weighted_n_left_ * sum_right_;
    return diff * diff / (weighted_n_left_ * weighted_n_right_);
  }
  // S_L^2 / W_L + S_R^2 / W_R (the impurity decrease up to terms that do not depend on the split)
  return sum_left_ * sum_left_ / weighted_n_left_ + sum_right_ * sum_right_ / weighted_n_right_;
}

void TreeBuilder::ChildrenImpurity(double* left, double* right) const {
  // Q_L summed over the left rows, Q_R = Q - Q_L; impurity = Q_c / W_c - (S_c / W_c)^2.
  double sq_sum_left = 0.0;
  for (int p = start_; p < pos_; ++p) {
    const int i = samples_[p];
    sq_sum_left += w_[i] * y_[i] * y_[i];
  }
  const double sq_sum_right = sq_sum_total_ - sq_sum_left;
  const double mean_left = sum_left_ / weighted_n_left_;
  const double mean_right = sum_right_ / weighted_n_right_;
  *left = sq_sum_left / weighted_n_left_ - mean_left * mean_left;
  *right = sq_sum_right / weighted_n_right_ - mean_right * mean_right;
}

// ---- Splitter.

// Uniform in [low, high): low + xorshift32(state) mod 2^31 mod (high - low).
uint32_t TreeBuilder::RandRInt(uint32_t low, uint32_t high) {
  uint32_t& s = rand_r_state_;
  if (s == 0) s = 1;
  s ^= s << 13;
  s ^= s >> 17;
  s ^= s << 5;
  return low + (s % (kRandRMax + 1u)) % (high - low);
}

// Best split of samples_[start_, end_). features_ is kept as scikit-learn keeps it:
//   [0, n_drawn_constants)                  known-constant features already drawn
//   [n_drawn_constants, n_known_constants)  known-constant features not drawn yet
//   [n_known_constants, n_total_constants)  features found constant at this node
//   [n_total_constants, f_i)                features not drawn yet
//   [f_i, d)                                non-constant features already examined
bool TreeBuilder::PresortedIsUnique(int f) const {
  if (!options_.presort) return false;
  if (options_.presort_ties) return true;
  const int* order = PresortedColumn(f);
  const float* column = X_->col(f).data();
  for (int p = start_ + 1; p < end_; ++p) {
    if (column[order[p]] == column[order[p - 1]]) return false;  // -0 == +0 too
  }
  return true;
}

void TreeBuilder::PartitionPresorted(int pos, int feature, double threshold) {
  const float* split_column = X_->col(feature).data();
  for (int p = start_; p < end_; ++p) {
    const int row = samples_[p];
    goes_left_[row] = static_cast<double>(split_column[row]) <= threshold;
  }
  const int d = static_cast<int>(X_->cols());
  for (int f = 0; f < d; ++f) {
    int* order = PresortedColumn(f);
    int left = start_, right = 0;
    for (int p = start_; p < end_; ++p) {
      const int row = order[p];
      if (goes_left_[row]) {
        order[left++] = row;
      } else {
        presort_scratch_[right++] = row;
      }
    }
    if (left != pos) {  // the threshold must send exactly the split's rows left
      throw std::logic_error("TreeBuilder: the split threshold sends " +
                             std::to_string(left - start_) + " rows left, the split " +
                             std::to_string(pos - start_));
    }
    std::copy(presort_scratch_.data(), presort_scratch_.data() + right, order + pos);
  }
}

TreeBuilder::Split TreeBuilder::NodeSplit(int* n_constant_features, bool partition_presort) {
  const int start = start_, end = end_;
  int* samples = samples_.data();
  int* features = features_.data();
  int* constant_features = constant_features_.data();
  uint64_t* entries = entries_.data();
  float* xf = xf_.data();
  const int min_leaf = options_.min_samples_leaf;
  const double min_weight = options_.min_weight_leaf;
  const int depth_limit = SortDepthLimit(end - start);

  Split best;
  best.pos = end;
  best.impurity_left = best.impurity_right = kInfinity;
  double best_proxy = -kInfinity;

  int f_i = static_cast<int>(features_.size());
  int n_visited = 0, n_found_constants = 0, n_drawn_constants = 0;
  const int n_known_constants = *n_constant_features;
  int n_total_constants = n_known_constants;

  // Draw features without replacement until max_features non-constant ones were examined (or
  // at least one non-constant one, or none is left).
  while (f_i > n_total_constants &&
         (n_visited < max_features_ || n_visited <= n_found_constants + n_drawn_constants)) {
    ++n_visited;
    int f_j = static_cast<int>(RandRInt(n_drawn_constants, f_i - n_found_constants));
    if (f_j < n_known_constants) {
      std::swap(features[n_drawn_constants], features[f_j]);
      ++n_drawn_constants;
      continue;
    }
    f_j += n_found_constants;
    const int feature = features[f_j];
    const float* column = X_->col(feature).data();
    if (PresortedIsUnique(feature)) {
      const int* order = PresortedColumn(feature);
      for (int p = start; p < end; ++p) {
        samples[p] = order[p];
        xf[p] = column[samples[p]];
      }
    } else {
      for (int p = start; p < end; ++p) entries[p] = MakeEntry(column[samples[p]], samples[p]);
      SortByValue(entries + start, end - start, depth_limit);
      for (int p = start; p < end; ++p) {
        samples[p] = EntryRow(entries[p]);
        xf[p] = column[samples[p]];
      }
    }

    if (xf[end - 1] <= AddFloat(xf[start], kFeatureThreshold)) {
      std::swap(features[f_j], features[n_total_constants]);
      ++n_found_constants;
      ++n_total_constants;
      continue;
    }
    --f_i;
    std::swap(features[f_i], features[f_j]);

    // Candidates: p such that xf[p] > xf[p - 1] + 1e-7, rows [start, p) going left.
    ResetLeft();
    int p = start;
    while (p < end) {
      while (p + 1 < end && xf[p + 1] <= AddFloat(xf[p], kFeatureThreshold)) {
        ++p;
      }
      ++p;
      if (p >= end) break;
      if (p - start < min_leaf || end - p < min_leaf) continue;
      UpdateLeft(p);
      if (weighted_n_left_ < min_weight || weighted_n_right_ < min_weight) continue;
      const double proxy = ProxyImprovement();
      if (proxy > best_proxy) {
        best_proxy = proxy;
        const double lo = xf[p - 1], hi = xf[p];
        double threshold = lo / 2.0 + hi / 2.0;
        // Not finite: a split next to an infinite value (float32 has no larger number), and a
        // NaN between -inf and +inf, which no row satisfies (its partition then overran the
        // presorted columns: the heap corruption of values beyond float32).
        if (threshold == hi || !std::isfinite(threshold)) threshold = lo;
        best.pos = p;
        best.feature = feature;
        best.threshold = threshold;
      }
    }
  }

  if (best.pos < end) {
    // Partition the rows: x <= threshold to the front (swapping, in scikit-learn's order).
    const float* column = X_->col(best.feature).data();
    int partition_end = end;
    for (int p = start; p < partition_end;) {
      if (static_cast<double>(column[samples[p]]) <= best.threshold) {
        ++p;
      } else {
        std::swap(samples[p], samples[--partition_end]);
      }
    }
    ResetLeft();
    UpdateLeft(best.pos);
    ChildrenImpurity(&best.impurity_left, &best.impurity_right);
    if (partition_presort) PartitionPresorted(best.pos, best.feature, best.threshold);
  }

  // The known constants keep their original order for the children; append the new ones.
  std::memcpy(features, constant_features, sizeof(int) * n_known_constants);
  std::memcpy(constant_features + n_known_constants, features + n_known_constants,
              sizeof(int) * n_found_constants);
  *n_constant_features = n_total_constants;
  return best;
}

// ---- Depth-first builder.

void TreeBuilder::Build(const Eigen::MatrixXf& X, const double* y, const double* w,
                        NumpyRandomState* random_state, RegressionTree* tree,
                        std::vector<int>* row_leaf) {
  const int m = static_cast<int>(X.rows());
  const int d = static_cast<int>(X.cols());
  X_ = &X;
  y_ = y;
  w_ = w;
  max_features_ = options_.max_features <= 0 ? d : std::min(options_.max_features, d);
  const int max_depth =
      options_.max_depth <= 0 ? std::numeric_limits<int>::max() : options_.max_depth;
  const int min_samples_split = std::max(options_.min_samples_split, 2 * options_.min_samples_leaf);

  samples_.clear();
  for (int i = 0; i < m; ++i) {
    if (w[i] != 0.0) samples_.push_back(i);
  }
  if (samples_.empty()) {
    throw std::invalid_argument("TreeBuilder::Build: no row has a positive weight");
  }
  features_.resize(d);
  for (int f = 0; f < d; ++f) features_[f] = f;
  constant_features_.assign(d, 0);
  entries_.resize(samples_.size());
  xf_.resize(samples_.size());
  // The columns' sort orders over the build's rows (ties in any order: a node with ties sorts).
  if (options_.presort) {
    const int n = static_cast<int>(samples_.size());
    if (presort_X_ != &X || presort_rows_ != samples_ ||
        presort_root_.size() != static_cast<size_t>(n) * d) {
      presort_root_.resize(static_cast<size_t>(n) * d);
      for (int f = 0; f < d; ++f) {
        const float* column = X.col(f).data();
        for (int p = 0; p < n; ++p) entries_[p] = MakeEntry(column[samples_[p]], samples_[p]);
        std::sort(entries_.begin(), entries_.end());
        for (int p = 0; p < n; ++p) presort_root_[static_cast<size_t>(f) * n + p] = EntryRow(entries_[p]);
      }
      presort_X_ = &X;
      presort_rows_ = samples_;
    }
    presorted_ = presort_root_;
    presort_scratch_.resize(n);
    goes_left_.assign(m, 0);
  }
  rand_r_state_ = static_cast<uint32_t>(random_state->RandInt(0, kRandRMax));

  std::vector<TreeNode>& nodes = tree->nodes_;
  nodes.clear();
  if (row_leaf != nullptr) row_leaf->assign(m, -1);

  std::vector<StackEntry> stack;
  stack.push_back({0, static_cast<int>(samples_.size()), 0, -1, false, kInfinity, 0});
  bool first = true;
  while (!stack.empty()) {
    StackEntry entry = stack.back();
    stack.pop_back();
    const int n_node = entry.end - entry.start;
    NodeReset(entry.start, entry.end);
    bool is_leaf = entry.depth >= max_depth || n_node < min_samples_split ||
                   n_node < 2 * options_.min_samples_leaf ||
                   weighted_n_node_ < 2 * options_.min_weight_leaf;
    if (first) {
      entry.impurity = NodeImpurity();
      first = false;
    }
    is_leaf = is_leaf || entry.impurity <= kEpsilon;
    Split split;
    if (!is_leaf) {
      split = NodeSplit(&entry.n_constant_features,
                        options_.presort && entry.depth + 1 < max_depth);
      is_leaf = split.pos >= entry.end;
      // NodeSplit left the criterion at the split; the node's own sums are unchanged.
    }

    const int id = static_cast<int>(nodes.size());
    TreeNode node;
    node.impurity = entry.impurity;
    node.num_samples = n_node;
    node.weighted_num_samples = weighted_n_node_;
    node.value = sum_total_ / weighted_n_node_;
    if (!is_leaf) {
      node.feature = split.feature;
      node.threshold = split.threshold;
    }
    nodes.push_back(node);
    if (entry.parent >= 0) {
      (entry.is_left ? nodes[entry.parent].left : nodes[entry.parent].right) = id;
    }

    if (is_leaf) {
      if (row_leaf != nullptr) {
        for (int p = entry.start; p < entry.end; ++p) (*row_leaf)[samples_[p]] = id;
      }
      continue;
    }
    // Right pushed first so that the left child is built (and numbered) first.
    stack.push_back({split.pos, entry.end, entry.depth + 1, id, false, split.impurity_right,
                     entry.n_constant_features});
    stack.push_back({entry.start, split.pos, entry.depth + 1, id, true, split.impurity_left,
                     entry.n_constant_features});
  }

  if (row_leaf != nullptr) {
    for (int i = 0; i < m; ++i) {
      if ((*row_leaf)[i] < 0) (*row_leaf)[i] = tree->Apply(X, i);
    }
  }
}

}  // namespace internal
}  // namespace idcal
