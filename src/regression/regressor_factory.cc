#include "idcal/regression/regressor_factory.h"

#include <algorithm>
#include <functional>
#include <map>
#include <sstream>

#include "idcal/core/error.h"
#include "idcal/regression/bayesian_ridge_regressor.h"
#include "idcal/regression/ensemble_regressor.h"
#include "idcal/regression/gbdt_regressor.h"
#include "idcal/regression/gpr_regressor.h"
#include "idcal/regression/kernel_ridge_regressor.h"
#include "idcal/regression/mlp_regressor.h"
#include "idcal/regression/per_axis_regressor.h"
#include "idcal/regression/standardized_regressor.h"
#include "idcal/regression/random_forest_regressor.h"
#include "idcal/regression/sgd_regressor.h"
#include "idcal/regression/svr_regressor.h"
#include "idcal/regression/xgboost_regressor.h"

namespace idcal {
namespace {

// The pipeline keys every learner takes beside its own; the defaults depend on the learner.
struct ScalingStep {
  bool standardize = false;
  bool scale_targets = false;

  void DeclareFields(FieldVisitor* v) {
    v->Visit(Field("standardize", "standardise the inputs with the training mean and std"),
             &standardize);
    v->Visit(Field("scale_targets", "standardise the targets as well"), &scale_targets);
  }
};

struct Entry {
  std::string name;
  std::string brief;
  ScalingStep scaling;  // defaults of the pipeline keys
  std::function<std::unique_ptr<Regressor>(const ParamMap&)> create;
  std::function<std::vector<DescribedField>()> describe;
};

// One Options type (with FromParams and DeclareFields) as the create / describe pair of a row.
template <class Options>
Entry MakeEntry(std::string name, std::string brief, bool standardize, bool scale_targets,
                std::unique_ptr<Regressor> (*make)(const Options&)) {
  return {std::move(name), std::move(brief), ScalingStep{standardize, scale_targets},
          [make](const ParamMap& p) { return make(Options::FromParams(p)); },
          [] {
            Options defaults;
            return DescribeFields(FieldsOf(&defaults));
          }};
}

// The ensemble's own key, declared once.
struct EnsembleOptions {
  std::string members = "svr,gpr";

  void DeclareFields(FieldVisitor* v) {
    v->Visit(Field("members", "learners averaged, comma-separated (each with its own keys as "
                              "<member>.<key>, e.g. svr.C)")
                 .Check(
                     [](const std::string& text) -> std::string {
                       if (text.empty()) return "needs at least one member";
                       return "";
                     },
                     "comma-separated learner names"),
             &members);
  }
};

std::unique_ptr<Regressor> MakeEnsemble(const ParamMap& params) {
  EnsembleOptions options;
  ParamMap own;
  std::map<std::string, ParamMap> member_params;
  for (const auto& item : params.values()) {
    const size_t dot = item.first.find('.');
    if (dot == std::string::npos) {
      own.Set(item.first, item.second);
    } else {
      member_params[item.first.substr(0, dot)].Set(item.first.substr(dot + 1), item.second);
    }
  }
  ReadParams("learner 'ensemble'", own, FieldsOf(&options));
  std::vector<std::string> names;
  std::stringstream list(options.members);
  for (std::string name; std::getline(list, name, ',');) {
    name.erase(0, name.find_first_not_of(' '));
    name.erase(name.find_last_not_of(' ') + 1);
    if (name == "ensemble") throw InputError("learner 'ensemble': a member cannot be an ensemble");
    if (name.empty()) throw InputError("learner 'ensemble': members has an empty name");
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      throw InputError("learner 'ensemble': member '" + name + "' is listed twice");
    }
    names.push_back(name);
  }
  for (const auto& entry : member_params) {
    if (std::find(names.begin(), names.end(), entry.first) == names.end()) {
      throw InputError("learner 'ensemble': parameters for '" + entry.first +
                       "', which is not a member (members: " + options.members + ")");
    }
  }
  std::vector<std::unique_ptr<Regressor>> members;
  for (const std::string& name : names) {
    const auto it = member_params.find(name);
    members.push_back(CreateRegressor(name, it == member_params.end() ? ParamMap() : it->second));
  }
  return NewEnsembleRegressor(std::move(members));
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
      MakeEntry<KernelRidgeOptions>("kernel_ridge", "kernel ridge regression (scikit-learn's "
                                    "KernelRidge)", true, true, NewKernelRidgeRegressor),
      {"ensemble", "mean of several learners (members: \"svr,gpr\")", ScalingStep{false, false},
       MakeEnsemble,
       [] {
         EnsembleOptions defaults;
         std::vector<DescribedField> fields = DescribeFields(FieldsOf(&defaults));
         DescribedField member;
         member.path = "<member>.<key>";
         member.spec = Field("<member>.<key>", "a key of one member, e.g. svr.C: 3");
         fields.push_back(member);
         return fields;
       }},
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

// The names of the pipeline keys.
const std::vector<std::string>& ScalingKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> names;
    ScalingStep step;
    for (const DescribedField& field : DescribeFields(FieldsOf(&step))) names.push_back(field.path);
    return names;
  }();
  return keys;
}

}  // namespace

std::vector<std::string> RegressorNames() {
  std::vector<std::string> names;
  for (const Entry& entry : Table()) names.push_back(entry.name);
  return names;
}

std::string DescribeRegressorBriefly(const std::string& name) { return Find(name).brief; }

std::vector<DescribedField> DescribeRegressor(const std::string& name) {
  const Entry& entry = Find(name);
  std::vector<DescribedField> fields = entry.describe();
  ScalingStep defaults = entry.scaling;
  for (DescribedField& field : DescribeFields(FieldsOf(&defaults))) fields.push_back(std::move(field));
  return fields;
}

std::unique_ptr<Regressor> CreateRegressor(const std::string& name, const ParamMap& params) {
  const Entry& entry = Find(name);
  const std::string owner = "learner '" + name + "'";
  ParamMap own, step_params;
  for (const auto& item : params.values()) {
    const bool is_step = std::find(ScalingKeys().begin(), ScalingKeys().end(), item.first) !=
                         ScalingKeys().end();
    (is_step ? step_params : own).Set(item.first, item.second);
  }
  ScalingStep step = entry.scaling;
  ReadParams(owner, step_params, FieldsOf(&step));
  std::unique_ptr<Regressor> learner = entry.create(own);
  if (!step.standardize && !step.scale_targets) return learner;
  if (!step.standardize) throw InputError(owner + ": scale_targets needs standardize: true");
  return std::make_unique<StandardizedRegressor>(std::move(learner), step.scale_targets);
}

std::unique_ptr<Regressor> CreatePerAxisRegressor(const std::string& name, const ParamMap& params) {
  return std::make_unique<PerAxisRegressor>(CreateRegressor(name, params));
}

}  // namespace idcal
