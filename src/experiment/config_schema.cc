// The declaration of every experiment configuration key: one ConfigKey per key, in ConfigKeys().
#include "config_schema.h"

#include <cctype>
#include <cmath>
#include <set>
#include <type_traits>

#include "idcal/calibration/calibrator.h"
#include "idcal/core/error.h"
#include "idcal/diffusion/membership_function.h"
#include "idcal/diffusion/skew_rule.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/robot_geometry.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {
namespace internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

ConfigKey Section(std::string path, std::string description) {
  return DeclareKey(std::move(path), KeyKind::kSection, std::move(description));
}

// The typed keys bind one field through `get`, a generic lambda `[](auto& c) -> auto& {...}`
// that works on both a const and a mutable ExperimentConfig.
template <class Get>
ConfigKey Bool(std::string path, Get get, std::string description) {
  ConfigKey key = DeclareKey(std::move(path), KeyKind::kBool, std::move(description));
  key.read = [get](const Located& v, const ConfigKey&, ParseContext* ctx, ExperimentConfig* c) {
    get(*c) = ReadBool(v, *ctx);
  };
  key.write = [get](const ExperimentConfig& c, YAML::Emitter* out) {
    *out << (get(c) ? "true" : "false");
  };
  return key;
}

template <class Get>
ConfigKey Int(std::string path, Get get, double lower, double upper, std::string description) {
  ConfigKey key = DeclareKey(std::move(path), KeyKind::kInt, std::move(description));
  key.lower = lower;
  key.upper = upper;
  key.read = [get](const Located& v, const ConfigKey& k, ParseContext* ctx, ExperimentConfig* c) {
    using Field = std::remove_reference_t<decltype(get(*c))>;
    get(*c) = static_cast<Field>(ReadInt(v, k, *ctx));
  };
  key.write = [get](const ExperimentConfig& c, YAML::Emitter* out) {
    *out << std::to_string(get(c));
  };
  return key;
}

template <class Get>
ConfigKey Double(std::string path, Get get, double lower, bool lower_open, double upper,
                 bool upper_open, std::string description) {
  ConfigKey key = DeclareKey(std::move(path), KeyKind::kDouble, std::move(description));
  key.lower = lower;
  key.upper = upper;
  key.lower_open = lower_open;
  key.upper_open = upper_open;
  key.read = [get](const Located& v, const ConfigKey& k, ParseContext* ctx, ExperimentConfig* c) {
    get(*c) = ReadDouble(v, k, *ctx);
  };
  key.write = [get](const ExperimentConfig& c, YAML::Emitter* out) {
    *out << DoubleLiteral(get(c));
  };
  return key;
}

// kString, kPath or kChoice (with `choices`); nullable keys read null as "" and write "" as null.
template <class Get>
ConfigKey Text(std::string path, KeyKind kind, Get get, std::vector<std::string> choices,
               std::string description, bool nullable = false) {
  ConfigKey key = DeclareKey(std::move(path), kind, std::move(description));
  key.choices = std::move(choices);
  key.nullable = nullable;
  key.read = [get](const Located& v, const ConfigKey& k, ParseContext* ctx, ExperimentConfig* c) {
    get(*c) = ReadString(v, k, *ctx);
  };
  key.write = [get, nullable](const ExperimentConfig& c, YAML::Emitter* out) {
    if (nullable && get(c).empty()) {
      *out << YAML::Null;
    } else {
      EmitString(get(c), out);
    }
  };
  return key;
}

// A documentation-only key of a list entry (read by the list's reader).
ConfigKey EntryKey(std::string path, KeyKind kind, std::string default_text,
                   std::string description) {
  ConfigKey key = DeclareKey(std::move(path), kind, std::move(description));
  key.default_text = std::move(default_text);
  return key;
}

std::vector<std::string> WithNone(std::vector<std::string> names) {
  names.push_back("none");
  return names;
}

std::string CheckExperimentName(const std::string& name) {
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.' && c != '-') {
      return "name '" + name + "' may only contain letters, digits, '_', '.' and '-'";
    }
  }
  return name.empty() ? "the name is empty" : "";
}

std::string CheckLoss(const std::string& spec) {
  try {
    ParseLossSpec(spec);
  } catch (const InputError& e) {
    return e.message();
  }
  return "";
}

std::string CheckNotEmpty(const std::string& text) {
  return text.empty() ? "the path is empty" : "";
}

std::vector<ConfigKey> BuildTable() {
  using K = KeyKind;
  std::vector<ConfigKey> t;
  t.push_back(Text(
      "experiment", K::kString, [](auto& c) -> auto& { return c.experiment; }, {},
      "name of the experiment (prefix of its run directory)"));
  t.back().allowed = "[A-Za-z0-9_.-]+";
  t.back().check = CheckExperimentName;
  t.push_back(Int(
      "seed", [](auto& c) -> auto& { return c.seed; }, 0, kInf,
      "master seed: splits, ID-DE subsets, learners and tuners derive from it"));
  t.push_back(Int(
      "threads", [](auto& c) -> auto& { return c.threads; }, 0, 256,
      "worker threads (0 = all cores)"));

  t.push_back(Section("data",
                      "input pose tables (CSV); relative paths are taken from the "
                      "current directory"));
  t.push_back(Text(
      "data.train", K::kPath, [](auto& c) -> auto& { return c.data.train; }, {},
      "pose table the protocol draws its training (and, without `test`, test) "
      "rows from"));
  t.back().check = CheckNotEmpty;
  t.push_back(Text(
      "data.test", K::kPath, [](auto& c) -> auto& { return c.data.test; }, {},
      "null = evaluate with `split` on data.train; a path = hold-out protocol "
      "(train on data.train, test on this table; `split` is ignored)",
      /*nullable=*/true));

  t.push_back(Section("split", "how data.train is split into training and test rows"));
  t.push_back(Text(
      "split.kind", K::kChoice, [](auto& c) -> auto& { return c.split.kind; }, SplitKindNames(),
      "split protocol (holdout needs data.test)"));
  t.push_back(Int(
      "split.train_size", [](auto& c) -> auto& { return c.split.train_size; }, 0, 1e9,
      "repeated_random: training rows per split (0 = use train_fraction)"));
  t.push_back(Double(
      "split.train_fraction", [](auto& c) -> auto& { return c.split.train_fraction; }, 0, true, 1,
      true, "repeated_random: fraction of the rows used for training"));
  t.push_back(Int(
      "split.repeats", [](auto& c) -> auto& { return c.split.repeats; }, 1, 100000,
      "repeated_random, repeated_kfold: number of repetitions"));
  t.push_back(Int(
      "split.folds", [](auto& c) -> auto& { return c.split.folds; }, 2, 100000,
      "kfold, repeated_kfold: number of folds"));
  t.push_back(Bool(
      "split.shuffle", [](auto& c) -> auto& { return c.split.shuffle; },
      "kfold: shuffle the rows before forming the folds"));

  t.push_back(Section("calibration", "geometric calibration fitted on each training part"));
  t.push_back(Text(
      "calibration.model", K::kChoice, [](auto& c) -> auto& { return c.calibration.model; },
      WithNone(KinematicModelNames()), "kinematic error model (none = nominal kinematics)"));
  t.push_back(Text(
      "calibration.robot", K::kChoice, [](auto& c) -> auto& { return c.calibration.robot; },
      RobotPresetNames(), "robot preset giving the nominal geometry"));
  t.push_back(Text(
      "calibration.loss", K::kString, [](auto& c) -> auto& { return c.calibration.loss; }, {},
      "robust loss of the calibration; S = residual scale [mm]"));
  t.back().allowed = "none, huber:S, cauchy:S, soft_l1:S";
  t.back().check = CheckLoss;

  t.push_back(Section("residuals", "where the learners' target residuals come from"));
  t.push_back(Text(
      "residuals.source", K::kChoice, [](auto& c) -> auto& { return c.residual_source; },
      {"calibration", "columns"},
      "calibration = p_meas - calibrated FK (leak-free); columns = the data's "
      "residual_* columns (paper mode, fitted on all poses)"));

  t.push_back(Section("diffusion",
                      "information-diffusion data enhancement (ID-DE) of each "
                      "training part"));
  t.push_back(Bool(
      "diffusion.enabled", [](auto& c) -> auto& { return c.diffusion.enabled; },
      "add ID-DE virtual samples before training the learner"));
  t.push_back(Text(
      "diffusion.membership", K::kChoice, [](auto& c) -> auto& { return c.diffusion.membership; },
      MembershipFunctionNames(), "membership function"));
  t.push_back(Text(
      "diffusion.skew", K::kChoice, [](auto& c) -> auto& { return c.diffusion.skew; },
      SkewRuleNames(), "how a shift is split between the lower and upper virtual sample"));
  t.push_back(MembershipValuesKey());
  t.push_back(Int(
      "diffusion.samples", [](auto& c) -> auto& { return c.diffusion.samples; }, -1, 1000000,
      "virtual samples to keep (-1 = all 2 m g candidates)"));
  t.push_back(Bool(
      "diffusion.weights", [](auto& c) -> auto& { return c.diffusion.weights; },
      "weight virtual samples by their membership value"));
  t.push_back(Bool(
      "diffusion.printed_eq7", [](auto& c) -> auto& { return c.diffusion.printed_eq7; },
      "use the paper's printed Eq. 7 (no factor 2) instead of Eq. 3"));
  t.push_back(Double(
      "diffusion.plateau_fraction", [](auto& c) -> auto& { return c.diffusion.plateau_fraction; },
      0, false, 1, true, "trapezoidal membership: plateau as a fraction of the half-width"));

  t.push_back(LearnersKey());
  t.push_back(EntryKey("learners[].name", K::kChoice, "(required)",
                       "learner name; see the learner parameters below"));
  t.back().choices = RegressorNames();

  t.push_back(Section("tuning",
                      "hyper-parameter tuning by inner cross-validation on each "
                      "training part"));
  t.push_back(Text(
      "tuning.method", K::kChoice, [](auto& c) -> auto& { return c.tuning.method; },
      {"none", "grid", "nlopt"}, "tuning method"));
  t.push_back(Bool(
      "tuning.per_axis", [](auto& c) -> auto& { return c.tuning.per_axis; },
      "grid only: each residual axis picks its own learner setting (learner keys "
      "only)"));
  t.push_back(Int(
      "tuning.inner_folds", [](auto& c) -> auto& { return c.tuning.inner_folds; }, 2, 50,
      "folds of the inner cross-validation"));
  t.push_back(TunedLearnersKey());
  t.push_back(GridKey());
  t.push_back(SpaceKey());
  t.push_back(EntryKey("tuning.space[].key", K::kString, "(required)",
                       "tuned key: learner.<parameter> or diffusion.mu|samples|membership|skew"));
  t.push_back(EntryKey("tuning.space[].kind", K::kChoice, "continuous", "dimension kind"));
  t.back().choices = {"continuous", "integer", "choice"};
  t.push_back(
      EntryKey("tuning.space[].lower", K::kDouble, "0.0", "continuous, integer: lower bound"));
  t.push_back(EntryKey("tuning.space[].upper", K::kDouble, "1.0",
                       "continuous, integer: upper bound (>= lower)"));
  t.push_back(
      EntryKey("tuning.space[].log", K::kBool, "false", "search log(value) uniformly (lower > 0)"));
  t.push_back(EntryKey("tuning.space[].choices", K::kNameList, "[]", "choice: the values"));
  t.push_back(Text(
      "tuning.algorithm", K::kString, [](auto& c) -> auto& { return c.tuning.algorithm; }, {},
      "nlopt: derivative-free NLopt algorithm (GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, "
      "LN_BOBYQA, LN_SBPLX, ...)"));
  t.push_back(Int(
      "tuning.max_evaluations", [](auto& c) -> auto& { return c.tuning.max_evaluations; }, 1,
      1000000, "nlopt: objective evaluations of the first stage"));
  t.push_back(Text(
      "tuning.local_algorithm", K::kString,
      [](auto& c) -> auto& { return c.tuning.local_algorithm; }, {},
      "nlopt: local LN_* algorithm polishing the best point (null = none)",
      /*nullable=*/true));
  t.push_back(Int(
      "tuning.local_evaluations", [](auto& c) -> auto& { return c.tuning.local_evaluations; }, 0,
      1000000, "nlopt: evaluations of the local polish (>= 1 with a local algorithm)"));

  t.push_back(Section("ablation",
                      "a grid of config overrides, each combination run for one "
                      "learner"));
  t.push_back(Text(
      "ablation.learner", K::kChoice, [](auto& c) -> auto& { return c.ablation.learner; },
      RegressorNames(), "learner of the ablation runs"));
  t.push_back(AblationAxesKey());

  t.push_back(Section("outputs", "optional outputs"));
  t.push_back(Bool(
      "outputs.leaky_ablation", [](auto& c) -> auto& { return c.outputs.leaky_ablation; },
      "also run the leaky ablation (ID-DE before the split), labelled as such"));
  t.push_back(Bool(
      "outputs.figures", [](auto& c) -> auto& { return c.outputs.figures; },
      "write PNG figures (gnuplot)"));
  return t;
}

}  // namespace

ConfigKey DeclareKey(std::string path, KeyKind kind, std::string description) {
  ConfigKey key;
  key.path = std::move(path);
  key.kind = kind;
  key.description = std::move(description);
  return key;
}

const std::vector<ConfigKey>& ConfigKeys() {
  static const std::vector<ConfigKey> table = BuildTable();
  return table;
}

const ConfigKey* FindConfigKey(const std::string& path) {
  for (const ConfigKey& key : ConfigKeys()) {
    if (key.path == path) return &key;
  }
  return nullptr;
}

std::vector<const ConfigKey*> ChildKeys(const std::string& parent) {
  std::vector<const ConfigKey*> children;
  for (const ConfigKey& key : ConfigKeys()) {
    if (ParentPath(key.path) == parent && key.kind != KeyKind::kAxes) children.push_back(&key);
  }
  return children;
}

std::string ParentPath(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

std::string LeafName(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

std::string KindName(KeyKind kind) {
  switch (kind) {
    case KeyKind::kSection:
      return "section";
    case KeyKind::kBool:
      return "bool";
    case KeyKind::kInt:
      return "integer";
    case KeyKind::kDouble:
      return "number";
    case KeyKind::kString:
      return "string";
    case KeyKind::kPath:
      return "path";
    case KeyKind::kChoice:
      return "choice";
    case KeyKind::kNumberList:
      return "list of numbers";
    case KeyKind::kNameList:
      return "list of names";
    case KeyKind::kLearnerList:
      return "list of learners";
    case KeyKind::kGrid:
      return "map of lists";
    case KeyKind::kSpaceList:
      return "list of dimensions";
    case KeyKind::kAxes:
      return "list of values";
  }
  return "value";
}

std::string BoundsText(const ConfigKey& key) {
  const bool has_lower = key.lower > -kInf, has_upper = key.upper < kInf;
  const auto number = [&](double v) {
    return key.kind == KeyKind::kInt ? std::to_string(static_cast<long long>(v))
                                     : ParamValueToString(ParamValue(v));
  };
  if (has_lower && has_upper) {
    return std::string(key.lower_open ? "(" : "[") + number(key.lower) + ", " + number(key.upper) +
           (key.upper_open ? ")" : "]");
  }
  if (has_lower) return (key.lower_open ? "> " : ">= ") + number(key.lower);
  if (has_upper) return (key.upper_open ? "< " : "<= ") + number(key.upper);
  return "";
}

std::string AllowedText(const ConfigKey& key) {
  std::string text;
  if (!key.choices.empty()) text = JoinNames(key.choices);
  const std::string bounds = BoundsText(key);
  if (!bounds.empty()) text += (text.empty() ? "" : "; ") + bounds;
  if (!key.allowed.empty()) text += (text.empty() ? "" : "; ") + key.allowed;
  return text;
}

}  // namespace internal
}  // namespace idcal
