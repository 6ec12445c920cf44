// Kernel ridge regression (scikit-learn's KernelRidge): with the Gram matrix K_ij = k(x_i, x_j)
// and sample weights w (all 1 when none are given),
//   minimise  sum_i w_i (y_i - f(x_i))^2 + alpha |f|_H^2,   f(x) = sum_i c_i k(x, x_i)
//   W^1/2 = diag(sqrt w),  (W^1/2 K W^1/2 + alpha I) d = W^1/2 y,  c = W^1/2 d
// solved by a Cholesky (LDLT) factorisation; prediction f(x*) = k(x*, X) c. Kernels:
//   rbf        exp(-gamma |x - x'|^2)
//   laplacian  exp(-gamma |x - x'|_1)
//   polynomial (gamma x.x' + coef0)^degree
//   linear     x.x'
// gamma = 0 means 1 / d (d input columns), as scikit-learn's default. There is no intercept:
// the factory standardises inputs and targets first (standardize, scale_targets on). An integer
// weight gives the model of that row duplicated (the objective is the same).
#ifndef IDCAL_REGRESSION_KERNEL_RIDGE_REGRESSOR_H_
#define IDCAL_REGRESSION_KERNEL_RIDGE_REGRESSOR_H_

#include <memory>
#include <string>

#include "idcal/core/fields.h"
#include "idcal/regression/regressor.h"

namespace idcal {

enum class KernelRidgeKernel { kRbf, kLaplacian, kPolynomial, kLinear };
// "rbf", "laplacian", "polynomial", "linear".
const EnumNames<KernelRidgeKernel>& KernelRidgeKernelNames();

struct KernelRidgeOptions {
  double alpha = 1.0;  // ridge strength (> 0)
  KernelRidgeKernel kernel = KernelRidgeKernel::kRbf;
  double gamma = 0.0;           // 0 = 1 / d
  int degree = 3;               // polynomial
  double coef0 = 1.0;           // polynomial

  void DeclareFields(FieldVisitor* v);
  bool IsValid(std::string* error) const;
  static KernelRidgeOptions FromParams(const ParamMap& params);
};

// Factory name "kernel_ridge". Throws std::invalid_argument on invalid options.
std::unique_ptr<Regressor> NewKernelRidgeRegressor(const KernelRidgeOptions& options);

}  // namespace idcal

#endif  // IDCAL_REGRESSION_KERNEL_RIDGE_REGRESSOR_H_
