// Epsilon-support-vector regression through libsvm (the solver scikit-learn's SVR wraps).
//
// Dual problem solved by libsvm's SMO (second-order working-set selection, optional shrinking):
//   min over a, a*  1/2 (a - a*)^T K (a - a*) + epsilon sum (a + a*) - sum y_i (a_i - a*_i)
//   s.t.  sum (a_i - a*_i) = 0,  0 <= a_i, a*_i <= C,   stopped when the KKT gap is below tol.
// Prediction  f(x) = sum_i (a_i - a*_i) K(x_i, x) - rho, with the kernel
//   rbf      K = exp(-gamma |x - x'|^2)
//   linear   K = x^T x'
//   poly     K = (gamma x^T x' + coef0)^degree
//   sigmoid  K = tanh(gamma x^T x' + coef0)
// gamma is chosen by gamma_mode:
//   "scale"  gamma = 1 / (d Var(X)), Var over all m d entries of the training X (1 when that
//            variance is 0), as scikit-learn's gamma='scale' (the default)
//   "auto"   gamma = 1 / d
//   "value"  gamma = the `gamma` option (> 0)
// From a ParamMap, giving `gamma` without `gamma_mode` selects "value"; `gamma` together with
// gamma_mode "scale" or "auto" is rejected. Inputs are used as given: wrap the learner in a
// StandardizedRegressor for scikit-learn's usual StandardScaler + SVR pipeline.
//
// Standard libsvm has no per-sample weights: SupportsWeights() is false (Train rejects weights
// other than 1). libsvm's console output is silenced. A trained model cannot be copied; Clone()
// returns an untrained learner with the same options.
#ifndef IDCAL_REGRESSION_SVR_REGRESSOR_H_
#define IDCAL_REGRESSION_SVR_REGRESSOR_H_

#include <memory>
#include <string>
#include <vector>

#include "idcal/core/fields.h"
#include "idcal/regression/regressor.h"

namespace idcal {

enum class SvrKernel { kRbf, kLinear, kPoly, kSigmoid };
// "rbf", "linear", "poly", "sigmoid".
const EnumNames<SvrKernel>& SvrKernelNames();
enum class SvrGammaMode { kScale, kAuto, kValue };
// "scale", "auto", "value".
const EnumNames<SvrGammaMode>& SvrGammaModeNames();

struct SvrOptions {
  // Kernel: "rbf" | "linear" | "poly" | "sigmoid".
  SvrKernel kernel = SvrKernel::kRbf;
  // Penalty C on the errors beyond epsilon (> 0); key "C".
  double c = 1.0;
  // Half-width of the insensitive tube (>= 0), in target units.
  double epsilon = 0.1;
  // How gamma is chosen: "scale" | "auto" | "value" (see above).
  SvrGammaMode gamma_mode = SvrGammaMode::kScale;
  // Kernel coefficient for gamma_mode "value" (> 0); must stay 0 for the other modes.
  double gamma = 0.0;
  // Degree of the poly kernel (>= 0).
  int degree = 3;
  // Constant term of the poly and sigmoid kernels.
  double coef0 = 0.0;
  // Stopping tolerance of the SMO solver (> 0; libsvm's eps).
  double tol = 1e-3;
  // Use libsvm's shrinking heuristic.
  bool shrinking = true;
  // Kernel cache size in MB (> 0).
  double cache_size = 200.0;

  // The declaration of every option above (key = field name, except "C" for `c`).
  void DeclareFields(FieldVisitor* v);
  // False with a message when a value breaks its declaration or the options are inconsistent.
  bool IsValid(std::string* error) const;
  // Reads the options from `params`; throws InputError on unknown keys or bad values.
  static SvrOptions FromParams(const ParamMap& params);
};

// A single-output learner named "svr". Throws std::invalid_argument when the options are invalid;
// Train throws std::invalid_argument when libsvm's svm_check_parameter rejects the problem.
// libsvm's version (libsvm_version, e.g. "324").
std::string LibsvmVersion();

std::unique_ptr<Regressor> NewSvrRegressor(const SvrOptions& options = {});

}  // namespace idcal

#endif  // IDCAL_REGRESSION_SVR_REGRESSOR_H_
