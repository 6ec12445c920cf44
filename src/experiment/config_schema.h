// The declaration table of the experiment configuration keys, and the yaml-cpp helpers that read
// and write their values. Internal to src/experiment: the only header of the project that includes
// yaml-cpp.
//
// Every key is declared once in ConfigKeys() (config_schema.cc) with its path, kind, bounds or
// choices, description, and the two functions that move its value between a YAML node and the
// ExperimentConfig field. Parsing (config_loader.cc), DescribeConfigKeys, ConfigKeysMarkdown and
// ResolvedConfigYaml (config_docs.cc) all walk this one table.
#ifndef IDCAL_SRC_EXPERIMENT_CONFIG_SCHEMA_H_
#define IDCAL_SRC_EXPERIMENT_CONFIG_SCHEMA_H_

#include <yaml-cpp/yaml.h>

#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "idcal/core/params.h"
#include "idcal/experiment/experiment_config.h"

namespace idcal {
namespace internal {

// What a key's value is.
enum class KeyKind {
  kSection,      // a map of further keys
  kBool,         // true | false
  kInt,          // an integer literal within the bounds
  kDouble,       // a number within the bounds
  kString,       // any scalar text (a key-specific check may follow)
  kPath,         // a file path
  kChoice,       // one of `choices`
  kNumberList,   // a list of numbers within the bounds (a single number is a one-element list)
  kNameList,     // a list of names, each one of `choices`
  kLearnerList,  // a list of maps, each with `name` and the learner's parameters
  kGrid,         // a map: tuned key -> list of values
  kSpaceList,    // a list of maps, each one NLopt search dimension
  kAxes,         // the ablation axes: config path -> list of YAML values
};

// Reports errors with their location. Errors in a value that came from a --set override point at
// the override (line 0, field "--set PATH") instead of the file.
class ParseContext {
 public:
  ParseContext(std::string source, std::vector<std::string> override_paths)
      : source_(std::move(source)), override_paths_(std::move(override_paths)) {}

  const std::string& source() const { return source_; }
  const std::vector<std::string>& override_paths() const { return override_paths_; }

  // Throws InputError for `field` at 1-based `line` (0 = unknown).
  [[noreturn]] void Fail(const std::string& field, int line, const std::string& message) const;

  // Records / looks up the line a key's value was read from (for checks across keys).
  void NoteLine(const std::string& path, int line) { lines_[path] = line; }
  int Line(const std::string& path) const;

 private:
  std::string source_;
  std::vector<std::string> override_paths_;
  std::map<std::string, int> lines_;
};

// A value in the tree with its location: the map key it sits under ("" for list items), its
// dotted field name for messages ("split.kind", "learners[1]"), and its 1-based line (the key's
// line when the value is empty).
struct Located {
  std::string key;
  std::string field;
  YAML::Node node;
  int line = 0;
};

struct ConfigKey;
// Reads the value `value` of `key` into `config`; throws through `ctx`.
using KeyReader = std::function<void(const Located& value, const ConfigKey& key, ParseContext* ctx,
                                     ExperimentConfig* config)>;
// Writes the key's current value in `config` as one YAML value (scalar or flow collection); for
// kAxes, one key / value pair per axis.
using KeyWriter = std::function<void(const ExperimentConfig& config, YAML::Emitter* out)>;

// One declared key. Paths are dotted; "learners[].name" and "tuning.space[].kind" are the keys of
// one list entry, "ablation.<path>" stands for the ablation axes.
struct ConfigKey {
  std::string path;
  KeyKind kind = KeyKind::kString;
  // Inclusive bounds of numbers unless the matching *_open flag is set.
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false, upper_open = false;
  bool nullable = false;             // null is accepted (and read as "")
  std::vector<std::string> choices;  // kChoice, kNameList
  std::string allowed;               // extra constraint in words (shown in the docs)
  std::string description;
  // Default of a list-entry key (keys with a writer render theirs from the default config).
  std::string default_text;
  // Extra check of a string value; returns an error message or "".
  std::function<std::string(const std::string&)> check;
  KeyReader read;   // empty for sections and list-entry keys
  KeyWriter write;  // empty for sections and list-entry keys
};

// A key with its path, kind and description; the rest is filled in by the caller.
ConfigKey DeclareKey(std::string path, KeyKind kind, std::string description);
// The list- and map-valued keys (config_list_keys.cc).
ConfigKey MembershipValuesKey();
ConfigKey LearnersKey();
ConfigKey TunedLearnersKey();
ConfigKey GridKey();
ConfigKey SpaceKey();
ConfigKey AblationAxesKey();

// Every key, in document order (each section before its keys).
const std::vector<ConfigKey>& ConfigKeys();
// The key declared at `path`, or nullptr.
const ConfigKey* FindConfigKey(const std::string& path);
// The declared keys directly under `parent` ("" = top level; "learners[]" = a learner entry).
std::vector<const ConfigKey*> ChildKeys(const std::string& parent);
// "split.kind" -> "split", "kind"; "seed" -> "", "seed".
std::string ParentPath(const std::string& path);
std::string LeafName(const std::string& path);
// Type name for the docs ("integer", "list of numbers", ...).
std::string KindName(KeyKind kind);
// Bounds, choices and extra constraints of `key` in words ("[0, 256]", "one of: a, b").
std::string AllowedText(const ConfigKey& key);
std::string BoundsText(const ConfigKey& key);
// "a, b, c".
std::string JoinNames(const std::vector<std::string>& names);

// The entries of a map node at `field` (null = no entries), in document order. Fails on a value
// that is not a map, a key that is not a scalar, or a key given twice.
std::vector<Located> MapEntries(const Located& map, const ParseContext& ctx);
// The items of a sequence node at `field`, named "field[i]". Fails on a value that is not a list.
std::vector<Located> ListItems(const Located& list, const ParseContext& ctx);
// Fails on the first entry whose key is not declared under `schema_parent`, listing the valid keys.
void CheckKnownKeys(const std::vector<Located>& entries, const std::string& schema_parent,
                    const ParseContext& ctx);

// Typed scalars of `key`, checked against its bounds / choices / check; fail through `ctx`.
bool ReadBool(const Located& value, const ParseContext& ctx);
long long ReadInt(const Located& value, const ConfigKey& key, const ParseContext& ctx);
double ReadDouble(const Located& value, const ConfigKey& key, const ParseContext& ctx);
std::string ReadString(const Located& value, const ConfigKey& key, const ParseContext& ctx);
// A list of strings (a single scalar is a one-element list).
std::vector<std::string> ReadStringList(const Located& value, const ParseContext& ctx);

// How a YAML scalar reads: quoted scalars and !!str are strings; plain ones follow the YAML core
// schema (null, true/false, integer, float, else string).
enum class ScalarClass { kNull, kBool, kInt, kDouble, kString };
ScalarClass ClassifyScalar(const YAML::Node& node);
ScalarClass ClassifyPlainText(const std::string& text);
// A scalar as a typed parameter value; false (with `error`) for null, a collection or a bad number.
bool ScalarToParamValue(const YAML::Node& node, ParamValue* value, std::string* error);
// A number's text that reads back as the same double (with a '.', or .inf / .nan).
std::string DoubleLiteral(double value);
// The emitter settings every writer assumes (null written as "null").
void ConfigureEmitter(YAML::Emitter* out);
// Emits a parameter value so that it reads back as the same type and value.
void EmitParamValue(const ParamValue& value, YAML::Emitter* out);
// Emits a string, quoted when it would read back as something else.
void EmitString(const std::string& text, YAML::Emitter* out);
// Emits a parsed node in flow style, keeping quoted scalars quoted.
void EmitNode(const YAML::Node& node, YAML::Emitter* out);
// The flow-style YAML text of a node ("[0.97]", "20", "{name: svr}").
std::string NodeToFlowText(const YAML::Node& node);
// 1-based line of a node, 0 when it has none.
int NodeLine(const YAML::Node& node);
// The tuning keys a grid or search space may name: "" when `key` is one, else why not.
std::string CheckTunedKeyName(const std::string& key);

}  // namespace internal
}  // namespace idcal

#endif  // IDCAL_SRC_EXPERIMENT_CONFIG_SCHEMA_H_
