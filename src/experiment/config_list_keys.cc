// The declarations of the list- and map-valued keys (diffusion.mu, learners, tuning.learners,
// tuning.grid, tuning.space, the ablation axes), whose readers check each entry.
#include <cmath>

#include "config_schema.h"
#include "idcal/core/error.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {
namespace internal {

// diffusion.mu: one number or a list of numbers, each in (0, 1).
ConfigKey MembershipValuesKey() {
  ConfigKey key =
      DeclareKey("diffusion.mu", KeyKind::kNumberList,
                 "membership values mu_1..mu_g of the virtual samples (one number = [mu])");
  key.lower = 0;
  key.upper = 1;
  key.lower_open = key.upper_open = true;
  key.read = [](const Located& v, const ConfigKey& k, ParseContext* ctx, ExperimentConfig* c) {
    std::vector<Located> items = v.node.IsSequence() ? ListItems(v, *ctx) : std::vector<Located>{v};
    if (items.empty()) ctx->Fail(v.field, v.line, "needs at least one membership value");
    c->diffusion.mu.clear();
    for (const Located& item : items) c->diffusion.mu.push_back(ReadDouble(item, k, *ctx));
  };
  key.write = [](const ExperimentConfig& c, YAML::Emitter* out) {
    *out << YAML::Flow << YAML::BeginSeq;
    for (double mu : c.diffusion.mu) *out << DoubleLiteral(mu);
    *out << YAML::EndSeq;
  };
  return key;
}

// learners: a list of {name, parameters...}, each checked by CreateRegressor.
ConfigKey LearnersKey() {
  ConfigKey key =
      DeclareKey("learners", KeyKind::kLearnerList,
                 "the residual learners to evaluate, each {name: NAME, parameter: value, "
                 "...}; every key besides `name` is a parameter of that learner");
  key.read = [](const Located& v, const ConfigKey&, ParseContext* ctx, ExperimentConfig* c) {
    const std::vector<Located> items = ListItems(v, *ctx);
    if (items.empty()) ctx->Fail(v.field, v.line, "needs at least one learner");
    const ConfigKey& name_key = *FindConfigKey("learners[].name");
    c->learners.clear();
    for (const Located& item : items) {
      if (!item.node.IsMap()) {
        ctx->Fail(item.field, item.line, "expected a map {name: ..., parameter: value, ...}");
      }
      LearnerEntry entry;
      entry.line = item.line;
      bool has_name = false;
      for (const Located& field : MapEntries(item, *ctx)) {
        if (field.key == "name") {
          entry.name = ReadString(field, name_key, *ctx);
          has_name = true;
          continue;
        }
        ParamValue value;
        std::string error;
        if (!ScalarToParamValue(field.node, &value, &error))
          ctx->Fail(field.field, field.line, error);
        entry.params.Set(field.key, value);
      }
      if (!has_name) ctx->Fail(item.field, item.line, "missing required key 'name'");
      for (const LearnerEntry& other : c->learners) {
        if (other.name == entry.name) {
          ctx->Fail(item.field, item.line,
                    "learner '" + entry.name + "' is listed twice (first at line " +
                        std::to_string(other.line) + ")");
        }
      }
      try {
        CreateRegressor(entry.name, entry.params);
      } catch (const InputError& e) {
        ctx->Fail(item.field, item.line, e.message());
      }
      c->learners.push_back(std::move(entry));
    }
  };
  key.write = [](const ExperimentConfig& c, YAML::Emitter* out) {
    *out << YAML::Flow << YAML::BeginSeq;
    for (const LearnerEntry& entry : c.learners) {
      *out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value;
      EmitString(entry.name, out);
      for (const auto& param : entry.params.values()) {
        *out << YAML::Key;
        EmitString(param.first, out);
        *out << YAML::Value;
        EmitParamValue(param.second, out);
      }
      *out << YAML::EndMap;
    }
    *out << YAML::EndSeq;
  };
  return key;
}

// tuning.learners: names of configured learners.
ConfigKey TunedLearnersKey() {
  ConfigKey key = DeclareKey("tuning.learners", KeyKind::kNameList,
                             "learners to tune (empty = every configured learner)");
  key.choices = RegressorNames();
  key.read = [](const Located& v, const ConfigKey& k, ParseContext* ctx, ExperimentConfig* c) {
    c->tuning.learners.clear();
    const std::vector<Located> items =
        v.node.IsSequence() ? ListItems(v, *ctx) : std::vector<Located>{v};
    for (const Located& item : items) {
      ConfigKey choice = k;
      choice.kind = KeyKind::kChoice;
      const std::string name = ReadString(item, choice, *ctx);
      for (const std::string& other : c->tuning.learners) {
        if (other == name) ctx->Fail(item.field, item.line, "learner '" + name + "' given twice");
      }
      c->tuning.learners.push_back(name);
    }
  };
  key.write = [](const ExperimentConfig& c, YAML::Emitter* out) {
    *out << YAML::Flow << YAML::BeginSeq;
    for (const std::string& name : c.tuning.learners) EmitString(name, out);
    *out << YAML::EndSeq;
  };
  return key;
}

// tuning.grid: tuned key -> list of values.
ConfigKey GridKey() {
  ConfigKey key = DeclareKey("tuning.grid", KeyKind::kGrid,
                             "grid search: {tuned key: [values]}; keys are learner.<parameter> or "
                             "diffusion.mu|samples|membership|skew|enabled; every combination is "
                             "scored");
  key.read = [](const Located& v, const ConfigKey&, ParseContext* ctx, ExperimentConfig* c) {
    c->tuning.grid.clear();
    for (const Located& axis : MapEntries(v, *ctx)) {
      const std::string error = CheckTunedKeyName(axis.key);
      if (!error.empty()) ctx->Fail(axis.field, axis.line, error);
      ctx->NoteLine(axis.field, axis.line);
      const std::vector<Located> items = ListItems(axis, *ctx);
      if (items.empty()) ctx->Fail(axis.field, axis.line, "needs at least one value");
      std::vector<ParamValue> values;
      for (const Located& item : items) {
        ParamValue value;
        std::string message;
        if (!ScalarToParamValue(item.node, &value, &message)) {
          ctx->Fail(item.field, item.line, message);
        }
        values.push_back(value);
      }
      c->tuning.grid.emplace_back(axis.key, std::move(values));
    }
  };
  key.write = [](const ExperimentConfig& c, YAML::Emitter* out) {
    *out << YAML::Flow << YAML::BeginMap;
    for (const auto& axis : c.tuning.grid) {
      *out << YAML::Key << axis.first << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const ParamValue& value : axis.second) EmitParamValue(value, out);
      *out << YAML::EndSeq;
    }
    *out << YAML::EndMap;
  };
  return key;
}

// tuning.space: a list of search dimensions, keys declared as tuning.space[].*.
ConfigKey SpaceKey() {
  ConfigKey key = DeclareKey("tuning.space", KeyKind::kSpaceList,
                             "NLopt search space: a list of dimensions (keys below)");
  key.read = [](const Located& v, const ConfigKey&, ParseContext* ctx, ExperimentConfig* c) {
    c->tuning.space.clear();
    for (const Located& item : ListItems(v, *ctx)) {
      if (!item.node.IsMap()) ctx->Fail(item.field, item.line, "expected a map {key: ..., ...}");
      ctx->NoteLine(item.field, item.line);
      const std::vector<Located> fields = MapEntries(item, *ctx);
      CheckKnownKeys(fields, "tuning.space[]", *ctx);
      SpaceEntry entry;
      bool has_key = false;
      for (const Located& field : fields) {
        const ConfigKey& spec = *FindConfigKey("tuning.space[]." + field.key);
        if (field.key == "key") {
          entry.key = ReadString(field, spec, *ctx);
          has_key = true;
          const std::string error = CheckTunedKeyName(entry.key);
          if (!error.empty()) ctx->Fail(field.field, field.line, error);
        } else if (field.key == "kind") {
          entry.kind = ReadString(field, spec, *ctx);
        } else if (field.key == "lower" || field.key == "upper") {
          (field.key == "lower" ? entry.lower : entry.upper) = ReadDouble(field, spec, *ctx);
        } else if (field.key == "log") {
          entry.log = ReadBool(field, *ctx);
        } else {
          entry.choices = ReadStringList(field, *ctx);
        }
      }
      if (!has_key) ctx->Fail(item.field, item.line, "missing required key 'key'");
      if (entry.kind == "choice" && entry.choices.empty()) {
        ctx->Fail(item.field, item.line, "a choice dimension needs `choices`");
      }
      if (entry.kind != "choice" && !(std::isfinite(entry.lower) && std::isfinite(entry.upper) &&
                                      entry.lower <= entry.upper)) {
        ctx->Fail(item.field, item.line, "needs finite bounds with lower <= upper");
      }
      if (entry.kind != "choice" && entry.log && !(entry.lower > 0)) {
        ctx->Fail(item.field, item.line, "a log scale needs lower > 0");
      }
      for (const SpaceEntry& other : c->tuning.space) {
        if (other.key == entry.key) ctx->Fail(item.field, item.line, "key given twice");
      }
      c->tuning.space.push_back(std::move(entry));
    }
  };
  key.write = [](const ExperimentConfig& c, YAML::Emitter* out) {
    *out << YAML::Flow << YAML::BeginSeq;
    for (const SpaceEntry& entry : c.tuning.space) {
      *out << YAML::Flow << YAML::BeginMap << YAML::Key << "key" << YAML::Value;
      EmitString(entry.key, out);
      *out << YAML::Key << "kind" << YAML::Value << entry.kind;
      *out << YAML::Key << "lower" << YAML::Value << DoubleLiteral(entry.lower);
      *out << YAML::Key << "upper" << YAML::Value << DoubleLiteral(entry.upper);
      *out << YAML::Key << "log" << YAML::Value << (entry.log ? "true" : "false");
      *out << YAML::Key << "choices" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const std::string& choice : entry.choices) EmitString(choice, out);
      *out << YAML::EndSeq << YAML::EndMap;
    }
    *out << YAML::EndSeq;
  };
  return key;
}

// ablation.<path>: one axis per config path. The values are kept as YAML text; the loader checks
// that each one, applied as an override, gives a valid config.
ConfigKey AblationAxesKey() {
  ConfigKey key =
      DeclareKey("ablation.<path>", KeyKind::kAxes,
                 "an ablation axis: a config key (e.g. diffusion.mu) -> list of values; "
                 "every combination of the axes is run");
  key.default_text = "(none)";
  key.read = [](const Located& v, const ConfigKey&, ParseContext* ctx, ExperimentConfig* c) {
    // Any key a --set override may name (no list-entry key), outside the ablation section.
    const ConfigKey* target = FindConfigKey(v.key);
    if (target == nullptr || target->path.find_first_of("[<") != std::string::npos ||
        v.key == "ablation" || v.key.rfind("ablation.", 0) == 0) {
      ctx->Fail(v.field, v.line,
                "unknown ablation axis '" + v.key +
                    "' (an axis is a config key such as "
                    "diffusion.mu, diffusion.samples, learners)");
    }
    const std::vector<Located> items = ListItems(v, *ctx);
    if (items.empty()) ctx->Fail(v.field, v.line, "needs at least one value");
    std::vector<std::string> values;
    for (const Located& item : items) values.push_back(NodeToFlowText(item.node));
    c->ablation.axes.emplace_back(v.key, std::move(values));
  };
  key.write = [](const ExperimentConfig& c, YAML::Emitter* out) {
    for (const auto& axis : c.ablation.axes) {
      *out << YAML::Key << axis.first << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const std::string& text : axis.second) EmitNode(YAML::Load(text), out);
      *out << YAML::EndSeq;
    }
  };
  return key;
}

}  // namespace internal
}  // namespace idcal
