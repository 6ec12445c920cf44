// Figures described as data plus a kind, independent of the plotting program, and rendered
// through gnuplot (an external program, run as a child process) into a RunDirectory.
#ifndef IDCAL_REPORT_FIGURE_H_
#define IDCAL_REPORT_FIGURE_H_

#include <string>
#include <variant>
#include <vector>

namespace idcal {

class RunDirectory;

// One series of a grouped bar chart: one value per category, optionally with error bars.
struct BarSeries {
  std::string label;
  std::vector<double> values;  // one per category
  std::vector<double> errors;  // empty (no error bars) or one half-width >= 0 per category
};

// Grouped bar chart: categories along x, one bar per series in each group.
struct BarChart {
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
};

// One panel of predicted against measured values, drawn with the line y = x.
struct ScatterPanel {
  std::string title;              // e.g. "x"
  std::vector<double> measured;   // horizontal axis
  std::vector<double> predicted;  // vertical axis; same length as measured
};

// Several scatter panels side by side (e.g. one per axis, 1x3).
struct ScatterPanels {
  std::vector<ScatterPanel> panels;
  int columns = 0;  // panels per row; 0 puts all panels in one row
};

// A matrix of values drawn as coloured cells with tick labels, e.g. an ablation grid.
struct HeatMap {
  std::vector<std::string> x_labels;        // one per column, left to right
  std::vector<std::string> y_labels;        // one per row, top to bottom
  std::vector<std::vector<double>> values;  // values[row][column]; NaN marks a missing cell
  int decimals = 2;                         // of the numbers printed in the cells (0..17)
  bool show_values = true;                  // print each value in its cell
  std::string value_label;                  // label of the colour bar
};

// One series of a line plot.
struct LineSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;  // same length as x
  int colour = -1;  // gnuplot line colour index (linetype); -1 = by the series' order
  int dash = 0;     // gnuplot dash type (0 = solid)
};

// Several series as lines (with point markers unless points is false).
struct LinePlot {
  std::vector<LineSeries> series;
  bool points = true;
  bool log_x = false;  // logarithmic axes need positive values
  bool log_y = false;
};

enum class FigureKind { kBarChart, kScatterPanels, kHeatMap, kLinePlot };

// A figure: the data (whose type is the kind) and its texts. x_label and y_label are the axis
// labels (for scatter panels, of every panel; they default to "measured" and "predicted").
struct Figure {
  std::string name;  // file stem: non-empty, only [A-Za-z0-9_.-], not starting with '.'
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 0;   // pixels; 0 picks a size that suits the kind and the amount of data
  int height = 0;  // pixels; 0 likewise
  std::variant<BarChart, ScatterPanels, HeatMap, LinePlot> data;

  FigureKind kind() const { return static_cast<FigureKind>(data.index()); }
};

// The files RenderFigure wrote, relative to the run directory's root (so they are valid both under
// RunDirectory::Path before Commit and under final_path after it), e.g. "figures/f.png".
struct FigureFiles {
  std::string csv;
  std::string script;
  std::string png;
};

// Throws std::invalid_argument describing the first problem: a bad name or size, no data, series
// or rows whose lengths do not match, negative error bars, non-finite data (except NaN heat map
// cells), non-positive values on a logarithmic axis, decimals outside 0..17.
void ValidateFigure(const Figure& fig);

// The data behind the figure as CSV (header row first):
//   bar chart:     category,<series>[,<series>_err],...   one row per category
//   scatter:       panel_index,measured,predicted,panel   one row per point
//   heat map:      column,row,value,column_label,row_label one row per cell
//   line plot:     series_index,x,y,series                one row per point
// Numbers at full precision; text fields quoted per RFC 4180. Validates fig first.
std::string FigureCsv(const Figure& fig);

// The gnuplot script that draws fig from "<name>.csv" in the current directory into
// "<name>.png", with terminal pngcairo when use_pngcairo is true and png otherwise. Validates fig.
std::string FigureScript(const Figure& fig, bool use_pngcairo);
// The same choosing the terminal itself: pngcairo when gnuplot's GPVAL_TERMINALS lists it, png
// otherwise (what runs write: no separate gnuplot call to ask for the terminals).
std::string FigureScript(const Figure& fig);

// text as a gnuplot string expression: single-quoted (so no backquote or macro substitution),
// with ' doubled, newlines kept as "\n" pieces and other control characters turned into spaces.
std::string GnuplotString(const std::string& text);

// True when a gnuplot executable is on PATH.
bool GnuplotAvailable();

// Writes <subdir>/<name>.csv and <subdir>/<name>.gp into run and runs gnuplot in that directory to
// produce <subdir>/<name>.png (pngcairo when this gnuplot has it, png otherwise; checked once per
// process). Throws std::invalid_argument for an invalid figure, std::runtime_error("gnuplot not
// found: install gnuplot-nox") without gnuplot, and std::runtime_error with gnuplot's error output
// when it fails or produces no PNG.
FigureFiles RenderFigure(const Figure& fig, RunDirectory* run,
                         const std::string& subdir = "figures");
// The same for several figures (all in `subdir`) with one gnuplot process for all of them: the
// scripts run in order, each beginning with `reset` and closing its output. When a PNG is missing
// afterwards, the figures without one are rendered one by one to report gnuplot's own error.
std::vector<FigureFiles> RenderFigures(const std::vector<Figure>& figs, RunDirectory* run,
                                       const std::string& subdir = "figures");

}  // namespace idcal

#endif  // IDCAL_REPORT_FIGURE_H_
