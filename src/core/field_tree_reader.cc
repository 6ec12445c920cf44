// ReadTree: a ConfigNode map into the declared fields, with every problem located.
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <list>

#include "idcal/core/error.h"
#include "idcal/core/fields.h"

namespace idcal {
namespace {

std::string Got(const ConfigNode& node) {
  if (node.IsList()) return "got a list";
  if (node.IsMap()) return "got a map";
  if (node.Classify() == ScalarClass::kNull) return "got null";
  return "got '" + node.text() + "'";
}

class TreeReader final : public FieldVisitor {
 public:
  explicit TreeReader(const TreeReadOptions& options) : options_(options) {}

  void ReadMap(const ConfigNode& map, const std::string& path, const DeclareFn& declare) {
    if (!map.IsMap() && map.Classify() != ScalarClass::kNull) {
      FailAt(options_.file, map, path, "expected a map, " + Got(map));
    }
    frames_.push_back(Frame{&map, path, {}, std::vector<bool>(map.entries().size(), false),
                            nullptr, nullptr});
    declare(this);
    Frame& frame = frames_.back();
    for (size_t i = 0; i < map.entries().size(); ++i) {
      if (frame.seen[i]) continue;
      const ConfigNode::Entry& entry = map.entries()[i];
      const std::string field = Join(frame.path, entry.key);
      Note(field, entry.value, entry.line);
      if (frame.rest_params != nullptr) {
        ParamValue value;
        std::string error;
        if (!entry.value.ToParam(&value, &error)) FailAt(options_.file, entry.value, field, error);
        frame.rest_params->Set(entry.key, value);
      } else if (frame.rest_lists != nullptr) {
        if (!entry.value.IsList()) {
          FailAt(options_.file, entry.value, field, "expected a list, " + Got(entry.value));
        }
        frame.rest_lists->emplace_back(entry.key, entry.value.items());
      } else {
        ConfigNode at = entry.value;
        if (at.line == 0) at.line = entry.line;
        FailAt(options_.file, at, field,
               "unknown key '" + entry.key + "' (valid: " + JoinNames(frame.declared) + ")");
      }
    }
    frames_.pop_back();
  }

  void Visit(const FieldSpec& spec, bool* value) override {
    std::string field;
    const ConfigNode* node = Take(spec, &field);
    if (node == nullptr) return;
    if (!node->IsScalar() || node->Classify() != ScalarClass::kBool) {
      FailAt(options_.file, *node, field, "expected true or false, " + Got(*node));
    }
    *value = node->text()[0] == 't' || node->text()[0] == 'T';
  }

  void Visit(const FieldSpec& spec, int* value) override {
    std::string field;
    const ConfigNode* node = Take(spec, &field);
    if (node == nullptr) return;
    const long long v = Integer(*node, spec, field);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      FailAt(options_.file, *node, field, "integer " + node->text() + " is out of range");
    }
    *value = static_cast<int>(v);
  }

  void Visit(const FieldSpec& spec, uint64_t* value) override {
    std::string field;
    const ConfigNode* node = Take(spec, &field);
    if (node == nullptr) return;
    if (!node->IsScalar() || node->Classify() != ScalarClass::kInt) {
      FailAt(options_.file, *node, field, "expected an integer, " + Got(*node));
    }
    if (node->text()[0] == '-') {
      FieldSpec bounded = spec;
      bounded.kind = FieldKind::kInt;
      if (bounded.lower < 0) bounded.lower = 0;
      FailAt(options_.file, *node, field,
             "value " + node->text() + " is out of bounds: must be " + BoundsText(bounded));
    }
    errno = 0;
    const unsigned long long v = std::strtoull(node->text().c_str(), nullptr, 10);
    if (errno == ERANGE) FailAt(options_.file, *node, field, "integer is out of range");
    CheckNumber(spec, FieldKind::kInt, static_cast<double>(v), *node, field);
    *value = static_cast<uint64_t>(v);
  }

  void Visit(const FieldSpec& spec, double* value) override {
    std::string field;
    const ConfigNode* node = Take(spec, &field);
    if (node == nullptr) return;
    *value = Number(*node, spec, FieldKind::kDouble, field);
  }

  void Visit(const FieldSpec& spec, std::string* value) override {
    std::string field;
    const ConfigNode* node = Take(spec, &field);
    if (node == nullptr) return;
    *value = Name(*node, spec, field);
  }

  void Visit(const FieldSpec& spec, std::vector<double>* value) override {
    ReadList<double>(spec, value, [&](const ConfigNode& item, const std::string& at) {
      return Number(item, spec, FieldKind::kNumberList, at);
    });
  }

  void Visit(const FieldSpec& spec, std::vector<int>* value) override {
    ReadList<int>(spec, value, [&](const ConfigNode& item, const std::string& at) {
      FieldSpec s = spec;
      s.kind = FieldKind::kIntList;
      const long long v = Integer(item, s, at);
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
        FailAt(options_.file, item, at, "integer " + item.text() + " is out of range");
      }
      return static_cast<int>(v);
    });
  }

  void Visit(const FieldSpec& spec, std::vector<std::string>* value) override {
    ReadList<std::string>(spec, value, [&](const ConfigNode& item, const std::string& at) {
      FieldSpec s = spec;
      s.nullable = false;
      return Name(item, s, at);
    });
  }

  void Visit(const FieldSpec& spec, ValueLists* value) override {
    std::string field;
    const ConfigNode* node = Take(spec, &field);
    if (node == nullptr) return;
    value->clear();
    if (node->Classify() == ScalarClass::kNull && !node->IsMap()) return;
    if (!node->IsMap()) FailAt(options_.file, *node, field, "expected a map, " + Got(*node));
    for (const ConfigNode::Entry& entry : node->entries()) {
      const std::string at = field + "." + entry.key;
      Note(at, entry.value, entry.line);
      if (!entry.value.IsList()) {
        FailAt(options_.file, entry.value, at, "expected a list, " + Got(entry.value));
      }
      if (entry.value.items().empty()) FailAt(options_.file, entry.value, at, "needs at least one value");
      value->emplace_back(entry.key, entry.value.items());
    }
  }

  void Section(const FieldSpec& spec, const DeclareFn& declare, const SectionCheck& check) override {
    std::string field;
    const ConfigNode* node = Take(spec, &field);
    if (node == nullptr) return;
    ReadMap(*node, field, declare);
    if (check) {
      const std::string problem = check();
      if (!problem.empty()) FailAt(options_.file, *node, field, problem);
    }
  }

  void SectionList(const FieldSpec& spec, const SectionListAccess& list) override {
    std::string field;
    const ConfigNode* node = Take(spec, &field);
    if (node == nullptr) return;
    if (node->Classify() == ScalarClass::kNull && !node->IsList() && spec.nullable) {
      list.resize(0);
      return;
    }
    if (!node->IsList()) FailAt(options_.file, *node, field, "expected a list, " + Got(*node));
    if (static_cast<int>(node->items().size()) < spec.min_items ||
        (spec.max_items >= 0 && static_cast<int>(node->items().size()) > spec.max_items)) {
      FailAt(options_.file, *node, field, ItemsText(spec, node->items().size()));
    }
    list.resize(node->items().size());
    for (size_t i = 0; i < node->items().size(); ++i) {
      const ConfigNode& item = node->items()[i];
      const std::string at = field + "[" + std::to_string(i) + "]";
      Note(at, item, node->line);
      if (!item.IsMap()) FailAt(options_.file, item, at, "expected a map, " + Got(item));
      ReadMap(item, at, [&](FieldVisitor* v) { list.declare(i, v); });
      if (list.check) {
        const std::string problem = list.check(i);
        if (!problem.empty()) FailAt(options_.file, item, at, problem);
      }
    }
  }

  void Rest(const FieldSpec&, ParamMap* params) override {
    *params = ParamMap();
    frames_.back().rest_params = params;
  }
  void Rest(const FieldSpec&, ValueLists* lists) override {
    lists->clear();
    frames_.back().rest_lists = lists;
  }

 private:
  struct Frame {
    const ConfigNode* map;
    std::string path;
    std::vector<std::string> declared;
    std::vector<bool> seen;
    ParamMap* rest_params;
    ValueLists* rest_lists;
  };

  static std::string Join(const std::string& path, const std::string& name) {
    return path.empty() ? name : path + "." + name;
  }
  static std::string ItemsText(const FieldSpec& spec, size_t got) {
    const std::string count = " (got " + std::to_string(got) + ")";
    if (spec.max_items == spec.min_items) {
      return "needs exactly " + std::to_string(spec.min_items) + " values" +
             (spec.or_empty ? " (or none)" : "") + count;
    }
    if (static_cast<int>(got) < spec.min_items) {
      return spec.min_items == 1 ? "needs at least one entry"
                                 : "needs at least " + std::to_string(spec.min_items) + " entries";
    }
    return "takes at most " + std::to_string(spec.max_items) + " entries" + count;
  }

  void Note(const std::string& field, const ConfigNode& value, int key_line) {
    if (options_.locations == nullptr) return;
    KeyLocation where;
    where.line = value.line > 0 ? value.line : key_line;
    where.origin = value.origin;
    where.origin_path = value.origin_path;
    (*options_.locations)[field] = where;
  }

  // The value of `spec` in the current map (null when absent), marking it seen.
  const ConfigNode* Take(const FieldSpec& spec, std::string* field) {
    Frame& frame = frames_.back();
    frame.declared.push_back(spec.name);
    *field = Join(frame.path, spec.name);
    if (frame.map->IsMap()) {
      const std::vector<ConfigNode::Entry>& entries = frame.map->entries();
      for (size_t i = 0; i < entries.size(); ++i) {
        if (entries[i].key != spec.name) continue;
        frame.seen[i] = true;
        Note(*field, entries[i].value, entries[i].line);
        const ConfigNode& value = entries[i].value;
        if (value.Classify() == ScalarClass::kNull && !value.IsMap() && !value.IsList() &&
            !spec.nullable) {
          // `key: null` (or an empty value) keeps the default, as an absent key does.
          if (spec.required) {
            FailAt(options_.file, *frame.map, frame.path, "missing required key '" + spec.name + "'");
          }
          return nullptr;
        }
        if (value.line == 0 && value.origin.empty() && !value.IsMap() && !value.IsList()) {
          // A scalar without a position (an empty value) is reported at its key.
          located_.push_back(value);
          located_.back().line = entries[i].line;
          return &located_.back();
        }
        return &entries[i].value;
      }
    }
    if (spec.required) {
      FailAt(options_.file, *frame.map, frame.path, "missing required key '" + spec.name + "'");
    }
    return nullptr;
  }

  long long Integer(const ConfigNode& node, const FieldSpec& spec, const std::string& field) {
    if (!node.IsScalar() || node.Classify() != ScalarClass::kInt) {
      FailAt(options_.file, node, field, "expected an integer, " + Got(node));
    }
    errno = 0;
    const long long v = std::strtoll(node.text().c_str(), nullptr, 10);
    if (errno == ERANGE) FailAt(options_.file, node, field, "integer " + node.text() + " is out of range");
    CheckNumber(spec, spec.kind == FieldKind::kIntList ? FieldKind::kIntList : FieldKind::kInt,
                static_cast<double>(v), node, field);
    return v;
  }

  double Number(const ConfigNode& node, const FieldSpec& spec, FieldKind kind,
                const std::string& field) {
    const ScalarClass c = node.Classify();
    if (!node.IsScalar() || (c != ScalarClass::kInt && c != ScalarClass::kDouble)) {
      std::string hint;
      if (node.IsScalar()) {
        std::string t = node.text();
        for (char& ch : t) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.erase(0, 1);
        if (t == "inf" || t == "infinity") hint = " (YAML writes infinity as .inf)";
        if (t == "nan") hint = " (a number is needed here, not NaN)";
      }
      FailAt(options_.file, node, field, "expected a number, " + Got(node) + hint);
    }
    double v = 0;
    ParseNumberText(node.text(), &v);
    if (std::isnan(v)) FailAt(options_.file, node, field, "expected a number, got NaN");
    CheckNumber(spec, kind, v, node, field);
    return v;
  }

  void CheckNumber(const FieldSpec& spec, FieldKind kind, double v, const ConfigNode& node,
                   const std::string& field) {
    FieldSpec s = spec;
    s.kind = kind;
    const std::string problem = CheckBounds(s, v);
    if (!problem.empty()) {
      FailAt(options_.file, node, field, "value " + node.text() + " is out of bounds: " + problem);
    }
  }

  std::string Name(const ConfigNode& node, const FieldSpec& spec, const std::string& field) {
    const bool is_null = node.Classify() == ScalarClass::kNull && !node.IsList() && !node.IsMap();
    if (is_null && spec.nullable) return "";
    if (is_null || !node.IsScalar()) {
      const char* what = spec.path ? "a path" : "a name";
      FailAt(options_.file, node, field, std::string("expected ") + what + ", " + Got(node));
    }
    const std::string problem = CheckName(spec, node.text());
    if (!problem.empty()) FailAt(options_.file, node, field, problem);
    return node.text();
  }

  template <class T, class Fn>
  void ReadList(const FieldSpec& spec, std::vector<T>* value, Fn read_item) {
    std::string field;
    const ConfigNode* node = Take(spec, &field);
    if (node == nullptr) return;
    std::vector<T> out;
    if (node->IsList()) {
      for (size_t i = 0; i < node->items().size(); ++i) {
        ConfigNode item = node->items()[i];
        if (item.line == 0) item.line = node->line;
        out.push_back(read_item(item, field + "[" + std::to_string(i) + "]"));
      }
    } else if (node->Classify() == ScalarClass::kNull && !node->IsMap() && spec.nullable) {
      // null = no entries
    } else if (node->IsScalar()) {
      out.push_back(read_item(*node, field));
    } else {
      FailAt(options_.file, *node, field, "expected a list, " + Got(*node));
    }
    if (!(spec.or_empty && out.empty()) &&
        (static_cast<int>(out.size()) < spec.min_items ||
         (spec.max_items >= 0 && static_cast<int>(out.size()) > spec.max_items))) {
      FailAt(options_.file, *node, field, ItemsText(spec, out.size()));
    }
    *value = std::move(out);
  }

  const TreeReadOptions& options_;
  std::vector<Frame> frames_;
  std::list<ConfigNode> located_;  // stable addresses
};

}  // namespace

void FailAt(const std::string& file, const ConfigNode& node, const std::string& field,
            const std::string& message) {
  KeyLocation where;
  where.line = node.line;
  where.origin = node.origin;
  where.origin_path = node.origin_path;
  FailAt(file, where, field, message);
}

void FailAt(const std::string& file, const KeyLocation& where, const std::string& field,
            const std::string& message) {
  if (!where.origin.empty()) {
    const bool same = field == where.origin_path || where.origin_path.empty();
    throw InputError(file, 0, where.origin, same ? message : field + ": " + message);
  }
  throw InputError(file, where.line, field, message);
}

void ReadTree(const ConfigNode& map, const DeclareFn& declare, const TreeReadOptions& options) {
  TreeReader reader(options);
  reader.ReadMap(map, options.prefix, declare);
}

}  // namespace idcal
