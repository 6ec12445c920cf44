// Explicit factory: residual learners by name, with their pipeline.
//
// Every learner accepts, besides its own hyper-parameters, two pipeline keys:
//   standardize    standardise the inputs with the training mean / std (StandardizedRegressor)
//   scale_targets  standardise the targets too
// whose defaults depend on the learner (on for the kernel, linear-SGD and neural learners, off for
// trees and Bayesian ridge, matching the scikit-learn references). Unknown keys are errors.
#ifndef IDCAL_REGRESSION_REGRESSOR_FACTORY_H_
#define IDCAL_REGRESSION_REGRESSOR_FACTORY_H_

#include <memory>
#include <string>
#include <vector>

#include "idcal/core/fields.h"
#include "idcal/regression/regressor.h"

namespace idcal {

// "gbdt", "xgboost", "random_forest", "bayesian_ridge", "sgd", "svr", "mlp", "gpr",
// "kernel_ridge", "ensemble".
std::vector<std::string> RegressorNames();

// One-line description of a learner (for --help and the config docs).
std::string DescribeRegressorBriefly(const std::string& name);

// Every key `name` accepts (its own and the pipeline keys), with defaults, bounds, descriptions.
std::vector<DescribedField> DescribeRegressor(const std::string& name);

// The single-output learner `name` (wrapped in its standardisation step when enabled). Throws
// InputError on an unknown name (listing the valid ones) or a bad / unknown parameter.
std::unique_ptr<Regressor> CreateRegressor(const std::string& name, const ParamMap& params = {});

// One copy of CreateRegressor(name, params) per output column: the model for 3-axis residuals.
std::unique_ptr<Regressor> CreatePerAxisRegressor(const std::string& name,
                                                  const ParamMap& params = {});

}  // namespace idcal

#endif  // IDCAL_REGRESSION_REGRESSOR_FACTORY_H_
