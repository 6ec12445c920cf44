#include "idcal/core/config_node.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <set>
#include <sstream>

namespace idcal {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

bool IsIntText(const std::string& text) {
  const size_t begin = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
  if (begin >= text.size()) return false;
  for (size_t i = begin; i < text.size(); ++i) {
    if (!IsDigit(text[i])) return false;
  }
  return true;
}

const std::set<std::string>& InfinityTexts() {
  static const std::set<std::string> texts = {".inf", ".Inf", ".INF", "+.inf", "+.Inf",
                                              "+.INF", "-.inf", "-.Inf", "-.INF"};
  return texts;
}

const std::set<std::string>& NanTexts() {
  static const std::set<std::string> texts = {".nan", ".NaN", ".NAN"};
  return texts;
}

// [-+]? (.digits | digits (. digits?)?) ([eE] [-+]? digits)?
bool IsFloatText(const std::string& text) {
  size_t i = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
  size_t digits = 0;
  while (i < text.size() && IsDigit(text[i])) ++i, ++digits;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && IsDigit(text[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
    const size_t exponent_begin = i;
    while (i < text.size() && IsDigit(text[i])) ++i;
    if (i == exponent_begin) return false;
  }
  return i == text.size();
}

// Characters that make a plain scalar read differently (or not at all) in flow or block context.
bool NeedsQuotes(const std::string& text) {
  if (text.empty() || ClassifyPlainText(text) != ScalarClass::kString) return true;
  if (text.front() == ' ' || text.back() == ' ' || text.front() == '-' || text.front() == '?') {
    return true;
  }
  // A first byte of a byte-order mark (EF BB BF, FE FF, FF FE): at the start of a document a
  // reader takes it as the text's encoding (found by fuzz_yaml: a key starting FE FF read back
  // as UTF-16). Quoted, the document starts with '"' and the bytes stay as they are.
  const unsigned char first = static_cast<unsigned char>(text.front());
  if (first == 0xEF || first == 0xFE || first == 0xFF) return true;
  // "..." at the start of a line ends the document ("---", starting with '-', is quoted above):
  // found by fuzz_yaml, the plain scalar "..." written alone read back as null.
  if (text.compare(0, 3, "...") == 0) return true;
  for (unsigned char c : text) {
    if (c < 0x20 || c == 0x7f) return true;
    switch (c) {
      case ':': case '#': case ',': case '[': case ']': case '{': case '}': case '&':
      case '*': case '!': case '|': case '>': case '\'': case '"': case '%': case '@':
      case '`': case '\\': case '?':  // '?' inside a flow collection: yaml-cpp refuses "{a: j?2}"
        return true;
      default:
        break;
    }
  }
  return false;
}

void AppendEscaped(const std::string& text, bool json, std::string* out) {
  *out += '"';
  for (unsigned char c : text) {
    switch (c) {
      case '"': *out += "\\\""; break;
      case '\\': *out += "\\\\"; break;
      case '\n': *out += "\\n"; break;
      case '\r': *out += "\\r"; break;
      case '\t': *out += "\\t"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buffer[8];
          std::snprintf(buffer, sizeof(buffer), json ? "\\u%04x" : "\\x%02x", c);
          *out += buffer;
        } else {
          *out += static_cast<char>(c);
        }
    }
  }
  *out += '"';
}

void AppendYamlScalar(const ConfigNode& node, std::string* out) {
  if (node.IsNull()) {
    *out += "null";
  } else if (node.quoted() || NeedsQuotes(node.text())) {
    // A plain null / bool / number literal keeps its meaning unquoted.
    if (!node.quoted() && ClassifyPlainText(node.text()) != ScalarClass::kString) {
      *out += node.text();
    } else {
      AppendEscaped(node.text(), /*json=*/false, out);
    }
  } else {
    *out += node.text();
  }
}

void AppendKey(const std::string& key, std::string* out) {
  if (NeedsQuotes(key)) {
    AppendEscaped(key, false, out);
  } else {
    *out += key;
  }
}

void AppendFlow(const ConfigNode& node, std::string* out) {
  switch (node.type()) {
    case ConfigNode::Type::kNull:
    case ConfigNode::Type::kScalar:
      AppendYamlScalar(node, out);
      return;
    case ConfigNode::Type::kList:
      *out += '[';
      for (size_t i = 0; i < node.items().size(); ++i) {
        if (i > 0) *out += ", ";
        AppendFlow(node.items()[i], out);
      }
      *out += ']';
      return;
    case ConfigNode::Type::kMap:
      *out += '{';
      for (size_t i = 0; i < node.entries().size(); ++i) {
        if (i > 0) *out += ", ";
        AppendKey(node.entries()[i].key, out);
        *out += ": ";
        AppendFlow(node.entries()[i].value, out);
      }
      *out += '}';
      return;
  }
}

bool IsListOfMaps(const ConfigNode& node) {
  if (!node.IsList() || node.items().empty()) return false;
  for (const ConfigNode& item : node.items()) {
    if (!item.IsMap()) return false;
  }
  return true;
}

void AppendBlock(const ConfigNode& map, int indent, int depth, int block_depth, std::string* out) {
  for (const ConfigNode::Entry& entry : map.entries()) {
    *out += std::string(indent, ' ');
    AppendKey(entry.key, out);
    *out += ':';
    if (entry.value.IsMap() && !entry.value.entries().empty() && depth < block_depth) {
      *out += '\n';
      AppendBlock(entry.value, indent + 2, depth + 1, block_depth, out);
    } else if (IsListOfMaps(entry.value) && depth < block_depth) {
      // One entry a line: "- {k: v, ...}".
      *out += '\n';
      for (const ConfigNode& item : entry.value.items()) {
        *out += std::string(indent + 2, ' ') + "- ";
        AppendFlow(item, out);
        *out += '\n';
      }
    } else {
      *out += ' ';
      AppendFlow(entry.value, out);
      *out += '\n';
    }
  }
}

void AppendJson(const ConfigNode& node, int indent, int depth, std::string* out) {
  const auto newline = [&](int level) {
    if (indent <= 0) return;
    *out += '\n';
    *out += std::string(static_cast<size_t>(indent * level), ' ');
  };
  switch (node.type()) {
    case ConfigNode::Type::kNull:
      *out += "null";
      return;
    case ConfigNode::Type::kScalar: {
      const ScalarClass kind = node.Classify();
      if (kind == ScalarClass::kNull) {
        *out += "null";
      } else if (kind == ScalarClass::kBool) {
        *out += (node.text()[0] == 't' || node.text()[0] == 'T') ? "true" : "false";
      } else if (kind == ScalarClass::kInt) {
        *out += node.text()[0] == '+' ? node.text().substr(1) : node.text();
      } else if (kind == ScalarClass::kDouble) {
        double value = 0;
        ParseNumberText(node.text(), &value);
        if (std::isnan(value)) {
          *out += "\"nan\"";
        } else if (std::isinf(value)) {
          *out += value > 0 ? "\"inf\"" : "\"-inf\"";
        } else {
          *out += ParamValueToString(ParamValue(value));  // shortest text that reads back
        }
      } else {
        AppendEscaped(node.text(), /*json=*/true, out);
      }
      return;
    }
    case ConfigNode::Type::kList:
      *out += '[';
      for (size_t i = 0; i < node.items().size(); ++i) {
        if (i > 0) *out += ',';
        newline(depth + 1);
        AppendJson(node.items()[i], indent, depth + 1, out);
      }
      if (!node.items().empty()) newline(depth);
      *out += ']';
      return;
    case ConfigNode::Type::kMap:
      *out += '{';
      for (size_t i = 0; i < node.entries().size(); ++i) {
        if (i > 0) *out += ',';
        newline(depth + 1);
        AppendEscaped(node.entries()[i].key, /*json=*/true, out);
        *out += indent > 0 ? ": " : ":";
        AppendJson(node.entries()[i].value, indent, depth + 1, out);
      }
      if (!node.entries().empty()) newline(depth);
      *out += '}';
      return;
  }
}

}  // namespace

ScalarClass ClassifyPlainText(const std::string& text) {
  if (text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL") {
    return ScalarClass::kNull;
  }
  if (text == "true" || text == "True" || text == "TRUE" || text == "false" || text == "False" ||
      text == "FALSE") {
    return ScalarClass::kBool;
  }
  if (IsIntText(text)) return ScalarClass::kInt;
  if (IsFloatText(text) || InfinityTexts().count(text) > 0 || NanTexts().count(text) > 0) {
    return ScalarClass::kDouble;
  }
  return ScalarClass::kString;
}

bool ParseNumberText(const std::string& text, double* value) {
  if (InfinityTexts().count(text) > 0) {
    *value = text[0] == '-' ? -HUGE_VAL : HUGE_VAL;
    return true;
  }
  if (NanTexts().count(text) > 0) {
    *value = std::nan("");
    return true;
  }
  if (!IsIntText(text) && !IsFloatText(text)) return false;
  *value = std::strtod(text.c_str(), nullptr);
  return true;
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

bool ConfigNode::AsBool() const {
  ParamValue value;
  std::string error;
  if (Classify() != ScalarClass::kBool || !ToParam(&value, &error)) {
    throw std::logic_error("value is not a bool");
  }
  return std::get<bool>(value);
}

long long ConfigNode::AsInteger() const {
  ParamValue value;
  std::string error;
  if (Classify() != ScalarClass::kInt || !ToParam(&value, &error)) {
    throw std::logic_error("value is not an integer");
  }
  return std::get<long long>(value);
}

double ConfigNode::AsNumber() const {
  const ScalarClass kind = Classify();
  if (kind == ScalarClass::kInt) return static_cast<double>(AsInteger());
  double value = 0;
  if (kind != ScalarClass::kDouble || !ParseNumberText(text_, &value)) {
    throw std::logic_error("value is not a number");
  }
  return value;
}

const std::string& ConfigNode::AsString() const {
  if (!IsScalar() || Classify() != ScalarClass::kString) throw std::logic_error("value is not a string");
  return text_;
}

std::size_t ConfigNode::Size() const {
  return IsList() ? items_.size() : IsMap() ? entries_.size() : 0;
}

const ConfigNode& ConfigNode::At(std::size_t index) const {
  if (!IsList() || index >= items_.size()) throw std::out_of_range("ConfigNode::At: index out of range");
  return items_[index];
}

ConfigNode ConfigNode::Null(int line) {
  ConfigNode node;
  node.line = line;
  return node;
}

ConfigNode ConfigNode::Scalar(std::string text, bool quoted, int line) {
  ConfigNode node;
  node.type_ = Type::kScalar;
  node.text_ = std::move(text);
  node.quoted_ = quoted;
  node.line = line;
  return node;
}

ConfigNode ConfigNode::String(const std::string& text, int line) {
  return Scalar(text, ClassifyPlainText(text) != ScalarClass::kString, line);
}

ConfigNode ConfigNode::List(int line) {
  ConfigNode node;
  node.type_ = Type::kList;
  node.line = line;
  return node;
}

ConfigNode ConfigNode::Map(int line) {
  ConfigNode node;
  node.type_ = Type::kMap;
  node.line = line;
  return node;
}

ConfigNode ConfigNode::FromParam(const ParamValue& value, int line) {
  if (const bool* b = std::get_if<bool>(&value)) return Scalar(*b ? "true" : "false", false, line);
  if (const long long* i = std::get_if<long long>(&value)) {
    return Scalar(std::to_string(*i), false, line);
  }
  if (const double* d = std::get_if<double>(&value)) return Scalar(DoubleLiteral(*d), false, line);
  return String(std::get<std::string>(value), line);
}

ScalarClass ConfigNode::Classify() const {
  if (type_ == Type::kNull) return ScalarClass::kNull;
  if (type_ != Type::kScalar || quoted_) return ScalarClass::kString;
  return ClassifyPlainText(text_);
}

bool ConfigNode::ToParam(ParamValue* value, std::string* error) const {
  if (IsList() || IsMap()) {
    *error = std::string("expected a single value, got a ") + (IsList() ? "list" : "map");
    return false;
  }
  switch (Classify()) {
    case ScalarClass::kNull:
      *error = "expected a value, got null";
      return false;
    case ScalarClass::kBool:
      *value = text_[0] == 't' || text_[0] == 'T';
      return true;
    case ScalarClass::kInt: {
      errno = 0;
      const long long parsed = std::strtoll(text_.c_str(), nullptr, 10);
      if (errno == ERANGE) {
        *error = "integer '" + text_ + "' is out of range";
        return false;
      }
      *value = parsed;
      return true;
    }
    case ScalarClass::kDouble: {
      double number = 0;
      ParseNumberText(text_, &number);
      *value = number;
      return true;
    }
    case ScalarClass::kString:
      *value = text_;
      return true;
  }
  return false;
}

ConfigNode& ConfigNode::Push(ConfigNode item) {
  items_.push_back(std::move(item));
  return items_.back();
}

const ConfigNode* ConfigNode::Find(const std::string& key) const {
  for (const Entry& entry : entries_) {
    if (entry.key == key) return &entry.value;
  }
  return nullptr;
}

ConfigNode* ConfigNode::Find(const std::string& key) {
  for (Entry& entry : entries_) {
    if (entry.key == key) return &entry.value;
  }
  return nullptr;
}

ConfigNode& ConfigNode::Set(const std::string& key, ConfigNode value, int key_line) {
  type_ = Type::kMap;
  for (Entry& entry : entries_) {
    if (entry.key == key) {
      entry.value = std::move(value);
      return entry.value;
    }
  }
  entries_.push_back(Entry{key, key_line, std::move(value)});
  return entries_.back().value;
}

bool ConfigNode::Remove(const std::string& key) {
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->key == key) {
      entries_.erase(it);
      return true;
    }
  }
  return false;
}

long long ConfigNode::CountNodes() const {
  long long count = 1;
  for (const ConfigNode& item : items_) count += item.CountNodes();
  for (const Entry& entry : entries_) count += entry.value.CountNodes();
  return count;
}

void ConfigNode::SetOrigin(const std::string& display, const std::string& path) {
  origin = display;
  origin_path = path;
  for (ConfigNode& item : items_) item.SetOrigin(display, path);
  for (Entry& entry : entries_) entry.value.SetOrigin(display, path);
}

std::vector<std::string> SplitKeyPath(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream stream(path);
  std::string part;
  while (std::getline(stream, part, '.')) parts.push_back(part);
  return parts;
}

void SetPath(ConfigNode* root, const std::string& path, ConfigNode value) {
  SetPath(root, SplitKeyPath(path), std::move(value));
}

void SetPath(ConfigNode* root, const std::vector<std::string>& parts, ConfigNode value) {
  if (parts.empty()) throw std::invalid_argument("SetPath: empty key path");
  ConfigNode* current = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    ConfigNode* child = current->IsMap() ? current->Find(parts[i]) : nullptr;
    if (child == nullptr || !child->IsMap()) {
      ConfigNode map = ConfigNode::Map(value.line);
      map.origin = value.origin;
      map.origin_path = value.origin_path;
      child = &current->Set(parts[i], std::move(map));
    }
    current = child;
  }
  current->Set(parts.back(), std::move(value));
}

std::string ToYamlText(const ConfigNode& node, int block_depth) {
  std::string out;
  if (node.IsMap() && !node.entries().empty()) {
    AppendBlock(node, 0, 0, block_depth, &out);
  } else {
    AppendFlow(node, &out);
    out += '\n';
  }
  return out;
}

std::string ToFlowYamlText(const ConfigNode& node) {
  std::string out;
  AppendFlow(node, &out);
  return out;
}

std::string ToJsonText(const ConfigNode& node, int indent) {
  std::string out;
  AppendJson(node, indent, 0, &out);
  return out;
}

}  // namespace idcal
