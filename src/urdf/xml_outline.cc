#include "xml_outline.h"

#include <algorithm>
#include <cctype>

namespace idcal {
namespace internal {
namespace {

bool IsSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// The five predefined entities; others are left as they are.
std::string DecodeEntities(const std::string& s) {
  static const std::pair<const char*, char> kEntities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    bool replaced = false;
    for (const auto& entity : kEntities) {
      const std::string code = entity.first;
      if (s.compare(i, code.size(), code) == 0) {
        out += entity.second;
        i += code.size() - 1;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += s[i];
  }
  return out;
}

// Walks the text once, keeping the line number of the current position.
class Scanner {
 public:
  explicit Scanner(const std::string& text) : text_(text) {}

  XmlOutline Run() {
    while (pos_ < text_.size() && outline_.error.empty()) {
      if (text_[pos_] != '<') {
        if (!IsSpace(text_[pos_]) && stack_.empty() && root_done_) {
          Fail(line_, "text after the root element");
        }
        Advance(1);
      } else if (StartsWith("<!--")) {
        SkipPast("-->", "comment");
      } else if (StartsWith("<![CDATA[")) {
        SkipPast("]]>", "CDATA section");
      } else if (StartsWith("<?")) {
        SkipPast("?>", "processing instruction");
      } else if (StartsWith("<!")) {
        SkipPast(">", "declaration");
      } else if (StartsWith("</")) {
        EndTag();
      } else {
        StartTag();
      }
    }
    if (outline_.error.empty() && !stack_.empty()) {
      Fail(stack_.back().second, "<" + stack_.back().first + "> is not closed");
    }
    return outline_;
  }

 private:
  bool StartsWith(const char* s) const {
    return text_.compare(pos_, std::char_traits<char>::length(s), s) == 0;
  }

  void Advance(size_t n) {
    for (size_t end = std::min(text_.size(), pos_ + n); pos_ < end; ++pos_) {
      if (text_[pos_] == '\n') ++line_;
    }
  }

  void Fail(int line, const std::string& message) {
    if (!outline_.error.empty()) return;
    outline_.error = message;
    outline_.error_line = line;
  }

  void SkipPast(const std::string& terminator, const std::string& what) {
    const int start_line = line_;
    const size_t end = text_.find(terminator, pos_ + 1);
    if (end == std::string::npos) {
      Fail(start_line, "unterminated " + what);
      pos_ = text_.size();
      return;
    }
    Advance(end + terminator.size() - pos_);
  }

  std::string ReadName() {
    const size_t begin = pos_;
    while (pos_ < text_.size() && !IsSpace(text_[pos_]) && text_[pos_] != '>' &&
           text_[pos_] != '/' && text_[pos_] != '=') {
      ++pos_;
    }
    return text_.substr(begin, pos_ - begin);
  }

  void SkipSpace() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) Advance(1);
  }

  void EndTag() {
    const int line = line_;
    Advance(2);
    const std::string tag = ReadName();
    SkipSpace();
    if (pos_ >= text_.size() || text_[pos_] != '>') {
      Fail(line, "unterminated end tag </" + tag + ">");
      return;
    }
    Advance(1);
    if (stack_.empty()) {
      Fail(line, "</" + tag + "> closes no element");
    } else if (stack_.back().first != tag) {
      // An element further out closes: the innermost one was left open. Otherwise the end tag
      // itself is wrong.
      const bool outer = std::any_of(stack_.begin(), stack_.end(),
                                     [&](const auto& open) { return open.first == tag; });
      if (outer) {
        Fail(stack_.back().second, "<" + stack_.back().first + "> is not closed before </" + tag +
                                       "> on line " + std::to_string(line));
      } else {
        Fail(line, "</" + tag + "> does not match the open <" + stack_.back().first +
                       "> of line " + std::to_string(stack_.back().second));
      }
    } else {
      stack_.pop_back();
      if (stack_.empty()) root_done_ = true;
    }
  }

  void StartTag() {
    const int line = line_;
    Advance(1);
    XmlElementLine element;
    element.tag = ReadName();
    element.line = line;
    if (element.tag.empty()) {
      Fail(line, "'<' does not start a tag");
      return;
    }
    if (stack_.empty() && root_done_) {
      Fail(line, "a second root element <" + element.tag + ">");
      return;
    }
    bool self_closing = false;
    std::string link;  // its link attribute
    while (true) {
      SkipSpace();
      if (pos_ >= text_.size()) {
        Fail(line, "unterminated tag <" + element.tag + ">");
        return;
      }
      if (text_[pos_] == '>') {
        Advance(1);
        break;
      }
      if (StartsWith("/>")) {
        Advance(2);
        self_closing = true;
        break;
      }
      const std::string attribute = ReadName();
      SkipSpace();
      if (attribute.empty() || pos_ >= text_.size() || text_[pos_] != '=') {
        Fail(line_, "malformed attribute in <" + element.tag + ">");
        return;
      }
      Advance(1);
      SkipSpace();
      const char quote = pos_ < text_.size() ? text_[pos_] : '\0';
      const size_t end = quote == '"' || quote == '\'' ? text_.find(quote, pos_ + 1)
                                                       : std::string::npos;
      if (end == std::string::npos) {
        Fail(line_, "unquoted or unterminated attribute '" + attribute + "' in <" + element.tag +
                        ">");
        return;
      }
      if (attribute == "name") {
        element.name = DecodeEntities(text_.substr(pos_ + 1, end - pos_ - 1));
      } else if (attribute == "link") {
        link = DecodeEntities(text_.substr(pos_ + 1, end - pos_ - 1));
      }
      Advance(end + 1 - pos_);
    }
    if (stack_.size() == 1) {
      outline_.elements.push_back(element);
      parent_seen_ = child_seen_ = false;
    } else if (stack_.size() == 2 && !outline_.elements.empty()) {
      XmlElementLine& owner = outline_.elements.back();
      owner.children.emplace_back(element.tag, line);
      // The first <parent> and <child> count (as for urdfdom); a flag each, not a search of the
      // children, keeps this linear in an element with many children.
      if (element.tag == "parent" && !parent_seen_) owner.parent_link = link;
      if (element.tag == "child" && !child_seen_) owner.child_link = link;
      parent_seen_ = parent_seen_ || element.tag == "parent";
      child_seen_ = child_seen_ || element.tag == "child";
    }
    if (self_closing) {
      if (stack_.empty()) root_done_ = true;
    } else {
      stack_.emplace_back(element.tag, line);
    }
  }

  const std::string& text_;
  size_t pos_ = 0;
  int line_ = 1;
  std::vector<std::pair<std::string, int>> stack_;  // open elements: tag, line
  bool root_done_ = false;
  // Whether the newest root child has had a <parent> / <child> element yet.
  bool parent_seen_ = false, child_seen_ = false;
  XmlOutline outline_;
};

}  // namespace

int XmlOutline::Line(const std::string& tag, const std::string& name,
                     const std::string& child_tag) const {
  for (const XmlElementLine& element : elements) {
    if (element.tag != tag || element.name != name) continue;
    for (const auto& child : element.children) {
      if (!child_tag.empty() && child.first == child_tag) return child.second;
    }
    return element.line;
  }
  return 0;
}

std::vector<std::string> XmlOutline::Names(const std::string& tag) const {
  std::vector<std::string> names;
  for (const XmlElementLine& element : elements) {
    if (element.tag == tag) names.push_back(element.name);
  }
  return names;
}

XmlOutline OutlineXml(const std::string& text) { return Scanner(text).Run(); }

}  // namespace internal
}  // namespace idcal
