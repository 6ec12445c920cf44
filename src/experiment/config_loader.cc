// Parsing a YAML experiment configuration: --set overrides on the tree, the walk over the declared
// keys (config_schema.cc), and the checks that involve several keys.
#include "idcal/experiment/config_loader.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "config_schema.h"
#include "idcal/core/error.h"
#include "idcal/regression/regressor_factory.h"
#include "idcal/tuning/nlopt_tuner.h"

namespace idcal {
namespace {

using internal::ConfigKey;
using internal::ConfigKeys;
using internal::FindConfigKey;
using internal::KeyKind;
using internal::Located;
using internal::ParseContext;

std::vector<std::string> SplitDots(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream stream(path);
  std::string part;
  while (std::getline(stream, part, '.')) parts.push_back(part);
  return parts;
}

bool IsOverridable(const ConfigKey& key) {
  return key.path.find_first_of("[<") == std::string::npos;
}

// Keys a --set override or an ablation axis may name.
std::vector<std::string> OverridablePaths() {
  std::vector<std::string> paths;
  for (const ConfigKey& key : ConfigKeys()) {
    if (IsOverridable(key)) paths.push_back(key.path);
  }
  paths.push_back("tuning.grid.<tuned key>");
  paths.push_back("ablation.<config key>");
  return paths;
}

// The node path of a dotted key in the tree: declared keys split at their dots; below the free
// maps tuning.grid and ablation the rest is one key ("tuning.grid.learner.max_depth").
bool ResolveKeyPath(const std::string& path, std::vector<std::string>* segments) {
  const ConfigKey* key = FindConfigKey(path);
  if (key != nullptr && IsOverridable(*key)) {
    *segments = SplitDots(path);
    return true;
  }
  for (const std::string free_map : {"tuning.grid", "ablation"}) {
    if (path.size() > free_map.size() + 1 && path.compare(0, free_map.size(), free_map) == 0 &&
        path[free_map.size()] == '.') {
      *segments = SplitDots(free_map);
      segments->push_back(path.substr(free_map.size() + 1));
      return true;
    }
  }
  return false;
}

// Sets root[s0][s1]...[sn] = value, replacing any non-map on the way by a map.
void SetNode(YAML::Node root, const std::vector<std::string>& segments, const YAML::Node& value) {
  YAML::Node current = root;
  for (size_t i = 0; i + 1 < segments.size(); ++i) {
    if (!current[segments[i]].IsMap()) current[segments[i]] = YAML::Node(YAML::NodeType::Map);
    YAML::Node child = current[segments[i]];
    current.reset(child);
  }
  current[segments.back()] = value;
}

void ApplyOverride(const ConfigOverride& item, const std::string& source, YAML::Node root) {
  std::vector<std::string> segments;
  if (!ResolveKeyPath(item.first, &segments)) {
    throw InputError(source, 0, "--set " + item.first,
                     "unknown key '" + item.first +
                         "' (valid: " + internal::JoinNames(OverridablePaths()) + ")");
  }
  YAML::Node value;
  try {
    value = YAML::Load(item.second);
  } catch (const YAML::Exception& e) {
    throw InputError(source, 0, "--set " + item.first, "YAML syntax error in the value: " + e.msg);
  }
  SetNode(root, segments, value);
}

// Reads the entries of `map` (the keys under `schema_path`) into `config`.
void ReadMap(const Located& map, const std::string& schema_path, ParseContext* ctx,
             ExperimentConfig* config) {
  for (const Located& entry : internal::MapEntries(map, *ctx)) {
    const std::string path = schema_path.empty() ? entry.key : schema_path + "." + entry.key;
    const ConfigKey* key = FindConfigKey(path);
    if (key == nullptr && schema_path == "ablation") key = FindConfigKey("ablation.<path>");
    if (key == nullptr || !(key->read || key->kind == KeyKind::kSection)) {
      std::vector<std::string> valid;
      for (const ConfigKey* child : internal::ChildKeys(schema_path)) {
        valid.push_back(internal::LeafName(child->path));
      }
      if (schema_path == "ablation") valid.push_back("<config key>");
      ctx->Fail(entry.field, entry.line,
                "unknown key '" + entry.key + "' (valid: " + internal::JoinNames(valid) + ")");
    }
    ctx->NoteLine(path, entry.line);
    if (key->kind == KeyKind::kSection) {
      ReadMap(entry, path, ctx, config);
    } else {
      key->read(entry, *key, ctx, config);
    }
  }
}

// "" when `value` fits the declared key (type, bounds, choices), else why not.
std::string CheckValueAgainstKey(const ConfigKey& key, const ParamValue& value) {
  const std::string text = ParamValueToString(value);
  double number = 0;
  if (const long long* i = std::get_if<long long>(&value)) number = static_cast<double>(*i);
  const double* real = std::get_if<double>(&value);
  if (real != nullptr) number = *real;
  const bool is_number = real != nullptr || std::holds_alternative<long long>(value);
  switch (key.kind) {
    case KeyKind::kBool:
      return std::holds_alternative<bool>(value) ? "" : "expected true or false, got " + text;
    case KeyKind::kChoice:
      for (const std::string& choice : key.choices) {
        if (const std::string* s = std::get_if<std::string>(&value); s != nullptr && *s == choice) {
          return "";
        }
      }
      return "unknown value " + text + " (valid: " + internal::JoinNames(key.choices) + ")";
    case KeyKind::kInt:
      if (!is_number || std::floor(number) != number) return "expected an integer, got " + text;
      break;
    default:
      if (!is_number) return "expected a number, got " + text;
  }
  const bool low_ok = key.lower_open ? number > key.lower : number >= key.lower;
  const bool high_ok = key.upper_open ? number < key.upper : number <= key.upper;
  if (!(low_ok && high_ok)) return "value " + text + " must be " + internal::BoundsText(key);
  return "";
}

// "" when the tuned `key` may take `value` in every tuned learner (or in the diffusion options).
std::string CheckTunedValue(const ExperimentConfig& config, const std::string& key,
                            const ParamValue& value) {
  if (key.rfind("learner.", 0) != 0) {
    return CheckValueAgainstKey(*FindConfigKey(key), value);
  }
  for (const LearnerEntry& entry : config.learners) {
    const std::vector<std::string>& tuned = config.tuning.learners;
    bool is_tuned = tuned.empty();
    for (const std::string& name : tuned) is_tuned = is_tuned || name == entry.name;
    if (!is_tuned) continue;
    ParamMap params = entry.params;
    params.Set(key.substr(8), value);
    try {
      CreateRegressor(entry.name, params);
    } catch (const InputError& e) {
      return e.message();
    }
  }
  return "";
}

// The checks that involve several keys.
void CheckAcrossKeys(const ExperimentConfig& config, const ParseContext& ctx) {
  const auto fail = [&ctx](const std::string& field, const std::string& message) {
    ctx.Fail(field, ctx.Line(field), message);
  };
  if (config.split.kind == "holdout" && config.data.test.empty()) {
    fail("split.kind", "'holdout' needs data.test (the table to test on)");
  }
  std::string configured;
  for (const LearnerEntry& entry : config.learners)
    configured += (configured.empty() ? "" : ", ") + entry.name;
  for (const std::string& name : config.tuning.learners) {
    bool found = false;
    for (const LearnerEntry& entry : config.learners) found = found || entry.name == name;
    if (!found) {
      fail("tuning.learners",
           "learner '" + name + "' is not among the configured learners (" + configured + ")");
    }
  }
  const ExperimentConfig::Tuning& tuning = config.tuning;
  NloptTunerOptions nlopt;
  nlopt.algorithm = tuning.algorithm;
  nlopt.max_evaluations = tuning.max_evaluations;
  nlopt.local_algorithm = tuning.local_algorithm;
  nlopt.local_evaluations = tuning.local_evaluations;
  std::string error;
  if (!nlopt.IsValid(&error)) {
    std::string field = "tuning.algorithm";
    for (const char* name :
         {"tuning.local_algorithm", "tuning.max_evaluations", "tuning.local_evaluations"}) {
      if (error.rfind(name, 0) == 0) field = name;
    }
    fail(field, error);
  }
  if (tuning.per_axis && tuning.method == "nlopt") {
    fail("tuning.per_axis", "per-axis tuning needs method 'grid'");
  }
  if (tuning.method == "grid") {
    if (tuning.grid.empty()) fail("tuning.method", "method 'grid' needs a non-empty tuning.grid");
    for (const auto& axis : tuning.grid) {
      const std::string field = "tuning.grid." + axis.first;
      if (tuning.per_axis && axis.first.rfind("learner.", 0) != 0) {
        fail(field, "per-axis tuning takes learner keys only");
      }
      for (const ParamValue& value : axis.second) {
        const std::string message = CheckTunedValue(config, axis.first, value);
        if (!message.empty()) fail(field, "value " + ParamValueToString(value) + ": " + message);
      }
    }
  }
  if (tuning.method == "nlopt") {
    if (tuning.space.empty())
      fail("tuning.method", "method 'nlopt' needs a non-empty tuning.space");
    for (size_t i = 0; i < tuning.space.size(); ++i) {
      const SpaceEntry& entry = tuning.space[i];
      std::vector<ParamValue> values;
      if (entry.kind == "choice") {
        values.assign(entry.choices.begin(), entry.choices.end());
      } else if (entry.kind == "integer") {
        values = {static_cast<long long>(std::llround(entry.lower)),
                  static_cast<long long>(std::llround(entry.upper))};
      } else {
        values = {entry.lower, entry.upper};
      }
      for (const ParamValue& value : values) {
        const std::string message = CheckTunedValue(config, entry.key, value);
        if (!message.empty()) {
          fail("tuning.space[" + std::to_string(i) + "]",
               entry.key + " = " + ParamValueToString(value) + ": " + message);
        }
      }
    }
  }
}

ExperimentConfig BuildConfig(const YAML::Node& root, ParseContext* ctx, bool check_ablation);

// Every ablation value, applied as an override to the config without its ablation section, must
// give a valid config.
void CheckAblation(const YAML::Node& root, const ExperimentConfig& config,
                   const ParseContext& ctx) {
  for (const auto& axis : config.ablation.axes) {
    std::vector<std::string> segments;
    ResolveKeyPath(axis.first, &segments);
    const std::string field = "ablation." + axis.first;
    for (const std::string& text : axis.second) {
      YAML::Node copy = YAML::Clone(root);
      copy.remove("ablation");
      SetNode(copy, segments, YAML::Load(text));
      std::vector<std::string> paths = ctx.override_paths();
      paths.push_back(axis.first);
      ParseContext inner(ctx.source(), paths);
      try {
        BuildConfig(copy, &inner, /*check_ablation=*/false);
      } catch (const InputError& e) {
        std::string where = e.field();
        if (where.rfind("--set ", 0) == 0) where = where.substr(6);
        ctx.Fail(field, ctx.Line(field),
                 "value " + text + ": " + (where == axis.first ? "" : where + ": ") + e.message());
      }
    }
  }
}

ExperimentConfig BuildConfig(const YAML::Node& root, ParseContext* ctx, bool check_ablation) {
  ExperimentConfig config;
  config.source = ctx->source();
  ReadMap(Located{"", "", root, internal::NodeLine(root)}, "", ctx, &config);
  if (config.learners.empty()) config.learners.push_back(LearnerEntry{"gbdt", {}, 0});
  config.split.seed = config.seed;
  CheckAcrossKeys(config, *ctx);
  if (check_ablation) CheckAblation(root, config, *ctx);
  return config;
}

}  // namespace

ExperimentConfig ParseExperimentConfig(const std::string& yaml_text, const std::string& source_name,
                                       const std::vector<ConfigOverride>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source_name, e.mark.line < 0 ? 0 : e.mark.line + 1, "",
                     "YAML syntax error: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    throw InputError(source_name, internal::NodeLine(root), "",
                     "expected a map of configuration keys at the top level");
  }
  std::vector<std::string> override_paths;
  for (const ConfigOverride& item : overrides) {
    ApplyOverride(item, source_name, root);
    override_paths.push_back(item.first);
  }
  ParseContext ctx(source_name, override_paths);
  try {
    return BuildConfig(root, &ctx, /*check_ablation=*/true);
  } catch (const YAML::Exception& e) {
    throw InputError(source_name, e.mark.line < 0 ? 0 : e.mark.line + 1, "", e.msg);
  }
}

ExperimentConfig LoadExperimentConfig(const std::string& path,
                                      const std::vector<ConfigOverride>& overrides) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path, 0, "", "cannot open the config file");
  std::stringstream text;
  text << file.rdbuf();
  if (file.bad()) throw InputError(path, 0, "", "cannot read the config file");
  return ParseExperimentConfig(text.str(), path, overrides);
}

std::vector<std::string> ConfigKeyPaths() {
  std::vector<std::string> paths;
  for (const ConfigKey& key : ConfigKeys()) paths.push_back(key.path);
  return paths;
}

}  // namespace idcal
