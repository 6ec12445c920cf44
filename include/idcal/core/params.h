// Named hyper-parameters for strategies chosen by name (learners, membership functions, ...).
//
// A strategy declares each of its parameters exactly once, in the function that reads them:
//   ParamReader reader("gbdt", params);
//   options.learning_rate = reader.Double("learning_rate", 0.1, 0.0, 1.0, "shrinkage per stage");
//   ...
//   reader.Finish();   // throws InputError on a key nobody read
// The same function run on an empty map with a describing reader yields the list of ParamSpec
// (name, kind, default, bounds, description) that documentation and config checks use.
#ifndef IDCAL_CORE_PARAMS_H_
#define IDCAL_CORE_PARAMS_H_

#include <map>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace idcal {

using ParamValue = std::variant<bool, long long, double, std::string>;

// String form of a value, as it would be written in YAML ("true", "3", "0.1", "normal").
std::string ParamValueToString(const ParamValue& value);

class ParamMap {
 public:
  ParamMap() = default;
  ParamMap(std::initializer_list<std::pair<const std::string, ParamValue>> init) : values_(init) {}

  ParamMap& Set(const std::string& name, ParamValue value) {
    values_[name] = std::move(value);
    return *this;
  }
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  const ParamValue* Find(const std::string& name) const;
  const std::map<std::string, ParamValue>& values() const { return values_; }
  bool empty() const { return values_.empty(); }

 private:
  std::map<std::string, ParamValue> values_;
};

struct ParamSpec {
  enum class Kind { kBool, kInt, kDouble, kString };
  std::string name;
  Kind kind = Kind::kDouble;
  std::string default_value;  // as text
  double lower = 0, upper = 0;  // inclusive bounds for kInt / kDouble
  std::vector<std::string> choices;  // for kString
  std::string description;
};

const char* ParamKindToString(ParamSpec::Kind kind);

class ParamReader {
 public:
  // `owner` names the strategy in error messages ("learner 'gbdt'").
  ParamReader(std::string owner, const ParamMap& params);

  // Each returns the given value (checked against its bounds / choices) or the default, and
  // records the spec. An int accepts an integral double (3.0); a double accepts an int.
  // Violations throw InputError: "<owner>: parameter 'name' = value: must be in [lo, hi]".
  double Double(const std::string& name, double default_value, double lower, double upper,
                const std::string& description);
  int Int(const std::string& name, int default_value, int lower, int upper,
          const std::string& description);
  bool Bool(const std::string& name, bool default_value, const std::string& description);
  std::string Choice(const std::string& name, const std::string& default_value,
                     const std::vector<std::string>& choices, const std::string& description);

  // Throws InputError listing the unknown keys and the valid names.
  void Finish() const;

  const std::vector<ParamSpec>& specs() const { return specs_; }

 private:
  const ParamValue* Take(const std::string& name);
  std::string Where(const std::string& name) const;

  std::string owner_;
  const ParamMap& params_;
  std::set<std::string> read_;
  std::vector<ParamSpec> specs_;
};

}  // namespace idcal

#endif  // IDCAL_CORE_PARAMS_H_
