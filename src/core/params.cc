#include "idcal/core/params.h"

#include <cmath>
#include <cstdio>

#include "idcal/core/error.h"

namespace idcal {

std::string ParamValueToString(const ParamValue& value) {
  if (const bool* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const long long* i = std::get_if<long long>(&value)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&value)) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.17g", *d);
    // Shortest form that reads back the same.
    for (int precision = 1; precision <= 17; ++precision) {
      char shorter[32];
      std::snprintf(shorter, sizeof(shorter), "%.*g", precision, *d);
      if (std::strtod(shorter, nullptr) == *d) return shorter;
    }
    return buffer;
  }
  return std::get<std::string>(value);
}

const ParamValue* ParamMap::Find(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

const char* ParamKindToString(ParamSpec::Kind kind) {
  switch (kind) {
    case ParamSpec::Kind::kBool:
      return "bool";
    case ParamSpec::Kind::kInt:
      return "int";
    case ParamSpec::Kind::kDouble:
      return "double";
    case ParamSpec::Kind::kString:
      return "string";
  }
  return "?";
}

ParamReader::ParamReader(std::string owner, const ParamMap& params)
    : owner_(std::move(owner)), params_(params) {}

const ParamValue* ParamReader::Take(const std::string& name) {
  read_.insert(name);
  return params_.Find(name);
}

std::string ParamReader::Where(const std::string& name) const {
  return owner_ + ": parameter '" + name + "'";
}

namespace {
std::string FormatNumber(double v) { return ParamValueToString(ParamValue(v)); }
}  // namespace

double ParamReader::Double(const std::string& name, double default_value, double lower,
                           double upper, const std::string& description) {
  specs_.push_back({name, ParamSpec::Kind::kDouble, FormatNumber(default_value), lower, upper, {},
                    description});
  const ParamValue* value = Take(name);
  if (value == nullptr) return default_value;
  double v;
  if (const double* d = std::get_if<double>(value)) {
    v = *d;
  } else if (const long long* i = std::get_if<long long>(value)) {
    v = static_cast<double>(*i);
  } else {
    throw InputError(Where(name) + " = " + ParamValueToString(*value) + ": must be a number");
  }
  if (!std::isfinite(v) || v < lower || v > upper) {
    throw InputError(Where(name) + " = " + FormatNumber(v) + ": must be in [" +
                     FormatNumber(lower) + ", " + FormatNumber(upper) + "]");
  }
  return v;
}

int ParamReader::Int(const std::string& name, int default_value, int lower, int upper,
                     const std::string& description) {
  specs_.push_back({name, ParamSpec::Kind::kInt, std::to_string(default_value),
                    static_cast<double>(lower), static_cast<double>(upper), {}, description});
  const ParamValue* value = Take(name);
  if (value == nullptr) return default_value;
  long long v;
  if (const long long* i = std::get_if<long long>(value)) {
    v = *i;
  } else if (const double* d = std::get_if<double>(value);
             d != nullptr && std::isfinite(*d) && std::floor(*d) == *d && std::abs(*d) < 1e15) {
    v = static_cast<long long>(*d);
  } else {
    throw InputError(Where(name) + " = " + ParamValueToString(*value) + ": must be an integer");
  }
  if (v < lower || v > upper) {
    throw InputError(Where(name) + " = " + std::to_string(v) + ": must be in [" +
                     std::to_string(lower) + ", " + std::to_string(upper) + "]");
  }
  return static_cast<int>(v);
}

bool ParamReader::Bool(const std::string& name, bool default_value,
                       const std::string& description) {
  specs_.push_back({name, ParamSpec::Kind::kBool, default_value ? "true" : "false", 0, 1, {},
                    description});
  const ParamValue* value = Take(name);
  if (value == nullptr) return default_value;
  if (const bool* b = std::get_if<bool>(value)) return *b;
  throw InputError(Where(name) + " = " + ParamValueToString(*value) + ": must be true or false");
}

std::string ParamReader::Choice(const std::string& name, const std::string& default_value,
                                const std::vector<std::string>& choices,
                                const std::string& description) {
  specs_.push_back({name, ParamSpec::Kind::kString, default_value, 0, 0, choices, description});
  const ParamValue* value = Take(name);
  if (value == nullptr) return default_value;
  const std::string text = ParamValueToString(*value);
  for (const std::string& choice : choices) {
    if (choice == text) return text;
  }
  std::string valid;
  for (const std::string& choice : choices) valid += (valid.empty() ? "" : ", ") + choice;
  throw InputError(Where(name) + " = " + text + ": must be one of " + valid);
}

void ParamReader::Finish() const {
  std::string unknown;
  for (const auto& entry : params_.values()) {
    if (!read_.count(entry.first)) unknown += (unknown.empty() ? "" : ", ") + entry.first;
  }
  if (unknown.empty()) return;
  std::string valid;
  for (const ParamSpec& spec : specs_) valid += (valid.empty() ? "" : ", ") + spec.name;
  throw InputError(owner_ + ": unknown parameter(s) " + unknown + " (valid: " + valid + ")");
}

}  // namespace idcal
