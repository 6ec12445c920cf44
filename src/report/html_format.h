// The building blocks of the HTML report's sections: looking values up in the parsed files,
// number cells that carry the file's text of the number (data-value, data-src, data-key), tables
// and sections. Internal to the report.
#ifndef IDCAL_SRC_REPORT_HTML_FORMAT_H_
#define IDCAL_SRC_REPORT_HTML_FORMAT_H_

#include <cstddef>
#include <string>
#include <vector>

#include "idcal/core/config_node.h"
#include "idcal/report/html_report.h"

namespace idcal {
namespace html {

// How a number is shown.
enum class Fmt {
  kMm,       // 3 decimals (mm, and other lengths and errors in mm)
  kRad,      // 6 decimals
  kRatio,    // 2 decimals (delta / std-dev, correlations)
  kP,        // 4 decimals (p-values)
  kPercent,  // a share in [0, 1] as a percentage with 1 decimal
  kInt,      // rounded to an integer
  kSig,      // 4 significant digits
};

// The display text of value.
std::string FormatNumber(double value, Fmt fmt);
// The format of a parameter's values by its unit: mm -> kMm, rad -> kRad, others kSig.
Fmt FormatOfUnit(const std::string& unit);

// The node at a dotted path ("calibration.0.held_out.test.mean_mm": map keys, list indices);
// nullptr when a step is missing or the node is null.
const ConfigNode* At(const ConfigNode& root, const std::string& path);
// The scalar at path as a number; false when absent or not a number.
bool NumberAt(const ConfigNode& root, const std::string& path, double* value);
// The scalar at path as text ("" when absent or not a scalar).
std::string TextAt(const ConfigNode& root, const std::string& path);
// The scalars of a list (or a scalar itself) joined with ", "; "" for nullptr.
std::string ListText(const ConfigNode* node);
// Joins a path and a key or index: Join("a.b", "c") = "a.b.c"; Join("", "c") = "c".
std::string Join(const std::string& path, const std::string& key);
std::string Join(const std::string& path, std::size_t index);

// A number from a file: <span class="v" data-value="TEXT" data-src="SRC" data-key="PATH">shown
// </span>, or an em dash (class "na") when the path holds no number.
std::string NumSpan(const ConfigNode& root,
                    const std::string& src,
                    const std::string& path,
                    Fmt fmt);
// The same cell of a CSV table (data-row 1-based, data-col the header).
std::string CsvSpan(const CsvTable& table, std::size_t row, int column, Fmt fmt);
// A number computed for the page: data-value only (at full precision).
std::string DerivedSpan(double value, Fmt fmt);
// "mean ± std" of two paths (the std one omitted when absent).
std::string MeanStdSpans(const ConfigNode& root,
                         const std::string& src,
                         const std::string& mean,
                         const std::string& std_dev,
                         Fmt fmt);

// A table: header cells and rows of cell HTML (already escaped). Cells starting with "<td" or
// "<th" are taken as they are; others are wrapped in <td>, with class "num" when `numeric[c]`.
struct HtmlTable {
  std::string caption;
  std::vector<std::string> header;  // plain text (escaped here)
  std::vector<bool> numeric;        // per column; missing entries = text
  std::vector<std::vector<std::string>> rows;
  std::string css_class;
  std::string Render() const;  // "" without rows
};

// <section id="ID"><h2>TITLE</h2>BODY</section>; "" when body is empty.
std::string Section(const std::string& id, const std::string& title, const std::string& body);
// <p class="note">TEXT</p> (text escaped).
std::string Note(const std::string& text);

}  // namespace html
}  // namespace idcal

#endif  // IDCAL_SRC_REPORT_HTML_FORMAT_H_
