#include "idcal/regression/regressor_factory.h"

#include <functional>

#include "idcal/core/error.h"
#include "idcal/regression/bayesian_ridge_regressor.h"
#include "idcal/regression/gbdt_regressor.h"
#include "idcal/regression/gpr_regressor.h"
#include "idcal/regression/mlp_regressor.h"
#include "idcal/regression/pipeline.h"
#include "idcal/regression/random_forest_regressor.h"
#include "idcal/regression/sgd_regressor.h"
#include "idcal/regression/svr_regressor.h"
#include "idcal/regression/xgboost_regressor.h"

namespace idcal {
namespace {

struct Entry {
  std::string name;
  std::string brief;
  bool standardize;    // default of the `standardize` key
  bool scale_targets;  // default of the `scale_targets` key
  std::function<std::unique_ptr<Regressor>(const ParamMap&)> create;
  std::function<std::vector<ParamSpec>()> describe;
};

// Options::FromParams both parses and declares a learner's keys; this turns one Options type into
// the create / describe pair of a table row.
template <class Options>
Entry MakeEntry(std::string name, std::string brief, bool standardize, bool scale_targets,
                std::unique_ptr<Regressor> (*make)(const Options&)) {
  return {std::move(name), std::move(brief), standardize, scale_targets,
          [make](const ParamMap& p) { return make(Options::FromParams(p)); },
          [] {
            std::vector<ParamSpec> specs;
            Options::FromParams(ParamMap(), &specs);
            return specs;
          }};
}

const std::vector<Entry>& Table() {
  static const std::vector<Entry> table = {
      MakeEntry<GbdtOptions>("gbdt", "gradient-boosted regression trees (scikit-learn's GBDT)",
                             false, false, NewGbdtRegressor),
      MakeEntry<XgboostOptions>("xgboost", "XGBoost gradient boosting (C API)", false, false,
                                NewXgboostRegressor),
      MakeEntry<RandomForestOptions>("random_forest", "random forest of regression trees", false,
                                     false, NewRandomForestRegressor),
      MakeEntry<BayesianRidgeOptions>("bayesian_ridge", "Bayesian ridge regression (evidence)",
                                      false, false, NewBayesianRidgeRegressor),
      MakeEntry<SgdOptions>("sgd", "linear model trained by stochastic gradient descent", true,
                            false, NewSgdRegressor),
      MakeEntry<SvrOptions>("svr", "epsilon-support vector regression (libsvm)", true, false,
                            NewSvrRegressor),
      MakeEntry<MlpOptions>("mlp", "back-propagation neural network (1-2 hidden layers)", true,
                            true, NewMlpRegressor),
      MakeEntry<GprOptions>("gpr", "Gaussian-process regression (ARD RBF / Matern 5/2)", true,
                            false, NewGprRegressor),
  };
  return table;
}

const Entry& Find(const std::string& name) {
  for (const Entry& entry : Table()) {
    if (entry.name == name) return entry;
  }
  std::string valid;
  for (const Entry& entry : Table()) valid += (valid.empty() ? "" : ", ") + entry.name;
  throw InputError("unknown learner '" + name + "' (valid: " + valid + ")");
}

std::vector<ParamSpec> PipelineSpecs(const Entry& entry) {
  return {{"standardize", ParamSpec::Kind::kBool, entry.standardize ? "true" : "false", 0, 1, {},
           "standardise the inputs with the training mean and std"},
          {"scale_targets", ParamSpec::Kind::kBool, entry.scale_targets ? "true" : "false", 0, 1,
           {}, "standardise the targets as well"}};
}

bool TakeBool(ParamMap* params, const std::string& owner, const std::string& key, bool fallback) {
  const ParamValue* value = params->Find(key);
  if (value == nullptr) return fallback;
  const bool* b = std::get_if<bool>(value);
  if (b == nullptr) {
    throw InputError(owner + ": parameter '" + key + "' = " + ParamValueToString(*value) +
                     ": must be true or false");
  }
  const bool result = *b;
  ParamMap rest;
  for (const auto& item : params->values()) {
    if (item.first != key) rest.Set(item.first, item.second);
  }
  *params = rest;
  return result;
}

}  // namespace

std::vector<std::string> RegressorNames() {
  std::vector<std::string> names;
  for (const Entry& entry : Table()) names.push_back(entry.name);
  return names;
}

std::string DescribeRegressorBriefly(const std::string& name) { return Find(name).brief; }

std::vector<ParamSpec> DescribeRegressor(const std::string& name) {
  const Entry& entry = Find(name);
  std::vector<ParamSpec> specs = entry.describe();
  for (ParamSpec& spec : PipelineSpecs(entry)) specs.push_back(std::move(spec));
  return specs;
}

std::unique_ptr<Regressor> CreateRegressor(const std::string& name, const ParamMap& params) {
  const Entry& entry = Find(name);
  const std::string owner = "learner '" + name + "'";
  ParamMap own = params;
  const bool standardize = TakeBool(&own, owner, "standardize", entry.standardize);
  const bool scale_targets = TakeBool(&own, owner, "scale_targets", entry.scale_targets);
  std::unique_ptr<Regressor> learner = entry.create(own);
  if (!standardize && !scale_targets) return learner;
  if (!standardize) {
    throw InputError(owner + ": scale_targets needs standardize: true");
  }
  return std::make_unique<StandardizedRegressor>(std::move(learner), scale_targets);
}

std::unique_ptr<Regressor> CreatePerAxisRegressor(const std::string& name, const ParamMap& params) {
  return std::make_unique<PerAxisRegressor>(CreateRegressor(name, params));
}

}  // namespace idcal
