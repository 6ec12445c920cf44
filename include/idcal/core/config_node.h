// A configuration value tree, independent of the file format: null, a scalar (its text), a list or
// a map (ordered keys), each node with the line it came from. YAML configs (read with yaml-cpp in
// idcal::experiment), JSON model bundles (ParseJson) and command-line overrides all become
// ConfigNode trees, and every options struct is read from and written to one through its field
// declarations (fields.h), so that parsing, validation and serialisation share one code path.
//
// Scalars keep their text. How a scalar reads follows the YAML 1.2 core schema: a quoted scalar is
// always a string; a plain one is null (empty, ~, null), a bool (true / false, any case form
// YAML allows), an integer ([-+]?[0-9]+), a float ([-+]?(.d+|d+(.d*)?)([eE][-+]?d+)?, .inf,
// -.inf, .nan) or otherwise a string.
#ifndef IDCAL_CORE_CONFIG_NODE_H_
#define IDCAL_CORE_CONFIG_NODE_H_

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "idcal/core/params.h"

namespace idcal {

enum class ScalarClass { kNull, kBool, kInt, kDouble, kString };

// How a plain (unquoted) scalar's text reads.
ScalarClass ClassifyPlainText(const std::string& text);
// A number literal of the core schema: +-inf and nan included. False for anything else.
bool ParseNumberText(const std::string& text, double* value);
// The shortest text that reads back as the same double, always with a '.', 'e' or as
// .inf / -.inf / .nan (so that it never reads as an integer): 0.1, 1.0, 1e-06, .inf.
std::string DoubleLiteral(double value);

class ConfigNode {
 public:
  enum class Type { kNull, kScalar, kList, kMap };
  struct Entry;

  ConfigNode() = default;  // null
  static ConfigNode Null(int line = 0);
  // A scalar. `quoted` marks text that must read as a string whatever it looks like.
  static ConfigNode Scalar(std::string text, bool quoted = false, int line = 0);
  // A string scalar, quoted only when its plain form would read as something else.
  static ConfigNode String(const std::string& text, int line = 0);
  static ConfigNode List(int line = 0);
  static ConfigNode Map(int line = 0);
  // A scalar that reads back as the same typed value.
  static ConfigNode FromParam(const ParamValue& value, int line = 0);

  Type type() const { return type_; }
  bool IsNull() const { return type_ == Type::kNull; }
  bool IsScalar() const { return type_ == Type::kScalar; }
  bool IsList() const { return type_ == Type::kList; }
  bool IsMap() const { return type_ == Type::kMap; }

  // Scalars.
  const std::string& text() const { return text_; }
  bool quoted() const { return quoted_; }
  // How this node reads (kNull for null nodes; kString for quoted scalars; collections kString).
  ScalarClass Classify() const;
  // The scalar as a typed parameter value; false with a reason for null, collections or an
  // integer out of range.
  bool ToParam(ParamValue* value, std::string* error) const;
  // Typed reads (std::logic_error when the node is not a scalar of that kind): a bool, an
  // integer, a number (integers too), a string (a quoted scalar or plain text that reads as one).
  bool AsBool() const;
  long long AsInteger() const;
  double AsNumber() const;
  const std::string& AsString() const;
  // Elements of a list or members of a map (0 for other nodes).
  std::size_t Size() const;
  // A list's element; std::out_of_range on a bad index or a node that is not a list.
  const ConfigNode& At(std::size_t index) const;

  // Lists.
  const std::vector<ConfigNode>& items() const { return items_; }
  std::vector<ConfigNode>& items() { return items_; }
  ConfigNode& Push(ConfigNode item);

  // Maps, in document order.
  const std::vector<Entry>& entries() const { return entries_; }
  std::vector<Entry>& entries() { return entries_; }
  const ConfigNode* Find(const std::string& key) const;
  ConfigNode* Find(const std::string& key);
  // Replaces the value of `key` in place, or appends it.
  ConfigNode& Set(const std::string& key, ConfigNode value, int key_line = 0);
  bool Remove(const std::string& key);

  // Number of nodes in this tree (this one included).
  long long CountNodes() const;

  // 1-based line of the node in its source (0 = unknown).
  int line = 0;
  // Set on every node of a command-line override: how the override is shown in messages
  // ("--set diffusion.mu", "--loss") and the dotted config path it replaced.
  std::string origin;
  std::string origin_path;
  // Marks this node and every node below it as coming from an override.
  void SetOrigin(const std::string& display, const std::string& path);

 private:
  Type type_ = Type::kNull;
  std::string text_;
  bool quoted_ = false;
  std::vector<ConfigNode> items_;
  std::vector<Entry> entries_;
};

struct ConfigNode::Entry {
  std::string key;
  int line = 0;  // line of the key
  ConfigNode value;
};

// "a.b.c" -> {"a", "b", "c"} (empty parts kept, so "a..b" is rejected by the lookups).
std::vector<std::string> SplitKeyPath(const std::string& path);
// Sets root[s0][s1]...[sn] = value, replacing any non-map on the way by a map (carrying the
// value's origin).
void SetPath(ConfigNode* root, const std::vector<std::string>& segments, ConfigNode value);
// The same for a dotted path ("a.b.c").
void SetPath(ConfigNode* root, const std::string& path, ConfigNode value);

// The tree as YAML text: maps in block style below the top level down to `block_depth` levels
// (0 = the top-level map only), lists of maps at those levels one entry a line ("- {k: v}"),
// everything deeper and every other list in flow style ([a, b], {k: v}); strings quoted when they
// would read as something else. Reads back to an equal tree.
std::string ToYamlText(const ConfigNode& node, int block_depth = 1);
// One value in YAML flow style ("[0.97]", "20", "{name: svr}").
std::string ToFlowYamlText(const ConfigNode& node);
// The tree as JSON (pretty-printed with `indent` spaces; 0 = one line). Unquoted scalars that read
// as null, bools or numbers are written as such (non-finite numbers as the strings "inf", "-inf",
// "nan"), everything else as strings.
std::string ToJsonText(const ConfigNode& node, int indent = 2);

}  // namespace idcal

#endif  // IDCAL_CORE_CONFIG_NODE_H_
