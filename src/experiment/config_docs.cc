// Rendering the key declarations: the plain-text and Markdown key references, and the resolved
// configuration as YAML.
#include <algorithm>
#include <sstream>

#include "config_schema.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {
namespace {

using internal::ConfigKey;
using internal::ConfigKeys;
using internal::KeyKind;

// One row of a key table.
struct Row {
  std::string key, type, default_value, allowed, description;
};

// The configuration every default is taken from: the structs' defaults, as the parser fills them.
const ExperimentConfig& DefaultConfig() {
  static const ExperimentConfig config = ParseExperimentConfig("", "<defaults>");
  return config;
}

std::string DefaultText(const ConfigKey& key) {
  if (key.kind == KeyKind::kSection) return "";
  if (!key.write || key.kind == KeyKind::kAxes) return key.default_text;
  YAML::Emitter out;
  internal::ConfigureEmitter(&out);
  key.write(DefaultConfig(), &out);
  return out.c_str();
}

std::string TypeText(const ConfigKey& key) {
  std::string type = internal::KindName(key.kind);
  if (key.nullable) type += " or null";
  return type;
}

Row KeyRow(const ConfigKey& key) {
  return {key.path, TypeText(key), DefaultText(key), internal::AllowedText(key), key.description};
}

std::string SpecKindText(ParamSpec::Kind kind) {
  switch (kind) {
    case ParamSpec::Kind::kBool:
      return "bool";
    case ParamSpec::Kind::kInt:
      return "integer";
    case ParamSpec::Kind::kDouble:
      return "number";
    case ParamSpec::Kind::kString:
      return "choice";
  }
  return "value";
}

Row ParamRow(const ParamSpec& spec) {
  std::string allowed = internal::JoinNames(spec.choices);
  const auto number = [&spec](double v) {
    return spec.kind == ParamSpec::Kind::kInt ? std::to_string(static_cast<long long>(v))
                                              : ParamValueToString(ParamValue(v));
  };
  if (spec.kind == ParamSpec::Kind::kInt || spec.kind == ParamSpec::Kind::kDouble) {
    allowed = "[" + number(spec.lower) + ", " + number(spec.upper) + "]";
  }
  return {spec.name, SpecKindText(spec.kind), spec.default_value, allowed, spec.description};
}

// The first path segment when it names a section, else "" (the top level).
std::string SectionOf(const std::string& path) {
  const std::string head = path.substr(0, path.find_first_of(".["));
  const ConfigKey* key = internal::FindConfigKey(head);
  return key != nullptr && key->kind == KeyKind::kSection ? head : "";
}

// Splits `text` into pieces of at most `width` characters at spaces.
std::vector<std::string> Wrap(const std::string& text, size_t width) {
  std::vector<std::string> lines(1);
  std::istringstream words(text);
  std::string word;
  while (words >> word) {
    if (!lines.back().empty() && lines.back().size() + 1 + word.size() > width)
      lines.emplace_back();
    lines.back() += (lines.back().empty() ? "" : " ") + word;
  }
  return lines;
}

// Aligned columns; the allowed column wraps at `kAllowedWidth`.
std::string PlainTable(const std::vector<Row>& rows, const std::string& first_header) {
  constexpr size_t kAllowedWidth = 34;
  std::vector<Row> all = {{first_header, "TYPE", "DEFAULT", "ALLOWED", "DESCRIPTION"}};
  all.insert(all.end(), rows.begin(), rows.end());
  size_t w[4] = {0, 0, 0, 0};
  for (const Row& row : all) {
    w[0] = std::max(w[0], row.key.size());
    w[1] = std::max(w[1], row.type.size());
    w[2] = std::max(w[2], row.default_value.size());
    for (const std::string& line : Wrap(row.allowed, kAllowedWidth))
      w[3] = std::max(w[3], line.size());
  }
  const auto pad = [](const std::string& text, size_t width) {
    return text + std::string(width - std::min(width, text.size()) + 2, ' ');
  };
  std::string out;
  for (const Row& row : all) {
    const std::vector<std::string> allowed = Wrap(row.allowed, kAllowedWidth);
    for (size_t i = 0; i < allowed.size(); ++i) {
      std::string line =
          i == 0 ? pad(row.key, w[0]) + pad(row.type, w[1]) + pad(row.default_value, w[2])
                 : std::string(w[0] + w[1] + w[2] + 6, ' ');
      line += i == 0 ? pad(allowed[i], w[3]) + row.description : allowed[i];
      while (!line.empty() && line.back() == ' ') line.pop_back();
      out += line + "\n";
    }
  }
  return out;
}

// A table cell: as code (`text`, unless it is a remark in parentheses), or as text with the
// characters Markdown would take for markup (| < > *) escaped outside `code spans`.
std::string Cell(const std::string& text, bool code) {
  if (text.empty()) return "";
  std::string escaped;
  if (code && text[0] != '(') {
    for (char c : text) escaped += c == '|' ? std::string("\\|") : std::string(1, c);
    return "`" + escaped + "`";
  }
  bool in_code = false;
  for (char c : text) {
    if (c == '`') in_code = !in_code;
    if (c == '|') {
      escaped += "\\|";
    } else if (!in_code && c == '<') {
      escaped += "&lt;";
    } else if (!in_code && c == '>') {
      escaped += "&gt;";
    } else if (!in_code && c == '*') {
      escaped += "\\*";
    } else {
      escaped += c;
    }
  }
  return escaped;
}

std::string MarkdownTable(const std::vector<Row>& rows, const std::string& first_header) {
  std::string out = "| " + first_header + " | Type | Default | Allowed | Description |\n";
  out += "|---|---|---|---|---|\n";
  for (const Row& row : rows) {
    out += "| " + Cell(row.key, true) + " | " + Cell(row.type, false) + " | " +
           Cell(row.default_value, true) + " | " + Cell(row.allowed, false) + " | " +
           Cell(row.description, false) + " |\n";
  }
  return out;
}

// Writes the keys under `parent` of `config` into an open block map.
void EmitKeys(const std::string& parent, const ExperimentConfig& config, YAML::Emitter* out) {
  for (const ConfigKey* key : internal::ChildKeys(parent)) {
    *out << YAML::Key << internal::LeafName(key->path) << YAML::Value;
    if (key->kind == KeyKind::kSection) {
      *out << YAML::BeginMap;
      EmitKeys(key->path, config, out);
      if (const ConfigKey* axes = internal::FindConfigKey(key->path + ".<path>")) {
        axes->write(config, out);
      }
      *out << YAML::EndMap;
    } else {
      key->write(config, out);
    }
  }
}

}  // namespace

std::string DescribeConfigKeys() {
  std::vector<Row> rows;
  for (const ConfigKey& key : ConfigKeys()) rows.push_back(KeyRow(key));
  std::string out =
      "Experiment configuration keys (idcal run CONFIG.yaml; override one with --set KEY=VALUE).\n"
      "Every key is optional; learners[].name is required in each learner entry.\n\n";
  out += PlainTable(rows, "KEY");
  for (const std::string& name : RegressorNames()) {
    out += "\nlearner " + name + ": " + DescribeRegressorBriefly(name) + "\n";
    std::vector<Row> params;
    for (const ParamSpec& spec : DescribeRegressor(name)) params.push_back(ParamRow(spec));
    out += PlainTable(params, "PARAMETER");
  }
  return out;
}

std::string ConfigKeysMarkdown() {
  std::string out =
      "# Experiment configuration\n\n"
      "<!-- Generated by idcal::ConfigKeysMarkdown() from the key declarations in "
      "src/experiment/config_schema.cc; do not edit by hand. -->\n\n"
      "`idcal run CONFIG.yaml` reads one YAML file describing an experiment: the data, the split "
      "protocol, the geometric calibration, ID-DE, the residual learners, tuning and ablations. "
      "Every key is optional and takes the default shown below; `--set KEY=VALUE` replaces (or "
      "creates) one key before the file is checked, e.g. `--set data.test=other.csv` or "
      "`--set learners=\"[{name: svr}]\"`. Unknown keys, wrong types, values out of bounds and "
      "bad learner parameters are errors that name the file, line and key.\n";
  std::vector<std::string> sections = {""};
  for (const ConfigKey& key : ConfigKeys()) {
    if (key.kind == KeyKind::kSection) sections.push_back(key.path);
  }
  for (const std::string& section : sections) {
    out += section.empty() ? "\n## Top level\n\n" : "\n## `" + section + "`\n\n";
    if (!section.empty()) out += internal::FindConfigKey(section)->description + ".\n\n";
    std::vector<Row> rows;
    for (const ConfigKey& key : ConfigKeys()) {
      if (key.kind != KeyKind::kSection && SectionOf(key.path) == section) {
        rows.push_back(KeyRow(key));
      }
    }
    out += MarkdownTable(rows, "Key");
  }
  out +=
      "\n## Learners\n\nThe names a `learners` entry (and `tuning.learners`, "
      "`ablation.learner`) may use; every other key of an entry is one of the learner's "
      "parameters below, and tuning keys `learner.<parameter>` address them.\n";
  for (const std::string& name : RegressorNames()) {
    out += "\n### `" + name + "`\n\n" + DescribeRegressorBriefly(name) + ".\n\n";
    std::vector<Row> params;
    for (const ParamSpec& spec : DescribeRegressor(name)) params.push_back(ParamRow(spec));
    out += MarkdownTable(params, "Parameter");
  }
  return out;
}

std::string ResolvedConfigYaml(const ExperimentConfig& config) {
  YAML::Emitter out;
  internal::ConfigureEmitter(&out);
  if (!config.source.empty()) out << YAML::Comment("resolved configuration of " + config.source);
  out << YAML::BeginMap;
  EmitKeys("", config, &out);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace idcal
