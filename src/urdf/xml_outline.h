// A line-numbered outline of an XML text: the elements directly inside its root element (tag,
// name attribute, line, and the tags and lines of their own children) and the first structural
// error. urdfdom reports no line numbers; the outline lets its errors point at the <link> or
// <joint> they are about. Internal to the urdf library.
#ifndef IDCAL_SRC_URDF_XML_OUTLINE_H_
#define IDCAL_SRC_URDF_XML_OUTLINE_H_

#include <string>
#include <utility>
#include <vector>

namespace idcal {
namespace internal {

struct XmlElementLine {
  std::string tag;   // "link", "joint", ...
  std::string name;  // its name attribute ("" when it has none)
  int line = 0;      // 1-based line of its '<'
  // Its child elements: tag and line, in file order.
  std::vector<std::pair<std::string, int>> children;
  // The link attributes of its first <parent> and <child> elements ("" when none): a joint's.
  std::string parent_link, child_link;
};

struct XmlOutline {
  std::vector<XmlElementLine> elements;  // the root's children, in file order
  // The first structural problem (an unclosed or mismatched tag, an unterminated comment or
  // attribute, text after the root), "" if none was seen, and its line.
  std::string error;
  int error_line = 0;

  // Line of the first root child <tag name="name">, or 0. With `child_tag`, the line of that
  // element's first <child_tag> if it has one (else the element's own line).
  int Line(const std::string& tag, const std::string& name,
           const std::string& child_tag = "") const;
  // Name attributes of the root children with this tag, in file order.
  std::vector<std::string> Names(const std::string& tag) const;
};

// Scans `text` (no validation beyond tag nesting; comments, CDATA, processing instructions and
// the DOCTYPE are skipped).
XmlOutline OutlineXml(const std::string& text);

}  // namespace internal
}  // namespace idcal

#endif  // IDCAL_SRC_URDF_XML_OUTLINE_H_
