// A result table (caption, columns, rows of cells) rendered as Markdown, CSV and LaTeX, so that the
// three files an experiment writes always show the same numbers.
#ifndef IDCAL_REPORT_TABLE_H_
#define IDCAL_REPORT_TABLE_H_

#include <string>
#include <utility>
#include <vector>

namespace idcal {

class RunDirectory;

// Horizontal alignment of a column: left for text, right for numbers.
enum class ColumnAlign { kLeft, kRight };

// Which number cells of a column are highlighted as the best one(s): none, the smallest or the
// largest.
enum class BestMode { kNone, kMin, kMax };

// One column of a ResultTable.
struct TableColumn {
  std::string header;  // e.g. "MAE"
  std::string unit;    // e.g. "mm"; shown as "MAE [mm]" when not empty
  ColumnAlign align = ColumnAlign::kLeft;
  BestMode best = BestMode::kNone;

  // The header with the unit appended in brackets when there is one.
  std::string Label() const;
};

// One table cell: empty, text, a number with a fixed number of decimals, or a number ± standard
// deviation (both shown with the same number of decimals).
class TableCell {
 public:
  enum class Kind { kEmpty, kText, kNumber, kNumberStd };

  TableCell() = default;  // empty
  static TableCell Empty() { return TableCell(); }
  static TableCell Text(std::string text);
  // Throws std::invalid_argument unless 0 <= decimals <= 17.
  static TableCell Number(double value, int decimals);
  static TableCell NumberStd(double value, double std_dev, int decimals);

  Kind kind() const { return kind_; }
  bool IsNumeric() const { return kind_ == Kind::kNumber || kind_ == Kind::kNumberStd; }
  const std::string& text() const { return text_; }
  double value() const { return value_; }
  double std_dev() const { return std_dev_; }
  int decimals() const { return decimals_; }

  // The value (and the std_dev) rounded to the cell's decimals, e.g. "0.49", "0.572 ± 0.174"; the
  // text for text cells, "" for empty ones. Non-finite values print as "nan", "inf", "-inf".
  std::string Display() const;

 private:
  Kind kind_ = Kind::kEmpty;
  std::string text_;
  double value_ = 0.0;
  double std_dev_ = 0.0;
  int decimals_ = 0;
};

// A table of results. Renderings:
//  * ToMarkdown(): the caption as a bold paragraph, a GitHub pipe table with alignment colons, the
//    footnote as an italic paragraph. Best cells are "**0.49**".
//  * ToCsv(): header row plus data rows only (no caption, footnote or highlighting). Numbers at
//    full precision (%.17g); a column holding any ± cell is followed by a "<header>_std [unit]"
//    column with the standard deviations. RFC 4180 quoting, "\n" line ends.
//  * ToLatex(): a booktabs tabular preceded by the caption as a "%" comment, so it can be \input
//    into a table environment of the paper; with set_latex_float(true) it is wrapped in
//    \begin{table}...\end{table} with \centering, \caption and \label{tab:<name>} instead. The
//    footnote is a \multicolumn row below \bottomrule. Best cells are \textbf{...}.
// Best cells: per column with BestMode kMin/kMax, the numeric cells whose displayed (rounded)
// value is the smallest/largest; ties are all highlighted, NaN cells never are.
class ResultTable {
 public:
  // name is the file stem used by WriteTable: non-empty, only [A-Za-z0-9_.-], not starting with
  // '.'. Throws std::invalid_argument otherwise.
  ResultTable(std::string name, std::string caption);

  // Appends a column; returns its index.
  int AddColumn(TableColumn column);
  // A left-aligned text column.
  int AddTextColumn(std::string header);
  // A right-aligned number column.
  int AddNumberColumn(std::string header, std::string unit = "", BestMode best = BestMode::kNone);
  // Appends a row. Throws std::invalid_argument unless it has one cell per column.
  void AddRow(std::vector<TableCell> cells);

  void set_footnote(std::string footnote) { footnote_ = std::move(footnote); }
  void set_latex_float(bool latex_float) { latex_float_ = latex_float; }

  const std::string& name() const { return name_; }
  const std::string& caption() const { return caption_; }
  const std::string& footnote() const { return footnote_; }
  const std::vector<TableColumn>& columns() const { return columns_; }
  const std::vector<std::vector<TableCell>>& rows() const { return rows_; }

  // best[row][column]: whether that cell is highlighted as the best of its column.
  std::vector<std::vector<bool>> BestCells() const;

  std::string ToMarkdown() const;
  std::string ToCsv() const;
  std::string ToLatex() const;

 private:
  std::string name_;
  std::string caption_;
  std::string footnote_;
  bool latex_float_ = false;
  std::vector<TableColumn> columns_;
  std::vector<std::vector<TableCell>> rows_;
};

// Writes <subdir>/<name>.md, <subdir>/<name>.csv and <subdir>/<name>.tex into run (subdir may be
// empty for the run directory itself). Throws what RunDirectory::WriteFile throws.
void WriteTable(const ResultTable& table, RunDirectory* run, const std::string& subdir = "tables");

// Escapes text for LaTeX text mode: & % $ # _ { } ~ ^ \ and < >; the UTF-8 symbols "±", "×",
// "µ"/"μ", "°" and "−" become $\pm$, $\times$, $\mu$, $^\circ$ and $-$; newlines become spaces.
std::string EscapeLatex(const std::string& text);
// Escapes text for a Markdown table cell: \ | * _ ` and newlines (as spaces).
std::string EscapeMarkdown(const std::string& text);
// Quotes a CSV field per RFC 4180 when it holds a comma, quote, CR or LF.
std::string QuoteCsv(const std::string& field);

}  // namespace idcal

#endif  // IDCAL_REPORT_TABLE_H_
