#include "html_format.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "idcal/report/table.h"

namespace idcal {
namespace {

// The replacement character U+FFFD in UTF-8.
constexpr const char* kReplacement = "\xEF\xBF\xBD";

// The length of the valid UTF-8 sequence starting at text[i] (0 when invalid): no overlong
// forms, no surrogates, nothing beyond U+10FFFF.
std::size_t Utf8Length(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(i);
  std::size_t n = 0;
  unsigned long code = 0;
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
    code = c & 0x1F;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    code = c & 0x0F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    code = c & 0x07;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(i + k) & 0x3F);
  }
  if ((n == 3 && (code < 0x800 || (code >= 0xD800 && code <= 0xDFFF))) ||
      (n == 4 && (code < 0x10000 || code > 0x10FFFF))) {
    return 0;
  }
  return n;
}

}  // namespace

std::string EscapeHtml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    switch (c) {
      case '&':
        out += "&amp;";
        ++i;
        continue;
      case '<':
        out += "&lt;";
        ++i;
        continue;
      case '>':
        out += "&gt;";
        ++i;
        continue;
      case '"':
        out += "&quot;";
        ++i;
        continue;
      case '\'':
        out += "&#39;";
        ++i;
        continue;
      default:
        break;
    }
    const unsigned char u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t' && c != '\n') || u == 0x7F) {
      out += kReplacement;
      ++i;
      continue;
    }
    const std::size_t n = Utf8Length(text, i);
    if (n == 0) {
      out += kReplacement;
      ++i;
    } else {
      out.append(text, i, n);
      i += n;
    }
  }
  return out;
}

namespace html {

std::string FormatNumber(double value, Fmt fmt) {
  if (!std::isfinite(value)) return TableCell::Number(value, 0).Display();  // nan, inf, -inf
  switch (fmt) {
    case Fmt::kMm:
      return TableCell::Number(value, 3).Display();
    case Fmt::kRad:
      return TableCell::Number(value, 6).Display();
    case Fmt::kRatio:
      return TableCell::Number(value, 2).Display();
    case Fmt::kP:
      return TableCell::Number(value, 4).Display();
    case Fmt::kPercent:
      return TableCell::Number(100 * value, 1).Display() + " %";
    case Fmt::kInt:
      return TableCell::Number(value, 0).Display();
    case Fmt::kSig: {
      char buffer[64];
      const auto r =
          std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 4);
      return std::string(buffer, r.ptr);
    }
  }
  return "";
}

Fmt FormatOfUnit(const std::string& unit) {
  if (unit == "mm") return Fmt::kMm;
  if (unit == "rad") return Fmt::kRad;
  return Fmt::kSig;
}

const ConfigNode* At(const ConfigNode& root, const std::string& path) {
  const ConfigNode* node = &root;
  if (path.empty()) return node->IsNull() ? nullptr : node;
  for (const std::string& step : SplitKeyPath(path)) {
    if (node->IsMap()) {
      node = node->Find(step);
    } else if (node->IsList()) {
      std::size_t index = 0;
      const auto r = std::from_chars(step.data(), step.data() + step.size(), index);
      if (r.ec != std::errc() || r.ptr != step.data() + step.size() || index >= node->Size()) {
        return nullptr;
      }
      node = &node->At(index);
    } else {
      return nullptr;
    }
    if (node == nullptr || node->IsNull()) return nullptr;
  }
  return node;
}

bool NumberAt(const ConfigNode& root, const std::string& path, double* value) {
  const ConfigNode* node = At(root, path);
  if (node == nullptr || !node->IsScalar() || node->quoted()) return false;
  return ParseNumberText(node->text(), value);
}

std::string TextAt(const ConfigNode& root, const std::string& path) {
  const ConfigNode* node = At(root, path);
  return node != nullptr && node->IsScalar() ? node->text() : "";
}

std::string ListText(const ConfigNode* node) {
  if (node == nullptr) return "";
  if (node->IsScalar()) return node->text();
  std::string out;
  for (const ConfigNode& item : node->items()) {
    if (item.IsScalar()) out += (out.empty() ? "" : ", ") + item.text();
  }
  return out;
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string Join(const std::string& path, std::size_t index) {
  return Join(path, std::to_string(index));
}

namespace {

std::string Span(const std::string& value_text,
                 const std::string& attributes,
                 const std::string& shown) {
  return "<span class=\"v\" data-value=\"" + EscapeHtml(value_text) + "\"" + attributes + ">" +
         EscapeHtml(shown) + "</span>";
}

std::string Missing() { return "<span class=\"na\">\xE2\x80\x94</span>"; }

// value at full precision (%.17g, locale independent).
std::string FullText(double value) {
  char buffer[64];
  const auto r =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 17);
  return std::string(buffer, r.ptr);
}

}  // namespace

std::string NumSpan(const ConfigNode& root,
                    const std::string& src,
                    const std::string& path,
                    Fmt fmt) {
  double value = 0;
  if (!NumberAt(root, path, &value)) return Missing();
  return Span(At(root, path)->text(),
              " data-src=\"" + EscapeHtml(src) + "\" data-key=\"" + EscapeHtml(path) + "\"",
              FormatNumber(value, fmt));
}

std::string CsvSpan(const CsvTable& table, std::size_t row, int column, Fmt fmt) {
  const double value = table.Number(row, column);
  if (std::isnan(value)) return Missing();
  return Span(table.rows[row][static_cast<std::size_t>(column)],
              " data-src=\"" + EscapeHtml(table.name) + "\" data-row=\"" + std::to_string(row + 1) +
                  "\" data-col=\"" + EscapeHtml(table.header[static_cast<std::size_t>(column)]) +
                  "\"",
              FormatNumber(value, fmt));
}

std::string DerivedSpan(double value, Fmt fmt) {
  if (std::isnan(value)) return Missing();
  return Span(FullText(value), "", FormatNumber(value, fmt));
}

std::string MeanStdSpans(const ConfigNode& root,
                         const std::string& src,
                         const std::string& mean,
                         const std::string& std_dev,
                         Fmt fmt) {
  std::string out = NumSpan(root, src, mean, fmt);
  double ignored = 0;
  if (NumberAt(root, std_dev, &ignored)) out += " \xC2\xB1 " + NumSpan(root, src, std_dev, fmt);
  return out;
}

std::string HtmlTable::Render() const {
  if (rows.empty()) return "";
  std::ostringstream s;
  s << "<div class=\"table\"><table"
    << (css_class.empty() ? "" : " class=\"" + EscapeHtml(css_class) + "\"") << ">";
  if (!caption.empty()) s << "<caption>" << EscapeHtml(caption) << "</caption>";
  s << "<thead><tr>";
  for (std::size_t c = 0; c < header.size(); ++c) {
    const bool num = c < numeric.size() && numeric[c];
    s << "<th" << (num ? " class=\"num\"" : "") << ">" << EscapeHtml(header[c]) << "</th>";
  }
  s << "</tr></thead><tbody>";
  for (const std::vector<std::string>& row : rows) {
    s << "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string& cell = row[c];
      if (cell.rfind("<td", 0) == 0 || cell.rfind("<th", 0) == 0) {
        s << cell;
      } else {
        const bool num = c < numeric.size() && numeric[c];
        s << "<td" << (num ? " class=\"num\"" : "") << ">" << cell << "</td>";
      }
    }
    s << "</tr>";
  }
  s << "</tbody></table></div>";
  return s.str();
}

std::string Section(const std::string& id, const std::string& title, const std::string& body) {
  if (body.empty()) return "";
  return "<section id=\"" + EscapeHtml(id) + "\"><h2>" + EscapeHtml(title) + "</h2>" + body +
         "</section>";
}

std::string Note(const std::string& text) {
  return "<p class=\"note\">" + EscapeHtml(text) + "</p>";
}

}  // namespace html
}  // namespace idcal
