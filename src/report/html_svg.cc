#include "html_svg.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "idcal/report/html_report.h"

namespace idcal {
namespace html {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A coordinate with one decimal (locale independent).
std::string Px(double v) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v, std::chars_format::fixed, 1);
  return std::string(buffer, r.ptr);
}

// A tick label: 4 significant digits, "-0" printed as "0".
std::string TickText(double v) {
  if (std::abs(v) < 1e-12) return "0";
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v, std::chars_format::general, 4);
  return std::string(buffer, r.ptr);
}

struct Range {
  double lo = kInf, hi = -kInf;
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Valid() const { return lo <= hi; }
};

// A linear or decimal-logarithmic axis mapping [lo, hi] onto [a, b] pixels.
struct Axis {
  double lo = 0, hi = 1, a = 0, b = 1;
  bool log = false;
  double Map(double v) const {
    const double t = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                         : (v - lo) / (hi - lo);
    return a + t * (b - a);
  }
  // Tick positions: "nice" steps (1, 2, 5 x 10^k) for linear axes, decades for log axes.
  std::vector<double> Ticks() const {
    std::vector<double> ticks;
    if (log) {
      for (double e = std::floor(std::log10(lo)); e <= std::ceil(std::log10(hi)); ++e) {
        const double v = std::pow(10.0, e);
        if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push_back(v);
      }
      return ticks;
    }
    const double raw = (hi - lo) / 5, magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double step = magnitude;
    for (double f : {1.0, 2.0, 5.0, 10.0}) {
      step = f * magnitude;
      if (step >= raw) break;
    }
    for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) {
      ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
    }
    return ticks;
  }
};

// Widens a degenerate or empty range so that it can be drawn.
void Pad(Range* r, bool log) {
  if (!r->Valid()) *r = Range{log ? 1.0 : 0.0, log ? 10.0 : 1.0};
  if (r->hi == r->lo) {
    if (log) {
      r->lo /= 2;
      r->hi *= 2;
    } else {
      const double d = r->lo == 0 ? 1 : std::abs(r->lo) * 0.1;
      r->lo -= d;
      r->hi += d;
    }
  } else if (!log) {
    const double d = (r->hi - r->lo) * 0.03;
    r->lo -= r->lo >= 0 && r->lo - d < 0 ? r->lo : d;  // do not cross 0 when the data do not
    r->hi += d;
  }
}

bool Drawable(double x, double y, const Plot& plot) {
  return std::isfinite(x) && std::isfinite(y) && (!plot.log_y || y > 0) && (!plot.log_x || x > 0);
}

// The dash pattern of a palette index beyond the palette's colours ("" = solid).
std::string Dash(int colour) {
  static const char* const kDashes[] = {"", "6 3", "2 2"};
  return kDashes[(colour / 8) % 3];
}

constexpr int kLegendInPlot = 6;

std::string Text(double x,
                 double y,
                 const std::string& text,
                 const std::string& anchor,
                 const std::string& extra = "") {
  return "<text x=\"" + Px(x) + "\" y=\"" + Px(y) + "\" text-anchor=\"" + anchor + "\"" + extra +
         ">" + EscapeHtml(text) + "</text>";
}

// Axes, grid lines, tick labels and axis labels.
std::string AxesSvg(const Plot& plot, const Axis& x, const Axis& y) {
  std::ostringstream s;
  s << "<g class=\"axes\">";
  for (double t : x.Ticks()) {
    s << "<line class=\"grid\" x1=\"" << Px(x.Map(t)) << "\" x2=\"" << Px(x.Map(t)) << "\" y1=\""
      << Px(y.a) << "\" y2=\"" << Px(y.b) << "\"/>"
      << Text(x.Map(t), y.a + 14, TickText(t), "middle");
  }
  for (double t : y.Ticks()) {
    s << "<line class=\"grid\" x1=\"" << Px(x.a) << "\" x2=\"" << Px(x.b) << "\" y1=\""
      << Px(y.Map(t)) << "\" y2=\"" << Px(y.Map(t)) << "\"/>"
      << Text(x.a - 4, y.Map(t) + 4, TickText(t), "end");
  }
  s << "<rect class=\"frame\" x=\"" << Px(x.a) << "\" y=\"" << Px(y.b) << "\" width=\""
    << Px(x.b - x.a) << "\" height=\"" << Px(y.a - y.b) << "\"/>";
  s << Text((x.a + x.b) / 2, y.a + 32, plot.x_label, "middle", " class=\"label\"");
  const double cy = (y.a + y.b) / 2;
  s << Text(14, cy, plot.y_label, "middle",
            " class=\"label\" transform=\"rotate(-90 14 " + Px(cy) + ")\"");
  s << "</g>";
  return s.str();
}

// One series; adds the points drawn to *points.
std::string SeriesSvg(const Plot& plot,
                      const PlotSeries& series,
                      const Axis& x,
                      const Axis& y,
                      double bar_width,
                      long* points) {
  const std::string colour = PaletteColour(series.colour);
  std::ostringstream s, path;
  long drawn = 0;
  bool first = true;
  for (size_t i = 0; i < series.x.size() && i < series.y.size(); ++i) {
    if (!Drawable(series.x[i], series.y[i], plot)) continue;
    const double px = x.Map(series.x[i]), py = y.Map(series.y[i]);
    ++drawn;
    switch (series.style) {
      case SeriesStyle::kLine:
        path << (first ? "M" : " L") << Px(px) << " " << Px(py);
        break;
      case SeriesStyle::kStep:
        path << (first ? "M" + Px(px) + " " + Px(y.a) : " H" + Px(px)) << " V" << Px(py);
        break;
      case SeriesStyle::kPoints: {
        std::string fill = colour;
        if (i < series.colour_values.size()) {
          const double span = plot.colour_max - plot.colour_min;
          fill = ScaleColour(span > 0 ? (series.colour_values[i] - plot.colour_min) / span : 0.5);
        }
        s << "<circle cx=\"" << Px(px) << "\" cy=\"" << Px(py) << "\" r=\"2.6\" fill=\"" << fill
          << "\"/>";
        break;
      }
      case SeriesStyle::kBars: {
        const double base = plot.log_y ? y.a : y.Map(std::max(0.0, y.lo));
        s << "<rect x=\"" << Px(px - bar_width / 2) << "\" y=\"" << Px(std::min(py, base))
          << "\" width=\"" << Px(bar_width) << "\" height=\"" << Px(std::abs(base - py))
          << "\" fill=\"" << colour << "\"/>";
        break;
      }
    }
    if (i < series.y_error.size() && std::isfinite(series.y_error[i])) {
      const double lo = y.Map(std::max(series.y[i] - series.y_error[i], y.lo));
      const double hi = y.Map(std::min(series.y[i] + series.y_error[i], y.hi));
      s << "<path class=\"errbar\" stroke=\"" << colour << "\" d=\"M" << Px(px - 3) << " " << Px(lo)
        << " H" << Px(px + 3) << " M" << Px(px) << " " << Px(lo) << " V" << Px(hi) << " M"
        << Px(px - 3) << " " << Px(hi) << " H" << Px(px + 3) << "\"/>";
    }
    first = false;
  }
  if (series.style == SeriesStyle::kStep && !first) path << " H" << Px(x.b);
  *points += drawn;
  if (series.style == SeriesStyle::kLine || series.style == SeriesStyle::kStep) {
    if (drawn == 0) return "";
    std::string markers;
    if (series.style == SeriesStyle::kLine && drawn <= 40) {  // few points: mark them too
      PlotSeries dots = series;
      dots.style = SeriesStyle::kPoints;
      dots.colour_values.clear();
      dots.y_error.clear();
      long ignored = 0;
      markers = SeriesSvg(plot, dots, x, y, bar_width, &ignored);
    }
    const std::string dash = Dash(series.colour);
    return "<path class=\"line\" stroke=\"" + colour + "\"" +
           (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") + " d=\"" + path.str() +
           "\"/>" + s.str() + markers;
  }
  return s.str();
}

// The legend in a white box at the plot's right edge `right`, its top at `top` (or its bottom at
// -top when top < 0); about 6.3 px per character of its longest label.
std::string LegendSvg(const Plot& plot, double right, double top) {
  int entries = static_cast<int>(plot.markers.size());
  std::size_t longest = 0;
  for (const PlotSeries& series : plot.series) {
    entries += !series.label.empty();
    longest = std::max(longest, series.label.size());
  }
  for (const PlotMarker& m : plot.markers) longest = std::max(longest, m.label.size());
  if (entries == 0 || entries > kLegendInPlot) return "";
  if (top < 0) top = -top - 14.0 * entries - 6;
  const double width = std::min(6.3 * static_cast<double>(longest) + 26, 0.75 * plot.width);
  const double left = right - width;
  std::ostringstream s;
  s << "<rect class=\"legend-box\" x=\"" << Px(left) << "\" y=\"" << Px(top) << "\" width=\""
    << Px(width - 2) << "\" height=\"" << Px(14.0 * entries + 6) << "\"/>";
  const double x0 = left + 4;
  double y = top + 12;
  for (const PlotSeries& series : plot.series) {
    if (series.label.empty()) continue;
    s << "<rect x=\"" << Px(x0) << "\" y=\"" << Px(y - 8) << "\" width=\"12\" height=\"8\" fill=\""
      << PaletteColour(series.colour) << "\"/>" << Text(x0 + 16, y, series.label, "start");
    y += 14;
  }
  for (const PlotMarker& m : plot.markers) {
    s << "<line class=\"marker\" x1=\"" << Px(x0) << "\" x2=\"" << Px(x0 + 12) << "\" y1=\""
      << Px(y - 4) << "\" y2=\"" << Px(y - 4) << "\" stroke=\"" << PaletteColour(m.colour) << "\"/>"
      << Text(x0 + 16, y, m.label, "start");
    y += 14;
  }
  return "<g class=\"legend\">" + s.str() + "</g>";
}

// A legend of many entries as a list below the plot (swatches in the series' colour and dash).
std::string HtmlLegend(const Plot& plot) {
  std::size_t entries = plot.markers.size();
  for (const PlotSeries& series : plot.series) entries += !series.label.empty();
  if (entries <= static_cast<std::size_t>(kLegendInPlot)) return "";
  std::ostringstream s;
  s << "<ul class=\"legend\">";
  for (const PlotSeries& series : plot.series) {
    if (series.label.empty()) continue;
    const std::string dash = Dash(series.colour);
    s << "<li><svg class=\"swatch\" viewBox=\"0 0 18 8\" width=\"18\" height=\"8\"><line x1=\"0\" "
         "x2=\"18\" "
         "y1=\"4\" y2=\"4\" stroke-width=\"3\" stroke=\""
      << PaletteColour(series.colour) << "\""
      << (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") << "/></svg> "
      << EscapeHtml(series.label) << "</li>";
  }
  for (const PlotMarker& m : plot.markers) {
    s << "<li><svg class=\"swatch\" viewBox=\"0 0 18 8\" width=\"18\" height=\"8\"><line x1=\"0\" "
         "x2=\"18\" "
         "y1=\"4\" y2=\"4\" stroke-width=\"2\" stroke-dasharray=\"5 3\" stroke=\""
      << PaletteColour(m.colour) << "\"/></svg> " << EscapeHtml(m.label) << "</li>";
  }
  s << "</ul>";
  return s.str();
}

std::string ColourBarSvg(const Plot& plot, double left, double top, double bottom) {
  const std::string id = "scale-" + plot.name;
  std::ostringstream s;
  s << "<defs><linearGradient id=\"" << EscapeHtml(id) << "\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
  for (int k = 0; k <= 4; ++k) {
    s << "<stop offset=\"" << k * 25 << "%\" stop-color=\"" << ScaleColour(k / 4.0) << "\"/>";
  }
  s << "</linearGradient></defs><rect x=\"" << Px(left) << "\" y=\"" << Px(top)
    << "\" width=\"12\" height=\"" << Px(bottom - top) << "\" fill=\"url(#" << EscapeHtml(id)
    << ")\"/>" << Text(left + 16, top + 8, TickText(plot.colour_max), "start")
    << Text(left + 16, bottom, TickText(plot.colour_min), "start");
  const double cy = (top + bottom) / 2;
  s << Text(left + 40, cy, plot.colour_label, "middle",
            " class=\"label\" transform=\"rotate(90 " + Px(left + 40) + " " + Px(cy) + ")\"");
  return s.str();
}

}  // namespace

std::string PaletteColour(int index) {
  static const char* const kPalette[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                         "#e69f00", "#56b4e9", "#000000", "#f0e442"};
  const int n = static_cast<int>(sizeof(kPalette) / sizeof(kPalette[0]));
  return kPalette[((index % n) + n) % n];
}

std::string ScaleColour(double t) {
  // Five stops of viridis, linearly interpolated.
  static const double kStops[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  const int k = std::min(3, static_cast<int>(t * 4));
  const double f = t * 4 - k;
  char buffer[8];
  int rgb[3];
  for (int c = 0; c < 3; ++c) {
    rgb[c] = static_cast<int>(std::lround(kStops[k][c] + f * (kStops[k + 1][c] - kStops[k][c])));
  }
  std::snprintf(buffer, sizeof(buffer), "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buffer;
}

std::string SvgPlot(const Plot& plot) {
  Range xr, yr;
  double min_dx = kInf;
  bool bars = false;
  for (const PlotSeries& series : plot.series) {
    std::vector<double> xs;
    for (size_t i = 0; i < series.x.size() && i < series.y.size(); ++i) {
      if (!Drawable(series.x[i], series.y[i], plot)) continue;
      xr.Add(series.x[i]);
      yr.Add(series.y[i]);
      if (i < series.y_error.size()) {
        yr.Add(series.y[i] + series.y_error[i]);
        if (!plot.log_y) yr.Add(series.y[i] - series.y_error[i]);
      }
      xs.push_back(series.x[i]);
    }
    if (series.style == SeriesStyle::kBars) {
      bars = true;
      std::sort(xs.begin(), xs.end());
      for (size_t i = 1; i < xs.size(); ++i) {
        if (xs[i] > xs[i - 1]) min_dx = std::min(min_dx, xs[i] - xs[i - 1]);
      }
    }
  }
  if (!xr.Valid()) return "";
  for (const PlotMarker& m : plot.markers) xr.Add(m.x);
  if (bars && std::isfinite(min_dx)) {
    xr.lo -= min_dx / 2;
    xr.hi += min_dx / 2;
  }
  if ((plot.y_from_zero || bars) && !plot.log_y) yr.Add(0);
  Pad(&xr, plot.log_x);
  Pad(&yr, plot.log_y);
  const bool colour_bar = !plot.colour_label.empty();
  const double left = 64, right = plot.width - (colour_bar ? 72 : 12), top = 10,
               bottom = plot.height - 44;
  const Axis x{xr.lo, xr.hi, left, right, plot.log_x};
  const Axis y{yr.lo, yr.hi, bottom, top, plot.log_y};
  const double bar_width =
      std::max(1.0, 0.8 * (std::isfinite(min_dx) ? x.Map(xr.lo + min_dx) - left : 8.0));

  std::ostringstream body;
  long points = 0, drawn_series = 0;
  for (const PlotMarker& m : plot.markers) {
    body << "<line class=\"marker\" x1=\"" << Px(x.Map(m.x)) << "\" x2=\"" << Px(x.Map(m.x))
         << "\" y1=\"" << Px(bottom) << "\" y2=\"" << Px(top) << "\" stroke=\""
         << PaletteColour(m.colour) << "\"/>";
  }
  for (const PlotSeries& series : plot.series) {
    const long before = points;
    body << SeriesSvg(plot, series, x, y, bar_width, &points);
    if (points > before) ++drawn_series;
  }
  std::ostringstream s;
  s << "<figure class=\"plot\"><svg class=\"plot\" data-figure=\"" << EscapeHtml(plot.name)
    << "\" data-series=\"" << drawn_series << "\" data-points=\"" << points << "\" viewBox=\"0 0 "
    << plot.width << " " << plot.height << "\" role=\"img\" aria-label=\"" << EscapeHtml(plot.title)
    << "\"><title>" << EscapeHtml(plot.title) << "</title>" << AxesSvg(plot, x, y)
    << "<g class=\"data\">" << body.str() << "</g>"
    << LegendSvg(plot, right - 2, plot.legend_bottom ? -(bottom - 2) : top + 2);
  if (colour_bar) s << ColourBarSvg(plot, right + 10, top, bottom);
  s << "</svg>" << HtmlLegend(plot) << "<figcaption>" << EscapeHtml(plot.title)
    << "</figcaption></figure>";
  return s.str();
}

std::string SvgRangeBars(const std::string& name,
                         const std::string& title,
                         const std::string& x_label,
                         const std::vector<RangeRow>& rows,
                         const std::string& legend) {
  if (rows.empty()) return "";
  Range xr;
  for (const RangeRow& r : rows) {
    xr.Add(r.lo);
    xr.Add(r.hi);
    if (r.has_limits) {
      xr.Add(r.limit_lo);
      xr.Add(r.limit_hi);
    }
  }
  Pad(&xr, false);
  const int row_height = 22, width = 640;
  const int height = 16 + row_height * static_cast<int>(rows.size()) + 40;
  const Axis x{xr.lo, xr.hi, 64, width - 12.0, false};
  const Axis y{0, 1, height - 40.0, 10, false};  // for the grid lines only
  std::ostringstream s;
  s << "<figure class=\"plot\"><svg class=\"plot\" data-figure=\"" << EscapeHtml(name)
    << "\" data-series=\"1\" data-points=\"" << rows.size() << "\" viewBox=\"0 0 " << width << " "
    << height << "\" role=\"img\" aria-label=\"" << EscapeHtml(title) << "\"><title>"
    << EscapeHtml(title) << "</title>";
  // Axes without y ticks: the rows are labelled instead.
  s << "<g class=\"axes\">";
  for (double t : x.Ticks()) {
    s << "<line class=\"grid\" x1=\"" << Px(x.Map(t)) << "\" x2=\"" << Px(x.Map(t)) << "\" y1=\""
      << Px(y.a) << "\" y2=\"" << Px(y.b) << "\"/>"
      << Text(x.Map(t), y.a + 14, TickText(t), "middle");
  }
  s << Text((x.a + x.b) / 2, y.a + 32, x_label, "middle", " class=\"label\"") << "</g>";
  for (size_t k = 0; k < rows.size(); ++k) {
    const RangeRow& r = rows[k];
    const double cy = 18 + row_height * static_cast<double>(k) + row_height / 2.0;
    s << Text(58, cy + 4, r.label, "end");
    if (r.has_limits) {
      s << "<path class=\"limit\" d=\"M" << Px(x.Map(r.limit_lo)) << " " << Px(cy - 8) << " V"
        << Px(cy + 8) << " M" << Px(x.Map(r.limit_hi)) << " " << Px(cy - 8) << " V" << Px(cy + 8)
        << " M" << Px(x.Map(r.limit_lo)) << " " << Px(cy) << " H" << Px(x.Map(r.limit_hi))
        << "\"/>";
    }
    s << "<rect class=\"range\" x=\"" << Px(x.Map(r.lo)) << "\" y=\"" << Px(cy - 6) << "\" width=\""
      << Px(std::max(1.0, x.Map(r.hi) - x.Map(r.lo))) << "\" height=\"12\"/>";
    if (r.has_inner) {
      s << "<rect class=\"inner\" x=\"" << Px(x.Map(r.inner_lo)) << "\" y=\"" << Px(cy - 3)
        << "\" width=\"" << Px(std::max(1.0, x.Map(r.inner_hi) - x.Map(r.inner_lo)))
        << "\" height=\"6\"/>";
    }
  }
  s << "</svg><figcaption>" << EscapeHtml(title) << (legend.empty() ? "" : ". ")
    << EscapeHtml(legend) << "</figcaption></figure>";
  return s.str();
}

}  // namespace html
}  // namespace idcal
