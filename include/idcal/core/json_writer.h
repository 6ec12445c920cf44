// Result files as JSON: JsonValue builds a ConfigNode (config_node.h), the one value tree that
// configs, bundles and results share, with typed constructors, and writes it as JSON.
#ifndef IDCAL_CORE_JSON_WRITER_H_
#define IDCAL_CORE_JSON_WRITER_H_

#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "idcal/core/config_node.h"

namespace idcal {

// A JSON value: null, bool, number (double), integer, string, array or object; a ConfigNode
// whose scalars are typed by their text (doubles as DoubleLiteral, so 3.0 stays a number and 3 an
// integer; strings quoted). Object keys keep their insertion order. Build with the implicit
// constructors plus Object()/Array(), Set() and Push(), then write with Dump(); read back with
// the ConfigNode accessors (Find, AsNumber, ...). Adds no member to ConfigNode: a JsonValue is
// stored and passed as the ConfigNode it is.
class JsonValue : public ConfigNode {
 public:
  enum class Type { kNull, kBool, kNumber, kInteger, kString, kArray, kObject };

  JsonValue() = default;  // null
  JsonValue(std::nullptr_t) {}
  JsonValue(bool value) : ConfigNode(Scalar(value ? "true" : "false")) {}
  JsonValue(double value) : ConfigNode(Scalar(DoubleLiteral(value))) {}
  JsonValue(const char* value) : ConfigNode(Scalar(value, /*quoted=*/true)) {}
  JsonValue(std::string value) : ConfigNode(Scalar(std::move(value), /*quoted=*/true)) {}
  // Any integer type except bool; unsigned values beyond the long long range become numbers.
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  JsonValue(T value) {
    if constexpr (std::is_unsigned_v<T>) {
      if (static_cast<unsigned long long>(value) > static_cast<unsigned long long>(kMaxInteger)) {
        *this = JsonValue(static_cast<double>(value));
        return;
      }
    }
    static_cast<ConfigNode&>(*this) = Scalar(std::to_string(static_cast<long long>(value)));
  }
  // A tree made elsewhere (a config's, a bundle's), written as it reads.
  explicit JsonValue(ConfigNode node) : ConfigNode(std::move(node)) {}

  static JsonValue Object();
  static JsonValue Array();
  // An array of numbers.
  static JsonValue NumberArray(const std::vector<double>& values);

  // Sets key in an object (replacing an existing value in place); returns *this. Throws
  // std::logic_error when this is not an object.
  JsonValue& Set(const std::string& key, JsonValue value);
  // Appends to an array; returns *this. Throws std::logic_error when this is not an array.
  JsonValue& Push(JsonValue value);

  // Writes the value. indent > 0 pretty-prints with that many spaces per level; indent <= 0 writes
  // everything on one line. No trailing newline. Doubles in the shortest of %.15g, %.16g, %.17g
  // that reads back the same; non-finite numbers as null.
  std::string Dump(int indent = 2) const;

  // The JSON type (ConfigNode::type() is the tree's node kind).
  Type type() const;
  // Object keys in insertion order (empty for other types).
  std::vector<std::string> Keys() const;

 private:
  static constexpr long long kMaxInteger = 0x7fffffffffffffffLL;
};

}  // namespace idcal

#endif  // IDCAL_CORE_JSON_WRITER_H_
