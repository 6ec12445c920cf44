// Gradient-boosted regression trees, a faithful re-implementation of scikit-learn 1.2's
// GradientBoostingRegressor (friedman_mse trees, depth-first, splitter "best").
//
//   F_0(x)   = init: weighted mean of y (squared_error) or median (absolute_error, huber; see
//              below)
//   stage k: r_i = -dL/dF at F_{k-1}(x_i)                    (negative gradient)
//            fit a regression tree h_k to r on the stage's rows
//            set each leaf value by the loss's line search
//            F_k(x) = F_{k-1}(x) + learning_rate * h_k(x)
//   negative gradients and leaf values per loss:
//     squared_error:  r = y - F;               leaf = tree's weighted mean of r
//     absolute_error: r = +1 if y - F > 0 else -1;  leaf = weighted median of (y - F) in the leaf
//     huber:          gamma = weighted alpha-quantile of |y - F| over all rows,
//                     r = y - F where |y - F| <= gamma, else gamma sign(y - F);
//                     leaf = med + mean(sign(d - med) min(|d - med|, gamma)), d = y - F in the
//                     leaf, med = weighted median of d (the mean is unweighted, as in sklearn)
// "Weighted median / quantile" is scikit-learn's lower weighted percentile: the smallest value
// whose cumulative weight reaches q * total weight.
//
// The median of the absolute_error / huber init is scikit-learn's too, which depends on how fit()
// was called: with all weights 1 (no weights given) it is np.percentile(y, 50), interpolating
// between the two middle values; otherwise the lower weighted median above. (scikit-learn called
// with an explicit all-ones sample_weight uses the lower median; this interface cannot tell.)
//
// Randomness is numpy's: the seed drives a numpy-compatible MT19937 RandomState; each tree draws
// its splitter seed from it and, for subsample < 1, each stage first draws its in-bag rows from it
// with scikit-learn's selection sampling. The same data, options and seed therefore give
// scikit-learn's model with random_state = seed bit for bit: same trees (ties between features
// broken alike) and the same floating-point sums taken in the same order.
#ifndef IDCAL_REGRESSION_GBDT_REGRESSOR_H_
#define IDCAL_REGRESSION_GBDT_REGRESSOR_H_

#include <memory>
#include <string>
#include <vector>

#include "idcal/core/fields.h"
#include "idcal/regression/regressor.h"

namespace idcal {

struct GbdtOptions {
  std::string loss = "squared_error";  // "squared_error" | "absolute_error" | "huber"
  double alpha = 0.9;                  // huber: quantile of |residual| that sets gamma, (0, 1)
  double learning_rate = 0.1;          // shrinkage of each stage's tree, (0, 1]
  int n_estimators = 100;              // number of boosting stages
  int max_depth = 3;                   // depth of each tree; 0 = unlimited
  int min_samples_split = 2;           // rows a node needs to be split
  int min_samples_leaf = 1;            // rows every leaf keeps
  double subsample = 1.0;              // fraction of rows drawn (without replacement) per stage
  int max_features = 0;                // features examined per split; 0 = all
  int seed = 0;                        // scikit-learn random_state
  // "sklearn": rows with equal values are ordered as scikit-learn's sort orders them (bit-exact
  // parity); "rows": in row order, from columns sorted once (faster where values repeat, e.g.
  // joint grids; results differ from scikit-learn's at round-off).
  std::string tie_order = "sklearn";

  // The declaration of every parameter above (key = field name): bounds, choices, description.
  void DeclareFields(FieldVisitor* v);
  // Reads the parameters from `params`; throws InputError on unknown keys and bad values.
  static GbdtOptions FromParams(const ParamMap& params);
  // False (with a reason in *error when given) when a field breaks its declaration.
  bool IsValid(std::string* error = nullptr) const;
};

// The learner "gbdt" (single output; wrap in PerAxisRegressor for several). Supports weights.
// Throws std::invalid_argument when the options are invalid.
std::unique_ptr<Regressor> NewGbdtRegressor(const GbdtOptions& options);

}  // namespace idcal

#endif  // IDCAL_REGRESSION_GBDT_REGRESSOR_H_
