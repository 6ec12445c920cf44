// A small declarative command-line parser: each flag is declared once with its help text and
// default, and the help screen is generated from the declarations.
#ifndef IDCAL_CLI_FLAGS_H_
#define IDCAL_CLI_FLAGS_H_

#include <map>
#include <string>
#include <vector>

namespace idcal {
namespace cli {

struct FlagSpec {
  std::string name;         // without the leading "--"
  std::string placeholder;  // e.g. "FILE"; empty for a switch (no value)
  std::string help;
  std::string default_value;  // shown in help; empty = none
  bool required = false;
};

class FlagSet {
 public:
  FlagSet(std::string command, std::string summary);
  FlagSet& Add(FlagSpec spec);

  // Parses "--name value", "--name=value" and switches "--name". "--help" sets HelpRequested().
  // Throws InputError ("command: ...") on an unknown flag, a missing value, a repeated flag or a
  // missing required flag.
  void Parse(const std::vector<std::string>& args);

  bool HelpRequested() const { return help_; }
  bool Has(const std::string& name) const;
  // The value given, or the declared default.
  std::string Get(const std::string& name) const;
  bool GetSwitch(const std::string& name) const { return Has(name); }
  // Parsed numbers; throw InputError naming the flag when the value is not one.
  int GetInt(const std::string& name) const;
  double GetDouble(const std::string& name) const;
  unsigned long long GetUnsigned(const std::string& name) const;
  // Comma-separated list (empty items dropped).
  std::vector<std::string> GetList(const std::string& name) const;

  std::string Help() const;

 private:
  const FlagSpec* Find(const std::string& name) const;

  std::string command_;
  std::string summary_;
  std::vector<FlagSpec> specs_;
  std::map<std::string, std::string> values_;
  bool help_ = false;
};

}  // namespace cli
}  // namespace idcal

#endif  // IDCAL_CLI_FLAGS_H_
