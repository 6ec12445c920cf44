// Linear regression y = x^T coef + b trained by plain stochastic gradient descent on the squared
// loss, following scikit-learn 1.2's SGDRegressor (its defaults are the defaults here).
//
// Objective:  sum_i w_i L(p_i, y_i) + alpha R(coef),   L = (p - y)^2 / 2,   p = x^T coef + b,
//   R = |coef|^2 / 2 (l2),  |coef|_1 (l1),  (1 - l1_ratio) |coef|^2 / 2 + l1_ratio |coef|_1
//   (elasticnet), 0 (none). The intercept is not penalised.
// One epoch visits the m rows once, in an order reshuffled every epoch when `shuffle` is on (a
// Fisher-Yates shuffle of the previous order, driven by Rng(seed)). For each row, with t the
// number of steps so far plus one:
//   eta = eta0                                  (constant, adaptive)
//       = eta0 / t^power_t                      (invscaling)
//       = 1 / (alpha (t0 + t - 1)),  t0 = 1 / (eta0' alpha),  eta0' = sqrt(1 / sqrt(alpha))
//                                               (optimal: Bottou's schedule, as scikit-learn)
//   g    = clip(p - y, -1e12, 1e12)             (dL/dp, clipped as scikit-learn does)
//   coef <- max(0, 1 - (1 - l1_ratio) eta alpha) coef        (l2 / elasticnet shrinkage)
//   coef <- coef - eta w_i g x,   b <- b - eta w_i g
//   l1 / elasticnet: truncated cumulative L1 penalty (Tsuruoka et al. 2009) with
//   u += l1_ratio eta alpha, clipping each coefficient at zero
// With `average` the model returned is the running mean of the iterates (coef, b) over all steps.
// Stopping: after each epoch, with S the epoch's summed loss sum_i w_i L(p_i, y_i) (p_i taken
// before row i's step) and best the smallest S so far, an epoch counts as "no improvement" when
// S > best - tol sum(w); after n_iter_no_change such epochs in a row training stops (adaptive:
// eta is divided by 5 instead while eta > 1e-6). A negative tol disables the rule, so exactly
// max_iter epochs run. Non-finite coefficients raise std::runtime_error (scale the inputs).
//
// Sample weights multiply each row's gradient step (scikit-learn's semantics); the L2 shrinkage
// and the step counter t advance for zero-weight rows too, so a weight is not a duplication.
//
// Differences from scikit-learn: the shuffle uses idcal's Rng, so results are reproducible for a
// seed but not bit-equal to scikit-learn's for any random_state; the stopping loss is weighted
// (scikit-learn sums unweighted losses and compares with tol * m; identical for unit weights);
// the weights are stored as a plain vector (scikit-learn keeps a scale factor, which only changes
// round-off); no early_stopping / validation_fraction, warm_start, partial_fit or other losses.
#ifndef IDCAL_REGRESSION_SGD_REGRESSOR_H_
#define IDCAL_REGRESSION_SGD_REGRESSOR_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "idcal/core/fields.h"
#include "idcal/regression/regressor.h"

namespace idcal {

enum class SgdPenalty { kL2, kL1, kElasticNet, kNone };
// "l2", "l1", "elasticnet", "none".
const EnumNames<SgdPenalty>& SgdPenaltyNames();
enum class SgdLearningRate { kInvScaling, kConstant, kOptimal, kAdaptive };
// "invscaling", "constant", "optimal", "adaptive".
const EnumNames<SgdLearningRate>& SgdLearningRateNames();

struct SgdOptions {
  // Regulariser: "l2" | "l1" | "elasticnet" | "none".
  SgdPenalty penalty = SgdPenalty::kL2;
  // Regularisation strength (also sets the "optimal" schedule; must be > 0 there).
  double alpha = 1e-4;
  // Share of L1 in the elasticnet penalty, in [0, 1].
  double l1_ratio = 0.15;
  // Step-size schedule: "invscaling" | "constant" | "optimal" | "adaptive".
  SgdLearningRate learning_rate = SgdLearningRate::kInvScaling;
  // Initial step size (> 0; unused by "optimal").
  double eta0 = 0.01;
  // Exponent of the invscaling schedule eta0 / t^power_t.
  double power_t = 0.25;
  // Maximum number of epochs.
  int max_iter = 1000;
  // Stopping tolerance on the epoch loss; negative = run all max_iter epochs.
  double tol = 1e-3;
  // Epochs without improvement before stopping (or dividing eta, adaptive).
  int n_iter_no_change = 5;
  // Reshuffle the rows before every epoch.
  bool shuffle = true;
  // Fit the unpenalised intercept b (else b = 0).
  bool fit_intercept = true;
  // Return the average of the iterates (averaged SGD) instead of the last one.
  bool average = false;
  // Seed of the shuffle.
  uint64_t seed = 0;

  // The declaration of every option above (key = field name).
  void DeclareFields(FieldVisitor* v);
  // False with a message when a value breaks its declaration or the options are inconsistent.
  bool IsValid(std::string* error) const;
  // Reads the options from `params`; throws InputError on unknown keys or bad values.
  static SgdOptions FromParams(const ParamMap& params);
};

// A single-output learner named "sgd". Throws std::invalid_argument when the options are invalid.
std::unique_ptr<Regressor> NewSgdRegressor(const SgdOptions& options = {});

}  // namespace idcal

#endif  // IDCAL_REGRESSION_SGD_REGRESSOR_H_
