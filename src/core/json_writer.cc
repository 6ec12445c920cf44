#include "idcal/core/json_writer.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <utility>

namespace idcal {
namespace {

// Shortest of %.15g, %.16g, %.17g that reads back as the same double; non-finite values become
// null.
std::string FormatDouble(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

// Appends value as a quoted JSON string, escaping quotes, backslashes and control characters.
void AppendQuoted(std::string& out, const std::string& value) {
  out += '"';
  for (char c : value) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escape[8];
          std::snprintf(escape, sizeof(escape), "\\u%04x", static_cast<unsigned>(c));
          out += escape;
        } else {
          out += c;  // bytes >= 0x20, including UTF-8 sequences, pass through
        }
    }
  }
  out += '"';
}

// Starts a new line at the given nesting depth (pretty mode only).
void NewLine(std::string& out, int indent, int depth) {
  if (indent <= 0) return;
  out += '\n';
  out.append(static_cast<std::size_t>(indent) * depth, ' ');
}

void DumpNode(const ConfigNode& node, std::string& out, int indent, int depth) {
  switch (node.type()) {
    case ConfigNode::Type::kNull:
      out += "null";
      return;
    case ConfigNode::Type::kScalar:
      switch (node.Classify()) {
        case ScalarClass::kNull:
          out += "null";
          return;
        case ScalarClass::kBool:
          out += node.AsBool() ? "true" : "false";
          return;
        case ScalarClass::kInt:
          out += std::to_string(node.AsInteger());
          return;
        case ScalarClass::kDouble:
          out += FormatDouble(node.AsNumber());
          return;
        case ScalarClass::kString:
          AppendQuoted(out, node.text());
          return;
      }
      return;
    case ConfigNode::Type::kList:
    case ConfigNode::Type::kMap:
      break;
  }
  const bool is_object = node.IsMap();
  const std::size_t count = is_object ? node.entries().size() : node.items().size();
  out += is_object ? '{' : '[';
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) out += ',';
    NewLine(out, indent, depth + 1);
    if (is_object) {
      AppendQuoted(out, node.entries()[i].key);
      out += indent > 0 ? ": " : ":";
    }
    DumpNode(is_object ? node.entries()[i].value : node.items()[i], out, indent, depth + 1);
  }
  if (count > 0) NewLine(out, indent, depth);
  out += is_object ? '}' : ']';
}

}  // namespace

JsonValue JsonValue::Object() { return JsonValue(Map()); }

JsonValue JsonValue::Array() { return JsonValue(List()); }

JsonValue JsonValue::NumberArray(const std::vector<double>& values) {
  JsonValue array = Array();
  for (double v : values) array.Push(v);
  return array;
}

JsonValue& JsonValue::Set(const std::string& key, JsonValue value) {
  if (!IsMap()) throw std::logic_error("JsonValue::Set on a non-object");
  ConfigNode::Set(key, std::move(value));
  return *this;
}

JsonValue& JsonValue::Push(JsonValue value) {
  if (!IsList()) throw std::logic_error("JsonValue::Push on a non-array");
  ConfigNode::Push(std::move(value));
  return *this;
}

std::string JsonValue::Dump(int indent) const {
  std::string out;
  DumpNode(*this, out, indent, 0);
  return out;
}

JsonValue::Type JsonValue::type() const {
  switch (ConfigNode::type()) {
    case ConfigNode::Type::kNull:
      return Type::kNull;
    case ConfigNode::Type::kList:
      return Type::kArray;
    case ConfigNode::Type::kMap:
      return Type::kObject;
    case ConfigNode::Type::kScalar:
      break;
  }
  switch (Classify()) {
    case ScalarClass::kNull:
      return Type::kNull;
    case ScalarClass::kBool:
      return Type::kBool;
    case ScalarClass::kInt:
      return Type::kInteger;
    case ScalarClass::kDouble:
      return Type::kNumber;
    case ScalarClass::kString:
      break;
  }
  return Type::kString;
}

std::vector<std::string> JsonValue::Keys() const {
  std::vector<std::string> keys;
  for (const Entry& entry : entries()) keys.push_back(entry.key);
  return keys;
}

}  // namespace idcal
