// Inline SVG figures of the HTML report: one plot type with axes, ticks and a legend that draws
// lines, ECDF steps, points (optionally coloured by a value, with a colour bar), bars and error
// bars, and horizontal range bars (joint coverage). Internal to the report.
#ifndef IDCAL_SRC_REPORT_HTML_SVG_H_
#define IDCAL_SRC_REPORT_HTML_SVG_H_

#include <string>
#include <utility>
#include <vector>

namespace idcal {
namespace html {

enum class SeriesStyle { kLine, kStep, kPoints, kBars };

// One series of a Plot. Non-finite points are skipped (and non-positive ones on a log axis).
struct PlotSeries {
  std::string label;  // legend text; empty = not in the legend
  std::vector<double> x, y;
  SeriesStyle style = SeriesStyle::kLine;
  // Palette index (Okabe-Ito, colour-blind safe); beyond the palette's 8 colours lines are dashed.
  int colour = 0;
  // kPoints: a value per point; non-empty colours the points by it (Plot::colour_*).
  std::vector<double> colour_values;
  std::vector<double> y_error;  // empty, or a half-width per point (error bars)
};

// A series with no points yet.
inline PlotSeries Series(std::string label, SeriesStyle style, int colour) {
  PlotSeries series;
  series.label = std::move(label);
  series.style = style;
  series.colour = colour;
  return series;
}

// A vertical reference line at x (e.g. the uncalibrated robot's mean error on an ECDF).
struct PlotMarker {
  double x = 0;
  std::string label;
  int colour = 0;
};

struct Plot {
  std::string name;  // the svg's data-figure attribute
  std::string title;
  std::string x_label, y_label;
  int width = 640, height = 300;      // of the viewBox; the page scales it to its column
  bool log_x = false, log_y = false;  // decimal-logarithmic axes (non-positive values skipped)
  bool y_from_zero = true;            // include 0 in the y range (linear axes)
  bool legend_bottom = false;         // the legend in the lower right corner (else the upper right)
  std::vector<PlotSeries> series;
  std::vector<PlotMarker> markers;
  // Points coloured by a value: the scale's label and range (shared by panels side by side).
  std::string colour_label;
  double colour_min = 0, colour_max = 1;
};

// <figure> with the svg and a caption (the title); "" when no series has a point to draw. The
// svg carries data-figure, data-series (series drawn) and data-points (points drawn). Up to 6
// legend entries sit in the plot, more in a list below it.
std::string SvgPlot(const Plot& plot);

// One row of a range chart: [lo, hi] as a light bar, [inner_lo, inner_hi] (when has_inner) as a
// dark bar on it, and [limit_lo, limit_hi] (when has_limits) as the axis' extent marks.
struct RangeRow {
  std::string label;
  double lo = 0, hi = 0;
  bool has_inner = false;
  double inner_lo = 0, inner_hi = 0;
  bool has_limits = false;
  double limit_lo = 0, limit_hi = 0;
};

// Horizontal range bars, one row each, on a shared x axis; "" without rows.
std::string SvgRangeBars(const std::string& name,
                         const std::string& title,
                         const std::string& x_label,
                         const std::vector<RangeRow>& rows,
                         const std::string& legend);

// A colour of the palette as "#rrggbb" (index taken modulo its size).
std::string PaletteColour(int index);
// The sequential colour (viridis-like) of t in [0, 1].
std::string ScaleColour(double t);

}  // namespace html
}  // namespace idcal

#endif  // IDCAL_SRC_REPORT_HTML_SVG_H_
