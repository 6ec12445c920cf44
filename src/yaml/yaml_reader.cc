#include "idcal/yaml/yaml_reader.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "idcal/core/error.h"
#include "idcal/core/input_limits.h"

namespace idcal {
namespace {

int LineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line < 0 ? 0 : mark.line + 1;
}

class Converter {
 public:
  Converter(const std::string& source, const YamlLimits& limits)
      : source_(source), limits_(limits) {}

  // `path` is the key path of the node ("ablation.axes[0].values"), named in limit errors.
  ConfigNode Convert(const YAML::Node& node, int depth, int fallback_line, const std::string& path) {
    const int line = LineOf(node) > 0 ? LineOf(node) : fallback_line;
    if (++nodes_ > limits_.max_nodes) {
      throw InputError(source_, line, path,
                       "the document expands to more than " + std::to_string(limits_.max_nodes) +
                           " values (alias expansion?); refusing to read it");
    }
    if (depth > limits_.max_depth) {
      throw InputError(source_, line, path,
                       "nesting deeper than " + std::to_string(limits_.max_depth) + " levels");
    }
    switch (node.Type()) {
      case YAML::NodeType::Undefined:
      case YAML::NodeType::Null:
        return ConfigNode::Null(line);
      case YAML::NodeType::Scalar: {
        const std::string& text = node.Scalar();
        if (static_cast<long long>(text.size()) > limits_.max_scalar_bytes) {
          throw InputError(source_, line, path,
                           "a value of " + std::to_string(text.size()) + " bytes (limit " +
                               std::to_string(limits_.max_scalar_bytes) + ")");
        }
        const std::string& tag = node.Tag();
        const bool quoted = tag == "!" || tag == "tag:yaml.org,2002:str";
        // An empty plain scalar only arises with a tag and no value ("!55", a typo for 55): it is
        // read as null, as an untagged empty value is (found by fuzz_config and fuzz_yaml: it
        // was kept as an empty scalar that the resolved config wrote as nothing).
        if (text.empty() && !quoted) return ConfigNode::Null(line);
        return ConfigNode::Scalar(text, quoted, line);
      }
      case YAML::NodeType::Sequence: {
        if (static_cast<long long>(node.size()) > limits_.max_list_items) {
          throw InputError(source_, line, path,
                           "a list of " + std::to_string(node.size()) + " entries (limit " +
                               std::to_string(limits_.max_list_items) + ")");
        }
        ConfigNode list = ConfigNode::List(line);
        int index = 0;
        for (const YAML::Node& item : node) {
          list.Push(Convert(item, depth + 1, line, path + "[" + std::to_string(index++) + "]"));
        }
        return list;
      }
      case YAML::NodeType::Map: {
        ConfigNode map = ConfigNode::Map(line);
        std::set<std::string> seen;
        for (auto it = node.begin(); it != node.end(); ++it) {
          const int key_line = LineOf(it->first) > 0 ? LineOf(it->first) : line;
          if (!it->first.IsScalar()) {
            throw InputError(source_, key_line, path, "a key must be a name, not a list or map");
          }
          const std::string key = it->first.Scalar();
          if (!seen.insert(key).second) {
            throw InputError(source_, key_line, path.empty() ? key : path + "." + key,
                             "key given twice");
          }
          ConfigNode value =
              Convert(it->second, depth + 1, key_line, path.empty() ? key : path + "." + key);
          if (value.IsNull()) value.line = key_line;  // an empty value's mark is the next token's
          map.entries().push_back(ConfigNode::Entry{key, key_line, std::move(value)});
        }
        return map;
      }
    }
    return ConfigNode::Null(line);
  }

 private:
  const std::string& source_;
  const YamlLimits& limits_;
  long long nodes_ = 0;
};

}  // namespace

ConfigNode ParseYaml(const std::string& text, const std::string& source, const YamlLimits& limits) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line < 0 ? 0 : e.mark.line + 1, "",
                     "YAML syntax error: " + e.msg);
  }
  try {
    return Converter(source, limits).Convert(root, 0, 1, "");
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line < 0 ? 0 : e.mark.line + 1, "", e.msg);
  }
}

ConfigNode ReadYamlFile(const std::string& path, const YamlLimits& limits) {
  return ParseYaml(ReadTextFile(path, kMaxTextFileBytes, "YAML file"), path, limits);
}

}  // namespace idcal
