#include "idcal/report/table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "idcal/core/run_directory.h"

namespace idcal {
namespace {

// The plus-minus sign (U+00B1) in UTF-8.
constexpr const char* kPlusMinus = "\xC2\xB1";

// value with a fixed number of decimals, independent of the C locale; "-0.00" becomes "0.00".
std::string FormatFixed(double value, int decimals) {
  if (std::isnan(value)) return "nan";  // never "-nan"
  char buffer[400];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, decimals);
  if (result.ec != std::errc()) return "overflow";
  std::string text(buffer, result.ptr);
  if (text.size() > 1 && text[0] == '-' && text.find_first_not_of("0.", 1) == std::string::npos) {
    text.erase(0, 1);
  }
  return text;
}

// value at full precision (like printf's %.17g), independent of the C locale.
std::string FormatFull(double value) {
  if (std::isnan(value)) return "nan";  // never "-nan"
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 17);
  return std::string(buffer, result.ptr);
}

// Reads back a number written by FormatFixed (locale independent, unlike std::stod).
double ParseNumber(const std::string& text) {
  double value = std::nan("");
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

// The number of code points in a UTF-8 string (for padding Markdown columns).
std::size_t DisplayWidth(const std::string& text) {
  std::size_t width = 0;
  for (unsigned char c : text) {
    if ((c & 0xC0) != 0x80) ++width;
  }
  return width;
}

// Pads text with spaces to width, on the right for left alignment and on the left otherwise.
std::string Pad(const std::string& text, std::size_t width, ColumnAlign align) {
  const std::size_t current = DisplayWidth(text);
  if (current >= width) return text;
  const std::string fill(width - current, ' ');
  return align == ColumnAlign::kLeft ? text + fill : fill + text;
}

// A number as LaTeX text: a leading minus sign becomes a math minus.
std::string LatexNumber(const std::string& number) {
  if (!number.empty() && number[0] == '-') return "$-$" + number.substr(1);
  return number;
}

// A cell's LaTeX text (without highlighting).
std::string LatexCell(const TableCell& cell) {
  switch (cell.kind()) {
    case TableCell::Kind::kEmpty:
      return "";
    case TableCell::Kind::kText:
      return EscapeLatex(cell.text());
    case TableCell::Kind::kNumber:
      return LatexNumber(FormatFixed(cell.value(), cell.decimals()));
    case TableCell::Kind::kNumberStd:
      return LatexNumber(FormatFixed(cell.value(), cell.decimals())) + " $\\pm$ " +
             LatexNumber(FormatFixed(cell.std_dev(), cell.decimals()));
  }
  return "";
}

// The column header for LaTeX: escaped header and unit.
std::string LatexLabel(const TableColumn& column) {
  std::string label = EscapeLatex(column.header);
  if (!column.unit.empty()) label += " [" + EscapeLatex(column.unit) + "]";
  return label;
}

// True when name is a safe file stem: [A-Za-z0-9_.-]+, not starting with '.'.
bool IsValidStem(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

std::string TableColumn::Label() const {
  return unit.empty() ? header : header + " [" + unit + "]";
}

TableCell TableCell::Text(std::string text) {
  TableCell cell;
  cell.kind_ = Kind::kText;
  cell.text_ = std::move(text);
  return cell;
}

TableCell TableCell::Number(double value, int decimals) {
  if (decimals < 0 || decimals > 17) {
    throw std::invalid_argument("TableCell: decimals must be in [0, 17], got " +
                                std::to_string(decimals));
  }
  TableCell cell;
  cell.kind_ = Kind::kNumber;
  cell.value_ = value;
  cell.decimals_ = decimals;
  return cell;
}

TableCell TableCell::NumberStd(double value, double std_dev, int decimals) {
  TableCell cell = Number(value, decimals);
  cell.kind_ = Kind::kNumberStd;
  cell.std_dev_ = std_dev;
  return cell;
}

std::string TableCell::Display() const {
  switch (kind_) {
    case Kind::kEmpty:
      return "";
    case Kind::kText:
      return text_;
    case Kind::kNumber:
      return FormatFixed(value_, decimals_);
    case Kind::kNumberStd:
      return FormatFixed(value_, decimals_) + " " + kPlusMinus + " " +
             FormatFixed(std_dev_, decimals_);
  }
  return "";
}

ResultTable::ResultTable(std::string name, std::string caption)
    : name_(std::move(name)), caption_(std::move(caption)) {
  if (!IsValidStem(name_)) {
    throw std::invalid_argument("ResultTable: name '" + name_ +
                                "' is not a file stem ([A-Za-z0-9_.-], not starting with '.')");
  }
}

int ResultTable::AddColumn(TableColumn column) {
  if (!rows_.empty()) {
    throw std::logic_error("ResultTable '" + name_ + "': columns must be added before rows");
  }
  columns_.push_back(std::move(column));
  return static_cast<int>(columns_.size()) - 1;
}

int ResultTable::AddTextColumn(std::string header) {
  return AddColumn({std::move(header), "", ColumnAlign::kLeft, BestMode::kNone});
}

int ResultTable::AddNumberColumn(std::string header, std::string unit, BestMode best) {
  return AddColumn({std::move(header), std::move(unit), ColumnAlign::kRight, best});
}

void ResultTable::AddRow(std::vector<TableCell> cells) {
  if (cells.size() != columns_.size()) {
    throw std::invalid_argument("ResultTable '" + name_ + "': row has " +
                                std::to_string(cells.size()) + " cells but the table has " +
                                std::to_string(columns_.size()) + " columns");
  }
  rows_.push_back(std::move(cells));
}

std::vector<std::vector<bool>> ResultTable::BestCells() const {
  std::vector<std::vector<bool>> best(rows_.size(), std::vector<bool>(columns_.size(), false));
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const BestMode mode = columns_[c].best;
    if (mode == BestMode::kNone) continue;
    // Compare what the reader sees: the value rounded to the cell's decimals.
    std::vector<double> shown(rows_.size(), std::nan(""));
    bool have_best = false;
    double best_value = 0.0;
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const TableCell& cell = rows_[r][c];
      if (!cell.IsNumeric() || std::isnan(cell.value())) continue;
      const double rounded = std::isfinite(cell.value())
                                 ? ParseNumber(FormatFixed(cell.value(), cell.decimals()))
                                 : cell.value();
      shown[r] = rounded;
      const bool better = mode == BestMode::kMin ? rounded < best_value : rounded > best_value;
      if (!have_best || better) best_value = rounded;
      have_best = true;
    }
    if (!have_best) continue;
    for (std::size_t r = 0; r < rows_.size(); ++r) best[r][c] = shown[r] == best_value;
  }
  return best;
}

std::string ResultTable::ToMarkdown() const {
  if (columns_.empty()) throw std::logic_error("ResultTable '" + name_ + "' has no columns");
  const std::vector<std::vector<bool>> best = BestCells();
  // Cell texts first, so that every column can be padded to its widest entry.
  std::vector<std::string> header;
  for (const TableColumn& column : columns_) header.push_back(EscapeMarkdown(column.Label()));
  std::vector<std::vector<std::string>> body(rows_.size());
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const TableCell& cell = rows_[r][c];
      std::string text =
          cell.kind() == TableCell::Kind::kText ? EscapeMarkdown(cell.text()) : cell.Display();
      if (best[r][c]) text = "**" + text + "**";
      body[r].push_back(std::move(text));
    }
  }
  std::vector<std::size_t> widths(columns_.size(), 3);
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    widths[c] = std::max(widths[c], DisplayWidth(header[c]));
    for (const auto& row : body) widths[c] = std::max(widths[c], DisplayWidth(row[c]));
  }
  auto line = [&](const std::vector<std::string>& texts) {
    std::string out = "|";
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      out += " " + Pad(texts[c], widths[c], columns_[c].align) + " |";
    }
    return out + "\n";
  };

  std::string out;
  if (!caption_.empty()) out += "**" + EscapeMarkdown(caption_) + "**\n\n";
  out += line(header);
  out += "|";
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const std::string dashes(widths[c] - 1, '-');
    out += columns_[c].align == ColumnAlign::kLeft ? " :" + dashes + " |" : " " + dashes + ": |";
  }
  out += "\n";
  for (const auto& row : body) out += line(row);
  if (!footnote_.empty()) out += "\n*" + EscapeMarkdown(footnote_) + "*\n";
  return out;
}

std::string ResultTable::ToCsv() const {
  if (columns_.empty()) throw std::logic_error("ResultTable '" + name_ + "' has no columns");
  // Columns holding a ± cell get a companion "_std" column.
  std::vector<bool> has_std(columns_.size(), false);
  for (const auto& row : rows_) {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      if (row[c].kind() == TableCell::Kind::kNumberStd) has_std[c] = true;
    }
  }
  std::string out;
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (c > 0) out += ',';
    out += QuoteCsv(columns_[c].Label());
    if (has_std[c]) {
      const TableColumn std_column{columns_[c].header + "_std", columns_[c].unit,
                                   ColumnAlign::kRight, BestMode::kNone};
      out += ',' + QuoteCsv(std_column.Label());
    }
  }
  out += '\n';
  for (const auto& row : rows_) {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      if (c > 0) out += ',';
      const TableCell& cell = row[c];
      if (cell.kind() == TableCell::Kind::kText) out += QuoteCsv(cell.text());
      if (cell.IsNumeric()) out += FormatFull(cell.value());
      if (has_std[c]) {
        out += ',';
        if (cell.kind() == TableCell::Kind::kNumberStd) out += FormatFull(cell.std_dev());
      }
    }
    out += '\n';
  }
  return out;
}

std::string ResultTable::ToLatex() const {
  if (columns_.empty()) throw std::logic_error("ResultTable '" + name_ + "' has no columns");
  const std::vector<std::vector<bool>> best = BestCells();
  std::string spec;
  for (const TableColumn& column : columns_) {
    spec += column.align == ColumnAlign::kLeft ? 'l' : 'r';
  }
  std::string out;
  if (latex_float_) {
    out += "\\begin{table}[htbp]\n\\centering\n";
    if (!caption_.empty()) out += "\\caption{" + EscapeLatex(caption_) + "}\n";
    out += "\\label{tab:" + name_ + "}\n";
  } else if (!caption_.empty()) {
    out += "% " + EscapeLatex(caption_) + "\n";
  }
  out += "\\begin{tabular}{" + spec + "}\n\\toprule\n";
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    out += (c > 0 ? " & " : "") + LatexLabel(columns_[c]);
  }
  out += " \\\\\n\\midrule\n";
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      std::string text = LatexCell(rows_[r][c]);
      if (best[r][c]) text = "\\textbf{" + text + "}";
      out += (c > 0 ? " & " : "") + text;
    }
    out += " \\\\\n";
  }
  out += "\\bottomrule\n";
  if (!footnote_.empty()) {
    out += "\\multicolumn{" + std::to_string(columns_.size()) + "}{l}{\\footnotesize " +
           EscapeLatex(footnote_) + "} \\\\\n";
  }
  out += "\\end{tabular}\n";
  if (latex_float_) out += "\\end{table}\n";
  return out;
}

void WriteTable(const ResultTable& table, RunDirectory* run, const std::string& subdir) {
  if (run == nullptr) throw std::invalid_argument("WriteTable: run directory is null");
  const std::string stem = (subdir.empty() ? "" : subdir + "/") + table.name();
  run->WriteFile(stem + ".md", table.ToMarkdown());
  run->WriteFile(stem + ".csv", table.ToCsv());
  run->WriteFile(stem + ".tex", table.ToLatex());
}

std::string EscapeLatex(const std::string& text) {
  // Replacements: LaTeX specials, characters OT1 fonts get wrong, UTF-8 symbols with a math-mode
  // equivalent, line breaks.
  static const std::pair<const char*, const char*> kReplacements[] = {
      {"&", "\\&"},
      {"%", "\\%"},
      {"$", "\\$"},
      {"#", "\\#"},
      {"_", "\\_"},
      {"{", "\\{"},
      {"}", "\\}"},
      {"~", "\\textasciitilde{}"},
      {"^", "\\textasciicircum{}"},
      {"\\", "\\textbackslash{}"},
      {"<", "\\textless{}"},
      {">", "\\textgreater{}"},
      {"\n", " "},
      {"\r", " "},
      {"\xC2\xB1", "$\\pm$"},
      {"\xC3\x97", "$\\times$"},
      {"\xC2\xB5", "$\\mu$"},
      {"\xCE\xBC", "$\\mu$"},
      {"\xC2\xB0", "$^\\circ$"},
      {"\xE2\x88\x92", "$-$"},
  };
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    bool replaced = false;
    for (const auto& [from, to] : kReplacements) {
      const std::size_t length = std::strlen(from);
      if (text.compare(i, length, from) == 0) {
        out += to;
        i += length;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += text[i++];
  }
  return out;
}

std::string EscapeMarkdown(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n' || c == '\r') {
      out += ' ';
    } else if (c != '\0' && std::strchr("\\|*_`", c) != nullptr) {
      out += '\\';
      out += c;
    } else {
      out += c;
    }
  }
  return out;
}

std::string QuoteCsv(const std::string& field) {
  if (field.find_first_of(",\"\r\n") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace idcal
