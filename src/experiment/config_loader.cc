// Parsing an experiment configuration: YAML into a tree, --set overrides on the tree, the read
// through the declarations, and the checks that involve several keys.
#include "idcal/experiment/config_loader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "idcal/core/error.h"
#include "idcal/experiment/robot_loader.h"
#include "idcal/yaml/yaml_reader.h"
#include "study.h"

namespace idcal {
namespace {

const std::vector<DescribedField>& DeclaredFields() {
  static const std::vector<DescribedField> fields = [] {
    ExperimentConfig defaults;
    return DescribeFields(FieldsOf(&defaults));
  }();
  return fields;
}

bool IsOverridable(const std::string& path) { return path.find_first_of("[<") == std::string::npos; }

// The maps whose keys are free (tuning.grid, the ablation section): a path below one names a key
// of that map as a whole ("tuning.grid.learner.max_depth").
std::vector<std::string> FreeMaps() {
  std::vector<std::string> maps;
  for (const DescribedField& field : DeclaredFields()) {
    if (field.spec.kind != FieldKind::kValueLists) continue;
    const size_t marker = field.path.find(".<");
    maps.push_back(marker == std::string::npos ? field.path : field.path.substr(0, marker));
  }
  return maps;
}

// Keys a --set override or an ablation axis may name.
std::vector<std::string> OverridablePaths() {
  std::vector<std::string> paths;
  for (const DescribedField& field : DeclaredFields()) {
    if (IsOverridable(field.path)) paths.push_back(field.path);
  }
  for (const std::string& map : FreeMaps()) paths.push_back(map + ".<key>");
  return paths;
}

// The node path of a dotted key in the tree, or false when no declared key has that path.
bool ResolveSegments(const std::string& path, std::vector<std::string>* segments) {
  for (const DescribedField& field : DeclaredFields()) {
    if (field.path == path && IsOverridable(path)) {
      *segments = SplitKeyPath(path);
      return true;
    }
  }
  for (const std::string& map : FreeMaps()) {
    if (path.size() > map.size() + 1 && path.compare(0, map.size(), map) == 0 &&
        path[map.size()] == '.') {
      *segments = SplitKeyPath(map);
      segments->push_back(path.substr(map.size() + 1));
      return true;
    }
  }
  return false;
}

std::string OriginOf(const ConfigOverride& item) {
  return item.origin.empty() ? "--set " + item.path : item.origin;
}

void ApplyOverride(const ConfigOverride& item, const std::string& source, ConfigNode* root) {
  std::vector<std::string> segments;
  if (!ResolveSegments(item.path, &segments)) {
    throw InputError(source, 0, OriginOf(item),
                     "unknown key '" + item.path +
                         "' (valid: " + JoinNames(OverridablePaths()) + ")");
  }
  ConfigNode value;
  try {
    value = ParseYaml(item.value, OriginOf(item));
  } catch (const InputError& e) {
    throw InputError(source, 0, OriginOf(item), "YAML syntax error in the value: " + e.message());
  }
  value.SetOrigin(OriginOf(item), item.path);
  SetPath(root, segments, std::move(value));
}

ExperimentConfig Build(const ConfigNode& tree, const std::string& source, bool check_ablation);

// "" when the pipeline of every learner the tuning names (every learner when it names none; the
// default learner in a calibration-only config) accepts `key` = `value`, else why not. Checked
// whatever the method, so that a grid is never wrong unnoticed.
std::string CheckTunedValue(const ExperimentConfig& config, const std::string& key,
                            const ParamValue& value) {
  ParamMap setting;
  setting.Set(key, value);
  std::vector<int> learners;
  for (size_t l = 0; l < config.learners.size(); ++l) {
    const std::vector<std::string>& named = config.tuning.learners;
    bool tuned = named.empty();
    for (const std::string& n : named) tuned = tuned || n == config.learners[l].name;
    if (tuned) learners.push_back(static_cast<int>(l));
  }
  if (config.learners.empty()) learners.push_back(-1);
  for (int l : learners) {
    try {
      config.Pipeline(0, l).With(setting);
    } catch (const InputError& e) {
      return e.message();
    }
  }
  return "";
}

// The checks that involve several keys.
void CheckAcrossKeys(const ExperimentConfig& config) {
  if (config.split.kind == SplitKind::kHoldout && config.data.test.empty()) {
    config.Fail("split.kind", "'holdout' needs data.test (the table to test on)");
  }
  std::set<std::string> models;
  for (const std::string& model : config.models) {
    if (!models.insert(model).second) {
      config.Fail("calibration.model", "model '" + model + "' is listed twice");
    }
  }
  std::string configured;
  for (size_t i = 0; i < config.learners.size(); ++i) {
    const std::string& name = config.learners[i].Label();
    configured += (configured.empty() ? "" : ", ") + name;
    for (size_t j = 0; j < i; ++j) {
      if (config.learners[j].Label() != name) continue;
      const auto first = config.locations.find("learners[" + std::to_string(j) + "]");
      config.Fail("learners[" + std::to_string(i) + "]",
                  "learner '" + name + "' is listed twice (first at line " +
                      std::to_string(first == config.locations.end() ? 0 : first->second.line) +
                      "): give each entry its own `label`");
    }
  }
  const TuningOptions& tuning = config.tuning;
  for (const std::string& name : tuning.learners) {
    bool found = false;
    for (const LearnerSpec& entry : config.learners) {
      found = found || entry.name == name || entry.Label() == name;
    }
    if (!found) {
      config.Fail("tuning.learners", "learner '" + name +
                                         "' is not among the configured learners (" + configured +
                                         ")");
    }
  }
  if (tuning.method != TuningMethod::kNone && config.learners.empty()) {
    config.Fail("tuning.method", "tuning needs at least one learner");
  }
  std::string error;
  if (!tuning.nlopt.IsValid(&error)) config.Fail("tuning.local_evaluations", error);
  if (tuning.per_axis && tuning.method == TuningMethod::kNlopt) {
    config.Fail("tuning.per_axis", "per-axis tuning needs method 'grid'");
  }
  if (tuning.method == TuningMethod::kGrid && tuning.grid.empty()) {
    config.Fail("tuning.method", "method 'grid' needs a non-empty tuning.grid");
  }
  for (const auto& axis : tuning.grid) {
    const std::string field = "tuning.grid." + axis.first;
    if (tuning.per_axis && axis.first.rfind("learner.", 0) != 0) {
      config.Fail(field, "per-axis tuning takes learner keys only");
    }
    for (const ConfigNode& node : axis.second) {
      ParamValue value;
      std::string message;
      if (!node.ToParam(&value, &message)) FailAt(config.source, node, field, message);
      message = CheckTunedValue(config, axis.first, value);
      if (!message.empty()) {
        config.Fail(field, "value " + ParamValueToString(value) + ": " + message);
      }
    }
  }
  if (tuning.method == TuningMethod::kNlopt && tuning.space.empty()) {
    config.Fail("tuning.method", "method 'nlopt' needs a non-empty tuning.space");
  }
  std::set<std::string> dimensions;
  for (size_t i = 0; i < tuning.space.size(); ++i) {
    const SearchDimension& d = tuning.space[i];
    const std::string field = "tuning.space[" + std::to_string(i) + "]";
    if (!dimensions.insert(d.name).second) config.Fail(field, "key '" + d.name + "' given twice");
    std::vector<ParamValue> values;
    if (d.kind == SearchDimension::Kind::kChoice) {
      for (const std::string& choice : d.choices) values.push_back(ChoiceValue(choice));
    } else if (d.kind == SearchDimension::Kind::kInteger) {
      values = {static_cast<long long>(std::llround(d.lower)),
                static_cast<long long>(std::llround(d.upper))};
    } else {
      values = {d.lower, d.upper};
    }
    for (const ParamValue& value : values) {
      const std::string message = CheckTunedValue(config, d.name, value);
      if (!message.empty()) {
        config.Fail(field, d.name + " = " + ParamValueToString(value) + ": " + message);
      }
    }
  }
}

// Every ablation value, applied as an override to the config without its ablation section, must
// give a valid config; the grid must stay within kMaxAblationCells.
ExperimentConfig Build(const ConfigNode& tree, const std::string& source, bool check_ablation) {
  ExperimentConfig config;
  config.source = source;
  TreeReadOptions options;
  options.file = source;
  options.locations = &config.locations;
  ReadTree(tree, FieldsOf(&config), options);
  config.calibration.model = config.models.front();
  // The robot description, once: robot files are read here (a problem inside one is reported in
  // that file; a missing one or an unknown preset at calibration.robot).
  try {
    config.calibration.resolved_robot = std::make_shared<const RobotGeometry>(LoadRobot(
        config.calibration.robot, config.calibration.base_link, config.calibration.tip_link));
  } catch (const InputError& e) {
    if (e.line() > 0 || !e.field().empty()) throw;
    config.Fail("calibration.robot", e.what());
  }
  config.split.seed = config.seed;
  config.tree = tree;
  CheckAcrossKeys(config);
  internal::ValidateStudies(config, check_ablation);
  return config;
}

ExperimentConfig BuildFromTree(ConfigNode root, const std::string& source,
                               const std::vector<ConfigOverride>& overrides) {
  if (root.IsNull()) root = ConfigNode::Map(1);
  if (!root.IsMap()) {
    throw InputError(source, root.line, "", "expected a map of configuration keys at the top level");
  }
  for (const ConfigOverride& item : overrides) ApplyOverride(item, source, &root);
  return Build(root, source, /*check_ablation=*/true);
}

}  // namespace

ExperimentConfig ParseExperimentConfig(const std::string& yaml_text, const std::string& source_name,
                                       const std::vector<ConfigOverride>& overrides) {
  return BuildFromTree(ParseYaml(yaml_text, source_name), source_name, overrides);
}

ExperimentConfig LoadExperimentConfig(const std::string& path,
                                      const std::vector<ConfigOverride>& overrides) {
  ConfigNode root = ReadYamlFile(path);
  if (root.IsNull()) throw InputError(path, 0, "", "the config file is empty");
  return BuildFromTree(std::move(root), path, overrides);
}

std::vector<AblationCell> AblationCells(const ExperimentConfig& config) {
  std::vector<std::vector<std::pair<std::string, const ConfigNode*>>> combos = {{}};
  for (const auto& axis : config.ablation.axes) {
    std::vector<std::vector<std::pair<std::string, const ConfigNode*>>> next;
    for (const auto& combo : combos) {
      for (const ConfigNode& value : axis.second) {
        auto c = combo;
        c.emplace_back(axis.first, &value);
        next.push_back(std::move(c));
      }
    }
    combos = std::move(next);
  }
  if (config.ablation.axes.empty()) return {};
  ConfigNode base = config.tree;
  base.Remove("ablation");
  std::vector<AblationCell> cells;
  for (const auto& combo : combos) {
    AblationCell cell;
    ConfigNode tree = base;
    for (const auto& [path, value] : combo) {
      cell.settings.push_back({path, ToFlowYamlText(*value), ""});
      ConfigNode item = *value;
      item.SetOrigin("ablation." + path, path);
      SetPath(&tree, SplitKeyPath(path), std::move(item));
    }
    cell.config = Build(tree, config.source, /*check_ablation=*/false);
    cells.push_back(std::move(cell));
  }
  return cells;
}

bool IsOverridableKey(const std::string& path) {
  std::vector<std::string> segments;
  return ResolveSegments(path, &segments);
}

ExperimentConfig WithKey(const ExperimentConfig& config, const std::string& path,
                         const ConfigNode& value, const std::string& origin) {
  ConfigNode tree = config.tree;
  tree.Remove("ablation");
  ConfigNode item = value;
  item.SetOrigin(origin, path);
  SetPath(&tree, SplitKeyPath(path), std::move(item));
  return Build(tree, config.source, /*check_ablation=*/false);
}

ConfigOverride ParseSetArgument(const std::string& argument) {
  const size_t eq = argument.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set '" + argument + "': expected key=value (e.g. diffusion.mu=[0.98])");
  }
  return {argument.substr(0, eq), argument.substr(eq + 1), ""};
}

std::vector<std::string> ConfigKeyPaths() {
  std::vector<std::string> paths;
  for (const DescribedField& field : DeclaredFields()) paths.push_back(field.path);
  return paths;
}

}  // namespace idcal
