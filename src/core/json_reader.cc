#include "idcal/core/json_reader.h"

#include <fstream>
#include <sstream>

#include "idcal/core/error.h"
#include "idcal/core/input_limits.h"

namespace idcal {
namespace {

class JsonParser {
 public:
  JsonParser(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  ConfigNode ParseDocument() {
    SkipSpace();
    ConfigNode root = ParseValue(0);
    SkipSpace();
    if (pos_ < text_.size()) Fail("unexpected content after the value");
    return root;
  }

 private:
  [[noreturn]] void Fail(const std::string& message) const {
    throw InputError(source_, line_, "", "JSON syntax error: " + message);
  }

  void SkipSpace() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
      } else if (c != ' ' && c != '\t' && c != '\r') {
        return;
      }
      ++pos_;
    }
  }

  bool Consume(const char* word) {
    const std::string w(word);
    if (text_.compare(pos_, w.size(), w) != 0) return false;
    pos_ += w.size();
    return true;
  }

  ConfigNode ParseValue(int depth) {
    if (depth > kMaxJsonDepth) Fail("nesting deeper than " + std::to_string(kMaxJsonDepth));
    if (pos_ >= text_.size()) Fail("unexpected end of input");
    const int line = line_;
    const char c = text_[pos_];
    if (c == '{') return ParseObject(depth);
    if (c == '[') return ParseArray(depth);
    if (c == '"') return ConfigNode::Scalar(ParseString(), /*quoted=*/true, line);
    if (Consume("true")) return ConfigNode::Scalar("true", false, line);
    if (Consume("false")) return ConfigNode::Scalar("false", false, line);
    if (Consume("null")) return ConfigNode::Null(line);
    if (c == '-' || (c >= '0' && c <= '9')) return ConfigNode::Scalar(ParseNumber(), false, line);
    Fail(std::string("unexpected character '") + c + "'");
  }

  ConfigNode ParseObject(int depth) {
    ConfigNode node = ConfigNode::Map(line_);
    ++pos_;  // {
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == '}') {
      ++pos_;
      return node;
    }
    for (;;) {
      SkipSpace();
      if (pos_ >= text_.size() || text_[pos_] != '"') Fail("expected a key string");
      const int key_line = line_;
      std::string key = ParseString();
      if (node.Find(key) != nullptr) Fail("key \"" + key + "\" given twice");
      SkipSpace();
      if (pos_ >= text_.size() || text_[pos_] != ':') Fail("expected ':' after a key");
      ++pos_;
      SkipSpace();
      node.entries().push_back(ConfigNode::Entry{std::move(key), key_line, ParseValue(depth + 1)});
      SkipSpace();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < text_.size() && text_[pos_] == '}') {
        ++pos_;
        return node;
      }
      Fail("expected ',' or '}' in an object");
    }
  }

  ConfigNode ParseArray(int depth) {
    ConfigNode node = ConfigNode::List(line_);
    ++pos_;  // [
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == ']') {
      ++pos_;
      return node;
    }
    for (;;) {
      SkipSpace();
      node.Push(ParseValue(depth + 1));
      SkipSpace();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < text_.size() && text_[pos_] == ']') {
        ++pos_;
        return node;
      }
      Fail("expected ',' or ']' in an array");
    }
  }

  static void AppendUtf8(unsigned code, std::string* out) {
    if (code < 0x80) {
      *out += static_cast<char>(code);
    } else if (code < 0x800) {
      *out += static_cast<char>(0xC0 | (code >> 6));
      *out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
      *out += static_cast<char>(0xE0 | (code >> 12));
      *out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      *out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
      *out += static_cast<char>(0xF0 | (code >> 18));
      *out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
      *out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      *out += static_cast<char>(0x80 | (code & 0x3F));
    }
  }

  unsigned ParseHex4() {
    if (pos_ + 4 > text_.size()) Fail("truncated \\u escape");
    unsigned code = 0;
    for (int k = 0; k < 4; ++k) {
      const char h = text_[pos_++];
      code <<= 4;
      if (h >= '0' && h <= '9') {
        code |= static_cast<unsigned>(h - '0');
      } else if (h >= 'a' && h <= 'f') {
        code |= static_cast<unsigned>(h - 'a' + 10);
      } else if (h >= 'A' && h <= 'F') {
        code |= static_cast<unsigned>(h - 'A' + 10);
      } else {
        Fail("bad \\u escape");
      }
    }
    return code;
  }

  std::string ParseString() {
    ++pos_;  // "
    std::string out;
    while (pos_ < text_.size()) {
      const unsigned char c = static_cast<unsigned char>(text_[pos_++]);
      if (c == '"') return out;
      if (c < 0x20) Fail("control character in a string");
      if (c != '\\') {
        out += static_cast<char>(c);
        continue;
      }
      if (pos_ >= text_.size()) break;
      const char e = text_[pos_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned code = ParseHex4();
          if (code >= 0xD800 && code <= 0xDBFF) {
            if (!Consume("\\u")) Fail("unpaired surrogate in \\u escape");
            const unsigned low = ParseHex4();
            if (low < 0xDC00 || low > 0xDFFF) Fail("unpaired surrogate in \\u escape");
            code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
          } else if (code >= 0xDC00 && code <= 0xDFFF) {
            Fail("unpaired surrogate in \\u escape");
          }
          AppendUtf8(code, &out);
          break;
        }
        default:
          Fail(std::string("bad escape '\\") + e + "'");
      }
    }
    Fail("unterminated string");
  }

  std::string ParseNumber() {
    const size_t begin = pos_;
    if (text_[pos_] == '-') ++pos_;
    const auto digits = [this] {
      const size_t start = pos_;
      while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_;
      return pos_ - start;
    };
    if (pos_ < text_.size() && text_[pos_] == '0') {
      ++pos_;
    } else if (digits() == 0) {
      Fail("bad number");
    }
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      if (digits() == 0) Fail("bad number: no digits after '.'");
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (digits() == 0) Fail("bad number: no exponent digits");
    }
    return text_.substr(begin, pos_ - begin);
  }

  const std::string& text_;
  const std::string& source_;
  size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

ConfigNode ParseJson(const std::string& text, const std::string& source) {
  return JsonParser(text, source).ParseDocument();
}

ConfigNode ReadJsonFile(const std::string& path) {
  return ParseJson(ReadTextFile(path, kMaxTextFileBytes, "JSON file"), path);
}

}  // namespace idcal
