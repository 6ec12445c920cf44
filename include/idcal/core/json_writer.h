// A small JSON value builder for writing result files (no parsing).
#ifndef IDCAL_CORE_JSON_WRITER_H_
#define IDCAL_CORE_JSON_WRITER_H_

#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace idcal {

// A JSON value: null, bool, number (double), integer, string, array or object. Object keys keep
// their insertion order. Build with the implicit constructors plus Object()/Array(), Set() and
// Push(), then write with Dump().
class JsonValue {
 public:
  enum class Type { kNull, kBool, kNumber, kInteger, kString, kArray, kObject };

  JsonValue() = default;  // null
  JsonValue(std::nullptr_t) {}
  JsonValue(bool value) : type_(Type::kBool), bool_(value) {}
  JsonValue(double value) : type_(Type::kNumber), number_(value) {}
  JsonValue(const char* value) : type_(Type::kString), string_(value) {}
  JsonValue(std::string value) : type_(Type::kString), string_(std::move(value)) {}
  // Any integer type except bool; unsigned values beyond the long long range become numbers.
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  JsonValue(T value) {
    if constexpr (std::is_unsigned_v<T>) {
      if (static_cast<unsigned long long>(value) > static_cast<unsigned long long>(kMaxInteger)) {
        type_ = Type::kNumber;
        number_ = static_cast<double>(value);
        return;
      }
    }
    type_ = Type::kInteger;
    integer_ = static_cast<long long>(value);
  }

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
  // everything on one line. No trailing newline.
  std::string Dump(int indent = 2) const;

  // Inspection, mainly for tests. The As* accessors throw std::logic_error on a type mismatch;
  // AsNumber() accepts integers too.
  Type type() const { return type_; }
  bool IsNull() const { return type_ == Type::kNull; }
  bool AsBool() const;
  double AsNumber() const;
  long long AsInteger() const;
  const std::string& AsString() const;
  // Number of elements of an array or members of an object (0 for other types).
  std::size_t Size() const;
  // Array element; throws std::out_of_range on a bad index.
  const JsonValue& At(std::size_t index) const;
  // Object member by key, or nullptr when absent or when this is not an object.
  const JsonValue* Find(const std::string& key) const;
  // Object keys in insertion order (empty for other types).
  const std::vector<std::string>& Keys() const { return keys_; }

 private:
  static constexpr long long kMaxInteger = 0x7fffffffffffffffLL;

  void DumpTo(std::string& out, int indent, int depth) const;

  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  long long integer_ = 0;
  std::string string_;
  std::vector<std::string> keys_;  // object keys, parallel to items_
  std::vector<JsonValue> items_;   // array elements or object values
};

}  // namespace idcal

#endif  // IDCAL_CORE_JSON_WRITER_H_
