// Helpers shared by the libFuzzer targets in this directory.
//
// The rule every target follows: idcal::InputError is the one exception that means "bad input,
// reported with a message" (the CLI turns it into exit status 2), so it is the only one caught.
// Anything else — another exception, a sanitizer report, an assertion, a hang — reaches libFuzzer
// and is a finding. A caught InputError must carry a message.
//
// Round-trip checks documented by the headers (a parsed tree written back reads back equal,
// FormatPoseCsv reads back to the same numbers, ...) are "oracles": when one fails the target
// prints what differs and aborts. IDCAL_FUZZ_NO_ORACLES=1 in the environment turns them off (to
// look for crashes past a known oracle finding).
#ifndef IDCAL_FUZZ_FUZZ_SUPPORT_H_
#define IDCAL_FUZZ_FUZZ_SUPPORT_H_

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "idcal/core/config_node.h"
#include "idcal/core/error.h"

namespace idcal_fuzz {

inline std::string AsString(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The text before and after the first `separator` (found = false: all of it is `first`).
struct Split {
  std::string first;
  std::string second;
  bool found = false;
};
inline Split SplitAt(const std::string& text, const std::string& separator) {
  Split out;
  const size_t at = text.find(separator);
  if (at == std::string::npos) {
    out.first = text;
    return out;
  }
  out.first = text.substr(0, at);
  out.second = text.substr(at + separator.size());
  out.found = true;
  return out;
}

[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "\n==idcal-fuzz== FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// An InputError must say what is wrong.
inline void CheckReported(const idcal::InputError& e) {
  if (std::string(e.what()).empty() || e.message().empty()) {
    Finding("InputError without a message (file '" + e.file() + "', line " +
            std::to_string(e.line()) + ", field '" + e.field() + "')");
  }
}

inline bool OraclesOn() {
  static const bool on = [] {
    const char* v = std::getenv("IDCAL_FUZZ_NO_ORACLES");
    return v == nullptr || std::string(v) != "1";
  }();
  return on;
}

inline std::string Quoted(const std::string& text, size_t max_bytes = 200) {
  std::string out = "\"";
  for (size_t i = 0; i < text.size() && i < max_bytes; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char b[8];
      std::snprintf(b, sizeof(b), "\\x%02x", c);
      out += b;
    }
  }
  if (text.size() > max_bytes) out += "...";
  return out + "\"";
}

// Bitwise equality of two doubles, NaN equal to NaN.
inline bool SameNumber(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}

// "" when the two trees hold the same values: the same node types, map keys in the same order,
// scalars with the same text and the same class (a quoted scalar is a string; whether a string
// was written with quotes does not matter), numbers by value (2.5e-3 may come back as 0.0025).
// Else where they first differ.
inline std::string TreeDifference(const idcal::ConfigNode& a, const idcal::ConfigNode& b,
                                  const std::string& path = "$") {
  using idcal::ConfigNode;
  // A plain scalar that reads as null (e.g. the empty scalar of "key: !") is a null.
  const auto is_null = [](const ConfigNode& n) {
    return n.IsNull() || (n.IsScalar() && !n.quoted() && n.Classify() == idcal::ScalarClass::kNull);
  };
  if (is_null(a) && is_null(b)) return "";
  if (a.type() != b.type()) {
    return path + ": node type " + std::to_string(static_cast<int>(a.type())) + " vs " +
           std::to_string(static_cast<int>(b.type()));
  }
  switch (a.type()) {
    case ConfigNode::Type::kNull:
      return "";
    case ConfigNode::Type::kScalar: {
      // Numbers may be rewritten in another form (2.5e-3 as 0.0025): compared by value.
      const idcal::ScalarClass ca = a.Classify(), cb = b.Classify();
      const bool numbers = (ca == idcal::ScalarClass::kInt || ca == idcal::ScalarClass::kDouble) &&
                           (cb == idcal::ScalarClass::kInt || cb == idcal::ScalarClass::kDouble);
      if (numbers && !(ca == idcal::ScalarClass::kInt && cb == idcal::ScalarClass::kInt)) {
        double va = 0, vb = 0;
        if (!idcal::ParseNumberText(a.text(), &va) || !idcal::ParseNumberText(b.text(), &vb) ||
            !SameNumber(va, vb)) {
          return path + ": number " + Quoted(a.text()) + " vs " + Quoted(b.text());
        }
        return "";
      }
      if (a.text() != b.text()) return path + ": text " + Quoted(a.text()) + " vs " + Quoted(b.text());
      if (a.Classify() != b.Classify()) {
        return path + ": scalar " + Quoted(a.text()) + " class " +
               std::to_string(static_cast<int>(a.Classify())) + " vs " +
               std::to_string(static_cast<int>(b.Classify()));
      }
      return "";
    }
    case ConfigNode::Type::kList:
      if (a.items().size() != b.items().size()) {
        return path + ": " + std::to_string(a.items().size()) + " vs " +
               std::to_string(b.items().size()) + " items";
      }
      for (size_t i = 0; i < a.items().size(); ++i) {
        std::string d = TreeDifference(a.items()[i], b.items()[i], path + "[" + std::to_string(i) + "]");
        if (!d.empty()) return d;
      }
      return "";
    case ConfigNode::Type::kMap:
      if (a.entries().size() != b.entries().size()) {
        return path + ": " + std::to_string(a.entries().size()) + " vs " +
               std::to_string(b.entries().size()) + " entries";
      }
      for (size_t i = 0; i < a.entries().size(); ++i) {
        const auto& ea = a.entries()[i];
        const auto& eb = b.entries()[i];
        if (ea.key != eb.key) return path + ": key " + Quoted(ea.key) + " vs " + Quoted(eb.key);
        std::string d = TreeDifference(ea.value, eb.value, path + "." + ea.key);
        if (!d.empty()) return d;
      }
      return "";
  }
  return "";
}

template <typename Matrix>
std::string MatrixDifference(const Matrix& a, const Matrix& b, const std::string& what) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return what + ": " + std::to_string(a.rows()) + "x" + std::to_string(a.cols()) + " vs " +
           std::to_string(b.rows()) + "x" + std::to_string(b.cols());
  }
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      if (!SameNumber(a(i, j), b(i, j))) {
        char buf[160];
        std::snprintf(buf, sizeof(buf), "(%ld, %ld): %.17g vs %.17g", static_cast<long>(i),
                      static_cast<long>(j), a(i, j), b(i, j));
        return what + buf;
      }
    }
  }
  return "";
}

inline bool WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  out.close();
  return static_cast<bool>(out);
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace idcal_fuzz

#endif  // IDCAL_FUZZ_FUZZ_SUPPORT_H_
