// A learner ensemble: the mean of the predictions of several learners, each trained on the same
// data. Factory name "ensemble" with the key `members` (learner names, comma-separated, e.g.
// "svr,gpr") and each member's own keys prefixed by its name ("svr.C", "gpr.n_restarts"); a
// member is built by CreateRegressor, so it has its own standardisation step.
#ifndef IDCAL_REGRESSION_ENSEMBLE_REGRESSOR_H_
#define IDCAL_REGRESSION_ENSEMBLE_REGRESSOR_H_

#include <memory>
#include <vector>

#include "idcal/regression/regressor.h"

namespace idcal {

// The mean of `members` (at least one; each untrained). Sample weights go to every member, so
// the ensemble supports weights only when every member does. Throws std::invalid_argument on an
// empty list.
std::unique_ptr<Regressor> NewEnsembleRegressor(std::vector<std::unique_ptr<Regressor>> members);

}  // namespace idcal

#endif  // IDCAL_REGRESSION_ENSEMBLE_REGRESSOR_H_
