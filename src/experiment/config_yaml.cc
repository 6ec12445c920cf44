// The yaml-cpp side of the configuration schema: locating values, reading typed scalars with
// their checks, and writing values back so that they read the same.
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "config_schema.h"
#include "idcal/core/error.h"

namespace idcal {
namespace internal {
namespace {

// "got 'abc'", "got a list", ... for type errors.
std::string Got(const YAML::Node& node) {
  if (node.IsSequence()) return "got a list";
  if (node.IsMap()) return "got a map";
  if (!node.IsDefined() || node.IsNull()) return "got null";
  return "got '" + node.Scalar() + "'";
}

bool IsDigits(const std::string& text, size_t begin, size_t end) {
  if (begin >= end) return false;
  for (size_t i = begin; i < end; ++i) {
    if (text[i] < '0' || text[i] > '9') return false;
  }
  return true;
}

bool IsIntText(const std::string& text) {
  const size_t begin = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
  return IsDigits(text, begin, text.size());
}

// [-+]? (.digits | digits (. digits?)?) ([eE] [-+]? digits)?  and the YAML spellings of inf / nan.
bool IsFloatText(const std::string& text) {
  static const std::set<std::string> kSpecial = {".inf",  ".Inf",  ".INF",  "+.inf",
                                                 "+.Inf", "+.INF", "-.inf", "-.Inf",
                                                 "-.INF", ".nan",  ".NaN",  ".NAN"};
  if (kSpecial.count(text) > 0) return true;
  size_t i = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
  const size_t mantissa_begin = i;
  size_t digits = 0;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i, ++digits;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i, ++digits;
  }
  if (digits == 0 || i == mantissa_begin) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
    const size_t exponent_begin = i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
    if (i == exponent_begin) return false;
  }
  return i == text.size();
}

double ParseFloatText(const std::string& text) {
  if (text.find("inf") != std::string::npos || text.find("Inf") != std::string::npos ||
      text.find("INF") != std::string::npos) {
    return text[0] == '-' ? -HUGE_VAL : HUGE_VAL;
  }
  if (text.find('.') == 0 && text.size() > 1 && std::isalpha(static_cast<unsigned char>(text[1]))) {
    return std::nan("");
  }
  return std::strtod(text.c_str(), nullptr);
}

// Fails unless `value` lies within the key's bounds.
void CheckBounds(double value, const Located& at, const ConfigKey& key, const ParseContext& ctx) {
  const bool low_ok = key.lower_open ? value > key.lower : value >= key.lower;
  const bool high_ok = key.upper_open ? value < key.upper : value <= key.upper;
  if (!(low_ok && high_ok)) {
    ctx.Fail(at.field, at.line,
             "value " + DoubleLiteral(value) + " is out of bounds: must be " + BoundsText(key));
  }
}

}  // namespace

void ParseContext::Fail(const std::string& field, int line, const std::string& message) const {
  const std::string* best = nullptr;
  for (const std::string& path : override_paths_) {
    const bool covers =
        field == path || (field.size() > path.size() && field.compare(0, path.size(), path) == 0 &&
                          (field[path.size()] == '.' || field[path.size()] == '['));
    if (covers && (best == nullptr || path.size() > best->size())) best = &path;
  }
  if (best != nullptr) {
    throw InputError(source_, 0, "--set " + *best,
                     field == *best ? message : field + ": " + message);
  }
  throw InputError(source_, line, field, message);
}

int ParseContext::Line(const std::string& path) const {
  const auto it = lines_.find(path);
  return it == lines_.end() ? 0 : it->second;
}

int NodeLine(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line < 0 ? 0 : mark.line + 1;
}

std::vector<Located> MapEntries(const Located& map, const ParseContext& ctx) {
  std::vector<Located> entries;
  if (!map.node.IsDefined() || map.node.IsNull()) return entries;
  if (!map.node.IsMap()) ctx.Fail(map.field, map.line, "expected a map, " + Got(map.node));
  std::set<std::string> seen;
  for (auto it = map.node.begin(); it != map.node.end(); ++it) {
    const int key_line = NodeLine(it->first);
    if (!it->first.IsScalar()) ctx.Fail(map.field, key_line, "a key must be a name");
    Located entry;
    entry.key = it->first.Scalar();
    entry.field = map.field.empty() ? entry.key : map.field + "." + entry.key;
    entry.node = it->second;
    const bool empty = !it->second.IsDefined() || (it->second.IsNull() && it->second.Tag().empty());
    entry.line = empty || NodeLine(it->second) == 0 ? key_line : NodeLine(it->second);
    if (!seen.insert(entry.key).second) ctx.Fail(entry.field, key_line, "key given twice");
    entries.push_back(std::move(entry));
  }
  return entries;
}

std::vector<Located> ListItems(const Located& list, const ParseContext& ctx) {
  if (!list.node.IsSequence())
    ctx.Fail(list.field, list.line, "expected a list, " + Got(list.node));
  std::vector<Located> items;
  for (size_t i = 0; i < list.node.size(); ++i) {
    Located item;
    item.field = list.field + "[" + std::to_string(i) + "]";
    item.node = list.node[i];
    item.line = NodeLine(item.node) == 0 ? list.line : NodeLine(item.node);
    items.push_back(std::move(item));
  }
  return items;
}

void CheckKnownKeys(const std::vector<Located>& entries, const std::string& schema_parent,
                    const ParseContext& ctx) {
  std::vector<std::string> valid;
  for (const ConfigKey* key : ChildKeys(schema_parent)) valid.push_back(LeafName(key->path));
  for (const Located& entry : entries) {
    bool known = false;
    for (const std::string& name : valid) known = known || name == entry.key;
    if (!known) {
      ctx.Fail(entry.field, entry.line,
               "unknown key '" + entry.key + "' (valid: " + JoinNames(valid) + ")");
    }
  }
}

ScalarClass ClassifyPlainText(const std::string& text) {
  if (text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL") {
    return ScalarClass::kNull;
  }
  if (text == "true" || text == "True" || text == "TRUE" || text == "false" || text == "False" ||
      text == "FALSE") {
    return ScalarClass::kBool;
  }
  if (IsIntText(text)) return ScalarClass::kInt;
  if (IsFloatText(text)) return ScalarClass::kDouble;
  return ScalarClass::kString;
}

ScalarClass ClassifyScalar(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return ScalarClass::kNull;
  const std::string& tag = node.Tag();
  if (tag == "!" || tag == "tag:yaml.org,2002:str") return ScalarClass::kString;
  return ClassifyPlainText(node.Scalar());
}

bool ScalarToParamValue(const YAML::Node& node, ParamValue* value, std::string* error) {
  if (node.IsDefined() && !node.IsNull() && !node.IsScalar()) {
    *error = "expected a single value, " + Got(node);
    return false;
  }
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  switch (ClassifyScalar(node)) {
    case ScalarClass::kNull:
      *error = "expected a value, got null";
      return false;
    case ScalarClass::kBool:
      *value = text[0] == 't' || text[0] == 'T';
      return true;
    case ScalarClass::kInt: {
      errno = 0;
      const long long parsed = std::strtoll(text.c_str(), nullptr, 10);
      if (errno == ERANGE) {
        *error = "integer '" + text + "' is out of range";
        return false;
      }
      *value = parsed;
      return true;
    }
    case ScalarClass::kDouble:
      *value = ParseFloatText(text);
      return true;
    case ScalarClass::kString:
      *value = text;
      return true;
  }
  return false;
}

bool ReadBool(const Located& value, const ParseContext& ctx) {
  if (!value.node.IsScalar() || ClassifyScalar(value.node) != ScalarClass::kBool) {
    ctx.Fail(value.field, value.line, "expected true or false, " + Got(value.node));
  }
  const char first = value.node.Scalar()[0];
  return first == 't' || first == 'T';
}

long long ReadInt(const Located& value, const ConfigKey& key, const ParseContext& ctx) {
  if (!value.node.IsScalar() || ClassifyScalar(value.node) != ScalarClass::kInt) {
    ctx.Fail(value.field, value.line, "expected an integer, " + Got(value.node));
  }
  ParamValue parsed;
  std::string error;
  if (!ScalarToParamValue(value.node, &parsed, &error)) ctx.Fail(value.field, value.line, error);
  const long long number = std::get<long long>(parsed);
  CheckBounds(static_cast<double>(number), value, key, ctx);
  return number;
}

double ReadDouble(const Located& value, const ConfigKey& key, const ParseContext& ctx) {
  const ScalarClass kind = ClassifyScalar(value.node);
  if (!value.node.IsScalar() || (kind != ScalarClass::kInt && kind != ScalarClass::kDouble)) {
    ctx.Fail(value.field, value.line, "expected a number, " + Got(value.node));
  }
  const double number = ParseFloatText(value.node.Scalar());
  if (std::isnan(number)) ctx.Fail(value.field, value.line, "expected a number, got NaN");
  CheckBounds(number, value, key, ctx);
  return number;
}

std::string ReadString(const Located& value, const ConfigKey& key, const ParseContext& ctx) {
  const bool is_null = !value.node.IsSequence() && !value.node.IsMap() &&
                       ClassifyScalar(value.node) == ScalarClass::kNull;
  if (is_null && key.nullable) return "";
  if (is_null || !value.node.IsScalar()) {
    const char* what = key.kind == KeyKind::kPath ? "a path" : "a name";
    ctx.Fail(value.field, value.line, std::string("expected ") + what + ", " + Got(value.node));
  }
  const std::string text = value.node.Scalar();
  if (key.kind == KeyKind::kChoice) {
    bool found = false;
    for (const std::string& choice : key.choices) found = found || choice == text;
    if (!found) {
      ctx.Fail(value.field, value.line,
               "unknown value '" + text + "' (valid: " + JoinNames(key.choices) + ")");
    }
  }
  if (key.check) {
    const std::string error = key.check(text);
    if (!error.empty()) ctx.Fail(value.field, value.line, error);
  }
  return text;
}

std::vector<std::string> ReadStringList(const Located& value, const ParseContext& ctx) {
  std::vector<Located> items;
  if (value.node.IsSequence()) {
    items = ListItems(value, ctx);
  } else {
    items.push_back(value);
  }
  std::vector<std::string> names;
  for (const Located& item : items) {
    if (!item.node.IsScalar() || ClassifyScalar(item.node) == ScalarClass::kNull) {
      ctx.Fail(item.field, item.line, "expected a name, " + Got(item.node));
    }
    names.push_back(item.node.Scalar());
  }
  return names;
}

std::string DoubleLiteral(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  if (value == std::floor(value) && std::fabs(value) < 1e15) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.1f", value);
    return buffer;
  }
  std::string text = ParamValueToString(ParamValue(value));
  if (text.find_first_of(".eE") == std::string::npos) text += ".0";
  return text;
}

void ConfigureEmitter(YAML::Emitter* out) { out->SetNullFormat(YAML::LowerNull); }

void EmitString(const std::string& text, YAML::Emitter* out) {
  if (ClassifyPlainText(text) != ScalarClass::kString) {
    *out << YAML::DoubleQuoted << text;
  } else {
    *out << text;
  }
}

void EmitParamValue(const ParamValue& value, YAML::Emitter* out) {
  if (const bool* flag = std::get_if<bool>(&value)) {
    *out << (*flag ? "true" : "false");
  } else if (const long long* number = std::get_if<long long>(&value)) {
    *out << std::to_string(*number);
  } else if (const double* real = std::get_if<double>(&value)) {
    *out << DoubleLiteral(*real);
  } else {
    EmitString(std::get<std::string>(value), out);
  }
}

void EmitNode(const YAML::Node& node, YAML::Emitter* out) {
  if (node.IsSequence()) {
    *out << YAML::Flow << YAML::BeginSeq;
    for (size_t i = 0; i < node.size(); ++i) EmitNode(node[i], out);
    *out << YAML::EndSeq;
  } else if (node.IsMap()) {
    *out << YAML::Flow << YAML::BeginMap;
    for (auto it = node.begin(); it != node.end(); ++it) {
      *out << YAML::Key;
      EmitNode(it->first, out);
      *out << YAML::Value;
      EmitNode(it->second, out);
    }
    *out << YAML::EndMap;
  } else if (ClassifyScalar(node) == ScalarClass::kNull) {
    *out << YAML::Null;
  } else if (ClassifyScalar(node) == ScalarClass::kString) {
    EmitString(node.Scalar(), out);
  } else {
    *out << node.Scalar();  // a bool or number literal, as written
  }
}

std::string NodeToFlowText(const YAML::Node& node) {
  YAML::Emitter out;
  ConfigureEmitter(&out);
  EmitNode(node, &out);
  return out.c_str();
}

std::string CheckTunedKeyName(const std::string& key) {
  static const std::vector<std::string> kDiffusionKeys = {"diffusion.mu", "diffusion.samples",
                                                          "diffusion.membership", "diffusion.skew",
                                                          "diffusion.enabled"};
  if (key.rfind("learner.", 0) == 0 && key.size() > 8) return "";
  for (const std::string& name : kDiffusionKeys) {
    if (key == name) return "";
  }
  return "unknown tuning key '" + key + "' (valid: learner.<parameter>, " +
         JoinNames(kDiffusionKeys) + ")";
}

}  // namespace internal
}  // namespace idcal
