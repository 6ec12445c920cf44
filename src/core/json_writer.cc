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

}  // namespace

JsonValue JsonValue::Object() {
  JsonValue value;
  value.type_ = Type::kObject;
  return value;
}

JsonValue JsonValue::Array() {
  JsonValue value;
  value.type_ = Type::kArray;
  return value;
}

JsonValue JsonValue::NumberArray(const std::vector<double>& values) {
  JsonValue array = Array();
  for (double v : values) array.Push(v);
  return array;
}

JsonValue& JsonValue::Set(const std::string& key, JsonValue value) {
  if (type_ != Type::kObject) throw std::logic_error("JsonValue::Set on a non-object");
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == key) {
      items_[i] = std::move(value);
      return *this;
    }
  }
  keys_.push_back(key);
  items_.push_back(std::move(value));
  return *this;
}

JsonValue& JsonValue::Push(JsonValue value) {
  if (type_ != Type::kArray) throw std::logic_error("JsonValue::Push on a non-array");
  items_.push_back(std::move(value));
  return *this;
}

std::string JsonValue::Dump(int indent) const {
  std::string out;
  DumpTo(out, indent, 0);
  return out;
}

void JsonValue::DumpTo(std::string& out, int indent, int depth) const {
  switch (type_) {
    case Type::kNull:
      out += "null";
      return;
    case Type::kBool:
      out += bool_ ? "true" : "false";
      return;
    case Type::kNumber:
      out += FormatDouble(number_);
      return;
    case Type::kInteger:
      out += std::to_string(integer_);
      return;
    case Type::kString:
      AppendQuoted(out, string_);
      return;
    case Type::kArray:
    case Type::kObject:
      break;
  }
  const bool is_object = type_ == Type::kObject;
  out += is_object ? '{' : '[';
  for (std::size_t i = 0; i < items_.size(); ++i) {
    if (i > 0) out += ',';
    NewLine(out, indent, depth + 1);
    if (is_object) {
      AppendQuoted(out, keys_[i]);
      out += indent > 0 ? ": " : ":";
    }
    items_[i].DumpTo(out, indent, depth + 1);
  }
  if (!items_.empty()) NewLine(out, indent, depth);
  out += is_object ? '}' : ']';
}

bool JsonValue::AsBool() const {
  if (type_ != Type::kBool) throw std::logic_error("JsonValue is not a bool");
  return bool_;
}

double JsonValue::AsNumber() const {
  if (type_ == Type::kInteger) return static_cast<double>(integer_);
  if (type_ != Type::kNumber) throw std::logic_error("JsonValue is not a number");
  return number_;
}

long long JsonValue::AsInteger() const {
  if (type_ != Type::kInteger) throw std::logic_error("JsonValue is not an integer");
  return integer_;
}

const std::string& JsonValue::AsString() const {
  if (type_ != Type::kString) throw std::logic_error("JsonValue is not a string");
  return string_;
}

std::size_t JsonValue::Size() const {
  return (type_ == Type::kArray || type_ == Type::kObject) ? items_.size() : 0;
}

const JsonValue& JsonValue::At(std::size_t index) const {
  if (type_ != Type::kArray || index >= items_.size()) {
    throw std::out_of_range("JsonValue::At: index out of range");
  }
  return items_[index];
}

const JsonValue* JsonValue::Find(const std::string& key) const {
  if (type_ != Type::kObject) return nullptr;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == key) return &items_[i];
  }
  return nullptr;
}

}  // namespace idcal
