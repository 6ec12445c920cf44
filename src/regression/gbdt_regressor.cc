#include "idcal/regression/gbdt_regressor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "decision_tree.h"
#include "idcal/core/error.h"

namespace idcal {

namespace {

using internal::NumpyRandomState;
using internal::RegressionTree;
using internal::TreeBuilder;
using internal::TreeOptions;

enum class Loss { kSquaredError, kAbsoluteError, kHuber };

Loss ParseLoss(const std::string& name) {
  if (name == "squared_error") return Loss::kSquaredError;
  if (name == "absolute_error") return Loss::kAbsoluteError;
  return Loss::kHuber;
}

// numpy's pairwise summation (what np.sum / np.mean compute for a contiguous float64 array), so
// means agree with scikit-learn to the last bit: below 8 terms a plain loop; up to 128 terms eight
// interleaved partial sums r_j = sum of a[8t + j], combined as ((r0+r1)+(r2+r3))+((r4+r5)+(r6+r7)),
// plus the tail; above, split at n/2 rounded down to a multiple of 8 and recurse.
double NumpySum(const double* a, std::size_t n) {
  if (n < 8) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += a[i];
    return sum;
  }
  if (n <= 128) {
    double r[8];
    for (int j = 0; j < 8; ++j) r[j] = a[j];
    std::size_t i = 8;
    for (; i < n - n % 8; i += 8) {
      for (int j = 0; j < 8; ++j) r[j] += a[i + j];
    }
    double sum = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) sum += a[i];
    return sum;
  }
  std::size_t half = n / 2;
  half -= half % 8;
  return NumpySum(a, half) + NumpySum(a + half, n - half);
}

// scikit-learn's lower weighted percentile: sort the values, accumulate their weights into a
// running total c_1..c_n, and return the first sorted value with c_j >= percentile / 100 * c_n
// (the last one when rounding leaves none). Ties in value give the same result in any order.
double WeightedPercentile(const std::vector<double>& values, const std::vector<double>& weights,
                          double percentile, std::vector<int>* order_buffer) {
  const std::size_t n = values.size();
  std::vector<int>& order = *order_buffer;
  order.resize(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return values[a] < values[b]; });
  double total = 0.0;
  for (std::size_t j = 0; j < n; ++j) total += weights[order[j]];
  double target = percentile / 100.0 * total;
  if (target == 0.0) target = std::nextafter(target, target + 1.0);
  double cumulative = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    cumulative += weights[order[j]];
    if (cumulative >= target) return values[order[j]];
  }
  return values[order[n - 1]];
}

// np.percentile(y, 50) (linear interpolation), which scikit-learn's init uses when fit() gets no
// sample_weight: with sorted v_0..v_{n-1}, t = 0.5 (n - 1), k = floor(t), g = t - k,
// median = v_k + (v_{k+1} - v_k) g, evaluated as numpy does (from v_{k+1} when g >= 0.5).
double InterpolatedMedian(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const double t = 0.5 * static_cast<double>(values.size() - 1);
  const std::size_t k = static_cast<std::size_t>(std::floor(t));
  const std::size_t next = std::min(k + 1, values.size() - 1);
  const double g = t - static_cast<double>(k);
  const double a = values[k], b = values[next], diff = b - a;
  return g >= 0.5 ? b - diff * (1.0 - g) : a + diff * g;
}

// scikit-learn's _random_sample_mask: selection sampling of exactly n_in_bag of n rows, row i
// taken when u_i (n - i) < n_in_bag - (rows taken so far), u_i = random_sample().
void RandomSampleMask(int n, int n_in_bag, NumpyRandomState* random_state,
                      std::vector<char>* mask) {
  std::vector<double> u(n);
  for (double& value : u) value = random_state->RandomSample();
  mask->assign(n, 0);
  int taken = 0;
  for (int i = 0; i < n; ++i) {
    if (u[i] * (n - i) < n_in_bag - taken) {
      (*mask)[i] = 1;
      ++taken;
    }
  }
}

class GbdtRegressor final : public SingleOutputRegressor {
 public:
  explicit GbdtRegressor(const GbdtOptions& options) : options_(options) {
    std::string error;
    if (!options_.IsValid(&error)) throw std::invalid_argument("gbdt: " + error);
  }

  std::string Name() const override { return "gbdt"; }
  std::unique_ptr<Regressor> Clone() const override {
    return std::make_unique<GbdtRegressor>(options_);
  }

 protected:
  void Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& w) override;
  Eigen::VectorXd PredictColumn(const Eigen::MatrixXd& X) const override;

 private:
  GbdtOptions options_;
  double init_ = 0.0;
  std::vector<RegressionTree> trees_;
};

void GbdtRegressor::Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                        const Eigen::VectorXd& w) {
  const int m = static_cast<int>(X.rows());
  if (options_.max_features > X.cols()) {
    throw std::invalid_argument("gbdt: max_features = " + std::to_string(options_.max_features) +
                                " exceeds the " + std::to_string(X.cols()) + " input columns");
  }
  const Loss loss = ParseLoss(options_.loss);
  const Eigen::MatrixXf Xf = X.cast<float>();
  const std::vector<double> y_values(y.data(), y.data() + m);
  const std::vector<double> weights(w.data(), w.data() + m);
  std::vector<int> order;

  // F_0: weighted mean sum(w y) / sum(w), or the median: interpolated when every weight is 1
  // (scikit-learn fitted without sample_weight), else the lower weighted median.
  if (loss == Loss::kSquaredError) {
    std::vector<double> wy(m);
    for (int i = 0; i < m; ++i) wy[i] = y_values[i] * weights[i];
    init_ = NumpySum(wy.data(), m) / NumpySum(weights.data(), m);
  } else if (w.isOnes(0.0)) {
    init_ = InterpolatedMedian(y_values);
  } else {
    init_ = WeightedPercentile(y_values, weights, 50.0, &order);
  }

  TreeOptions tree_options;
  tree_options.criterion = internal::SplitCriterion::kFriedmanMse;
  tree_options.max_depth = options_.max_depth;
  tree_options.min_samples_split = options_.min_samples_split;
  tree_options.min_samples_leaf = options_.min_samples_leaf;
  tree_options.max_features = options_.max_features;
  tree_options.presort_ties = options_.tie_order == "rows";
  TreeBuilder builder(tree_options);
  NumpyRandomState random_state(static_cast<uint32_t>(options_.seed));

  const bool subsample = options_.subsample < 1.0;
  const int n_in_bag = std::max(1, static_cast<int>(options_.subsample * m));
  std::vector<char> in_bag(m, 1);
  std::vector<double> raw(m, init_), residual(m), stage_weights = weights, abs_diff(m);
  std::vector<int> row_leaf;
  std::vector<std::vector<int>> leaf_rows;
  std::vector<double> leaf_diff, leaf_weights, clipped;

  trees_.assign(options_.n_estimators, RegressionTree());
  for (int stage = 0; stage < options_.n_estimators; ++stage) {
    if (subsample) RandomSampleMask(m, n_in_bag, &random_state, &in_bag);

    // Negative gradient at F_{k-1} (all rows, unmasked weights).
    double gamma = 0.0;
    switch (loss) {
      case Loss::kSquaredError:
        for (int i = 0; i < m; ++i) residual[i] = y_values[i] - raw[i];
        break;
      case Loss::kAbsoluteError:
        for (int i = 0; i < m; ++i) residual[i] = y_values[i] - raw[i] > 0.0 ? 1.0 : -1.0;
        break;
      case Loss::kHuber:
        for (int i = 0; i < m; ++i) abs_diff[i] = std::abs(y_values[i] - raw[i]);
        gamma = WeightedPercentile(abs_diff, weights, options_.alpha * 100.0, &order);
        for (int i = 0; i < m; ++i) {
          const double diff = y_values[i] - raw[i];
          residual[i] = std::abs(diff) <= gamma ? diff : (diff > 0.0 ? gamma : -gamma);
        }
        break;
    }
    if (subsample) {
      for (int i = 0; i < m; ++i) stage_weights[i] = weights[i] * (in_bag[i] ? 1.0 : 0.0);
    }

    RegressionTree& tree = trees_[stage];
    builder.Build(Xf, residual.data(), stage_weights.data(), &random_state, &tree, &row_leaf);

    if (loss != Loss::kSquaredError) {
      // Line search per leaf over its in-bag rows (in row order), d = y - F_{k-1}.
      leaf_rows.assign(tree.NumNodes(), {});
      for (int i = 0; i < m; ++i) {
        if (in_bag[i]) leaf_rows[row_leaf[i]].push_back(i);
      }
      for (int node = 0; node < tree.NumNodes(); ++node) {
        if (!tree.nodes()[node].IsLeaf() || leaf_rows[node].empty()) continue;
        leaf_diff.clear();
        leaf_weights.clear();
        for (int i : leaf_rows[node]) {
          leaf_diff.push_back(y_values[i] - raw[i]);
          leaf_weights.push_back(stage_weights[i]);
        }
        const double median = WeightedPercentile(leaf_diff, leaf_weights, 50.0, &order);
        double value = median;
        if (loss == Loss::kHuber) {
          // med + mean(sign(d - med) min(|d - med|, gamma))
          clipped.clear();
          for (double d : leaf_diff) {
            const double r = d - median;
            const double sign = r > 0.0 ? 1.0 : (r < 0.0 ? -1.0 : 0.0);
            clipped.push_back(sign * std::min(std::abs(r), gamma));
          }
          value = median +
                  NumpySum(clipped.data(), clipped.size()) / static_cast<double>(clipped.size());
        }
        tree.SetLeafValue(node, value);
      }
    }
    // F_k = F_{k-1} + learning_rate h_k (out-of-bag rows too).
    for (int i = 0; i < m; ++i) {
      raw[i] += options_.learning_rate * tree.nodes()[row_leaf[i]].value;
    }
  }
}

Eigen::VectorXd GbdtRegressor::PredictColumn(const Eigen::MatrixXd& X) const {
  const Eigen::MatrixXf Xf = X.cast<float>();
  Eigen::VectorXd out = Eigen::VectorXd::Constant(X.rows(), init_);
  // Stage by stage, as scikit-learn sums them.
  for (const RegressionTree& tree : trees_) {
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      out[i] += options_.learning_rate * tree.Predict(Xf, i);
    }
  }
  return out;
}

}  // namespace

void GbdtOptions::DeclareFields(FieldVisitor* v) {
  constexpr int kMaxInt = std::numeric_limits<int>::max();
  v->Visit(Field("loss", "loss minimised by the boosting stages")
               .Choices({"squared_error", "absolute_error", "huber"}),
           &loss);
  v->Visit(Field("alpha", "huber: quantile of |residual| beyond which errors count linearly")
               .Above(0).Below(1),
           &alpha);
  v->Visit(Field("learning_rate", "shrinkage applied to each stage's tree").Above(0).Max(1),
           &learning_rate);
  v->Visit(Field("n_estimators", "boosting stages").Range(1, 100000), &n_estimators);
  v->Visit(Field("max_depth", "depth of each tree; 0 = unlimited").Range(0, 1000), &max_depth);
  v->Visit(Field("min_samples_split", "rows a node needs to be split").Range(2, kMaxInt),
           &min_samples_split);
  v->Visit(Field("min_samples_leaf", "rows every leaf keeps").Range(1, kMaxInt),
           &min_samples_leaf);
  v->Visit(Field("subsample", "fraction of rows each stage is fitted on").Above(0).Max(1),
           &subsample);
  v->Visit(Field("max_features", "features examined per split; 0 = all").Range(0, kMaxInt),
           &max_features);
  v->Visit(Field("seed", "random seed (scikit-learn random_state)").Range(0, kMaxInt), &seed);
  v->Visit(Field("tie_order", "order of rows with equal feature values in a node: sklearn "
                              "(scikit-learn's sort, bit-exact parity) or rows (row order: faster "
                              "where values repeat; sums differ at round-off)")
               .Choices({"sklearn", "rows"}),
           &tie_order);
}

GbdtOptions GbdtOptions::FromParams(const ParamMap& params) {
  GbdtOptions o;
  ReadParams("learner 'gbdt'", params, FieldsOf(&o));
  return o;
}

bool GbdtOptions::IsValid(std::string* error) const {
  const std::string message = ValidateObject(*this);
  if (error != nullptr) *error = message;
  return message.empty();
}

std::unique_ptr<Regressor> NewGbdtRegressor(const GbdtOptions& options) {
  return std::make_unique<GbdtRegressor>(options);
}

}  // namespace idcal
