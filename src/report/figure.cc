#include "idcal/report/figure.h"

#include <fcntl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "idcal/core/run_directory.h"
#include "idcal/report/table.h"

namespace idcal {
namespace {
namespace fs = std::filesystem;

// A number at full precision (like %.17g), independent of the C locale; NaN is always "nan" (the
// heat map script recognises missing cells by that spelling).
std::string Num(double value) {
  if (std::isnan(value)) return "nan";
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 17);
  return std::string(buffer, result.ptr);
}

// A number with 6 significant digits, for readable axis ranges in scripts.
std::string Short(double value) {
  char buffer[32];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 6);
  return std::string(buffer, result.ptr);
}

std::string Int(std::size_t value) { return std::to_string(value); }

[[noreturn]] void Invalid(const Figure& fig, const std::string& message) {
  throw std::invalid_argument("figure '" + fig.name + "': " + message);
}

// The values a check accepts besides being finite.
enum class Bound { kAny, kNonNegative, kPositive };

// Throws unless every value is finite and within bound.
void CheckValues(const Figure& fig, const std::vector<double>& values, const std::string& what,
                 Bound bound = Bound::kAny) {
  for (double v : values) {
    if (!std::isfinite(v)) Invalid(fig, what + " has a non-finite value");
    if (bound == Bound::kNonNegative && v < 0) Invalid(fig, what + " has a negative value");
    if (bound == Bound::kPositive && v <= 0) {
      Invalid(fig, what + " has a value <= 0 on a logarithmic axis");
    }
  }
}

// Throws unless got == want: "<what> has <got> <noun> for <want> <of>".
void CheckCount(const Figure& fig, const std::string& what, std::size_t got, const char* noun,
                std::size_t want, const char* of) {
  if (got != want) {
    Invalid(fig, what + " has " + Int(got) + " " + noun + " for " + Int(want) + " " + of);
  }
}

// Appends CSV rows "index,x,y,label" for the points of one scatter panel or line series.
void AppendPoints(std::size_t index, const std::vector<double>& x, const std::vector<double>& y,
                  const std::string& label, std::string* out) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    *out += Int(index) + "," + Num(x[i]) + "," + Num(y[i]) + "," + QuoteCsv(label) + "\n";
  }
}

// [lo, hi] covering all values with a 5% margin on both sides (1 wide around a single value 0).
std::pair<double, double> PaddedRange(const std::vector<double>& a, const std::vector<double>& b) {
  double lo = a.front();
  double hi = a.front();
  for (const auto* values : {&a, &b}) {
    for (double v : *values) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  const double pad = hi > lo ? 0.05 * (hi - lo) : std::max(0.5 * std::abs(hi), 0.5);
  return {lo - pad, hi + pad};
}

// A gnuplot tic list: ('a' 0, 'b' 1, ...).
std::string TicList(const std::vector<std::string>& labels) {
  std::string out = "(";
  for (std::size_t i = 0; i < labels.size(); ++i) {
    out += (i > 0 ? ", " : "") + GnuplotString(labels[i]) + " " + Int(i);
  }
  return out + ")";
}

// The plot commands of a grouped bar chart: a gnuplot histogram, with error bars when any series
// has them (series without get zero-length ones), y from 0 unless a bar or error bar goes below.
std::string BarScript(const Figure& fig, const BarChart& bars) {
  bool errors = false;
  bool negative = false;
  for (const auto& s : bars.series) {
    errors = errors || !s.errors.empty();
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      negative = negative || s.values[i] - (s.errors.empty() ? 0.0 : s.errors[i]) < 0;
    }
  }
  std::size_t longest = 0;
  for (const auto& c : bars.categories) longest = std::max(longest, c.size());
  std::string out = "set style data histogram\n";
  out += errors ? "set style histogram errorbars gap 1 lw 1\n"
                : "set style histogram clustered gap 1\n";
  out += "set style fill solid 0.85 border rgb 'black'\n";
  out += "set key outside bottom center horizontal\nset grid ytics\nset xzeroaxis\n";
  out += "set xrange [-0.6:" + Num(bars.categories.size() - 0.4) + "]\n";
  out += "set xtics " + TicList(bars.categories) + " nomirror" +
         (longest > 12 || bars.categories.size() > 10 ? " rotate by 30 right\n" : "\n");
  if (!negative) out += "set yrange [0:*]\n";
  out += "plot ";
  int column = 2;
  for (std::size_t i = 0; i < bars.series.size(); ++i) {
    const BarSeries& s = bars.series[i];
    std::string using_spec = Int(column++);
    if (errors) using_spec += s.errors.empty() ? ":(0)" : ":" + Int(column++);
    out += (i > 0 ? ", \\\n     '' " : GnuplotString(fig.name + ".csv") + " ") + "skip 1 using " +
           using_spec + " title " + GnuplotString(s.label);
  }
  return out + "\n";
}

// The plot commands of scatter panels: a multiplot with one square panel per entry, each with
// equal x and y ranges and the dashed line y = x.
std::string ScatterScript(const Figure& fig, const ScatterPanels& scatter) {
  const std::size_t n = scatter.panels.size();
  const std::size_t cols = scatter.columns > 0 ? std::min<std::size_t>(scatter.columns, n) : n;
  const std::size_t rows = (n + cols - 1) / cols;
  std::string out = "set multiplot layout " + Int(rows) + "," + Int(cols) +
                    (fig.title.empty() ? "" : " title " + GnuplotString(fig.title)) + "\n";
  out += "set size ratio -1\nset grid\nset key top left\n";
  for (std::size_t p = 0; p < n; ++p) {
    const ScatterPanel& panel = scatter.panels[p];
    const auto [lo, hi] = PaddedRange(panel.measured, panel.predicted);
    out += "set title " + GnuplotString(panel.title) + "\n";
    const std::string range = "[" + Short(lo) + ":" + Short(hi) + "]\n";
    out += "set xrange " + range + "set yrange " + range;
    out += "plot " + GnuplotString(fig.name + ".csv") + " skip 1 using ($1 == " + Int(p) +
           " ? $2 : NaN):3 with points pt 7 ps 0.6 lc rgb '#0072b2' notitle, \\\n"
           "     x with lines dt 2 lw 1.5 lc rgb 'black' title 'y = x'\n";
  }
  return out + "unset multiplot\n";
}

// The plot commands of a heat map: an image with one cell per value (first row on top), tick
// labels from the figure, a viridis-like palette and optionally the values printed in the cells.
std::string HeatMapScript(const Figure& fig, const HeatMap& heat) {
  double lo = INFINITY;
  double hi = -INFINITY;
  for (const auto& row : heat.values) {
    for (double v : row) {
      if (std::isnan(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (lo > hi) lo = hi = 0.5;  // every cell missing
  if (lo == hi) {              // widen to a non-empty colour range
    lo -= 0.5;
    hi += 0.5;
  }
  std::string out = "unset key\nset tics scale 0\nset border lw 1\n";
  out += "set xrange [-0.5:" + Num(heat.x_labels.size() - 0.5) + "]\n";
  out += "set yrange [" + Num(heat.y_labels.size() - 0.5) + ":-0.5]\n";
  out += "set xtics " + TicList(heat.x_labels) + "\nset ytics " + TicList(heat.y_labels) + "\n";
  out +=
      "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', "
      "4 '#fde725')\n";
  out += "set cbrange [" + Num(lo) + ":" + Num(hi) + "]\n";
  if (!heat.value_label.empty()) out += "set cblabel " + GnuplotString(heat.value_label) + "\n";
  const std::string csv = GnuplotString(fig.name + ".csv");
  out += "plot " + csv + " skip 1 using 1:2:3 with image";
  if (heat.show_values) {
    // Missing cells stay blank; dark text on the light upper half of the palette, white text on
    // the dark lower half.
    const std::string format = "'%." + std::to_string(heat.decimals) + "f'";
    const std::string threshold = Num(lo + 0.5 * (hi - lo));
    out += ", \\\n     '' skip 1 using 1:2:(strcol(3) eq 'nan' ? '' : sprintf(" + format +
           ", $3)):($3 > " + threshold + " ? 0x000000 : 0xffffff) with labels tc rgb variable";
  }
  return out + "\n";
}

// The plot commands of a line plot: one line per series, picked from the CSV by its index.
std::string LineScript(const Figure& fig, const LinePlot& lines) {
  std::string out = "set key outside bottom center horizontal\nset grid\n";
  if (lines.log_x) out += "set logscale x\n";
  if (lines.log_y) out += "set logscale y\n";
  out += "plot ";
  for (std::size_t i = 0; i < lines.series.size(); ++i) {
    out += (i > 0 ? ", \\\n     '' " : GnuplotString(fig.name + ".csv") + " ") +
           "skip 1 using 2:($1 == " + Int(i) + " ? $3 : NaN) with " +
           (lines.points ? "linespoints pt 7 ps 0.7" : "lines") + " lw 2" +
           (lines.series[i].colour >= 0 ? " lt " + Int(lines.series[i].colour + 1) : std::string()) +
           (lines.series[i].dash > 0 ? " dt " + Int(lines.series[i].dash) : std::string()) +
           " title " + GnuplotString(lines.series[i].label);
  }
  return out + "\n";
}

// The picture size: the figure's own or a default for its kind.
std::pair<int, int> Size(const Figure& fig) {
  int w = 900, h = 560;
  if (const auto* s = std::get_if<ScatterPanels>(&fig.data)) {
    const int n = static_cast<int>(s->panels.size());
    const int cols = s->columns > 0 ? std::min(s->columns, n) : n;
    w = 420 * cols;
    h = 420 * ((n + cols - 1) / cols) + (fig.title.empty() ? 0 : 40);
  } else if (const auto* m = std::get_if<HeatMap>(&fig.data)) {
    w = std::max(640, 260 + 90 * static_cast<int>(m->x_labels.size()));
    h = std::max(480, 180 + 55 * static_cast<int>(m->y_labels.size()));
  }
  return {fig.width > 0 ? fig.width : w, fig.height > 0 ? fig.height : h};
}

// The gnuplot executable found on PATH, or "" when there is none.
std::string FindGnuplot() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate;
  }
  return "";
}

// Runs program with args in directory cwd (stdin and stdout on /dev/null); returns the exit status
// (-1 when it did not exit normally) and stores its standard error in err.
int RunProcess(const std::string& program, const std::vector<std::string>& args,
               const std::string& cwd, std::string* err) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::system_error(errno, std::generic_category(), "pipe");
  const pid_t pid = ::fork();
  if (pid < 0) {
    const std::system_error error(errno, std::generic_category(), "fork");
    ::close(fds[0]);
    ::close(fds[1]);
    throw error;
  }
  if (pid == 0) {  // child: only async-signal-safe calls until exec
    const int null_fd = ::open("/dev/null", O_RDWR | O_CLOEXEC);
    ::dup2(null_fd, 0);
    ::dup2(null_fd, 1);
    ::dup2(fds[1], 2);
    if (::chdir(cwd.c_str()) != 0) {
      static const char kMessage[] = "cannot change to the figure directory\n";
      (void)!::write(2, kMessage, sizeof(kMessage) - 1);
      ::_exit(126);
    }
    ::execv(program.c_str(), argv.data());
    static const char kMessage[] = "cannot execute gnuplot\n";
    (void)!::write(2, kMessage, sizeof(kMessage) - 1);
    ::_exit(127);
  }
  ::close(fds[1]);
  err->clear();
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
    if (n > 0) err->append(buffer, static_cast<std::size_t>(n));
    if (n == 0 || (n < 0 && errno != EINTR)) break;
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string GnuplotString(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "''";
    } else if (c == '\n') {
      out += "'.\"\\n\".'";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "'";
}

void ValidateFigure(const Figure& fig) {
  const std::string& name = fig.name;
  const bool stem_ok =
      !name.empty() && name[0] != '.' &&
      name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") ==
          std::string::npos;
  if (!stem_ok) Invalid(fig, "name is not a file stem ([A-Za-z0-9_.-], not starting with '.')");
  if (fig.width < 0 || fig.height < 0 || fig.width > 20000 || fig.height > 20000) {
    Invalid(fig, "width and height must be in [0, 20000]");
  }
  if (const auto* bars = std::get_if<BarChart>(&fig.data)) {
    if (bars->categories.empty() || bars->series.empty()) Invalid(fig, "bar chart has no data");
    for (const BarSeries& s : bars->series) {
      const std::string what = "bar series '" + s.label + "'";
      CheckCount(fig, what, s.values.size(), "values", bars->categories.size(), "categories");
      if (!s.errors.empty()) {
        CheckCount(fig, what, s.errors.size(), "errors", s.values.size(), "values");
      }
      CheckValues(fig, s.values, what);
      CheckValues(fig, s.errors, what + " (errors)", Bound::kNonNegative);
    }
  } else if (const auto* scatter = std::get_if<ScatterPanels>(&fig.data)) {
    if (scatter->panels.empty()) Invalid(fig, "scatter figure has no panels");
    if (scatter->columns < 0) Invalid(fig, "scatter columns must be >= 0");
    for (const ScatterPanel& p : scatter->panels) {
      const std::string what = "scatter panel '" + p.title + "'";
      if (p.measured.empty()) Invalid(fig, what + " has no points");
      CheckCount(fig, what, p.predicted.size(), "predicted", p.measured.size(), "measured");
      CheckValues(fig, p.measured, what);
      CheckValues(fig, p.predicted, what);
    }
  } else if (const auto* heat = std::get_if<HeatMap>(&fig.data)) {
    if (heat->x_labels.empty() || heat->y_labels.empty()) Invalid(fig, "heat map has no cells");
    CheckCount(fig, "heat map", heat->values.size(), "rows", heat->y_labels.size(), "row labels");
    for (const auto& row : heat->values) {
      CheckCount(fig, "heat map row", row.size(), "values", heat->x_labels.size(), "column labels");
      for (double v : row) {
        if (std::isinf(v)) Invalid(fig, "heat map has an infinite value");
      }
    }
    if (heat->decimals < 0 || heat->decimals > 17) Invalid(fig, "decimals must be in [0, 17]");
  } else if (const auto* lines = std::get_if<LinePlot>(&fig.data)) {
    if (lines->series.empty()) Invalid(fig, "line plot has no series");
    for (const LineSeries& s : lines->series) {
      const std::string what = "line series '" + s.label + "'";
      if (s.x.empty()) Invalid(fig, what + " has no points");
      CheckCount(fig, what, s.y.size(), "y values", s.x.size(), "x values");
      CheckValues(fig, s.x, what + " (x)", lines->log_x ? Bound::kPositive : Bound::kAny);
      CheckValues(fig, s.y, what + " (y)", lines->log_y ? Bound::kPositive : Bound::kAny);
    }
  }
}

std::string FigureCsv(const Figure& fig) {
  ValidateFigure(fig);
  std::string out;
  if (const auto* bars = std::get_if<BarChart>(&fig.data)) {
    out = "category";
    for (const BarSeries& s : bars->series) {
      out += "," + QuoteCsv(s.label) + (s.errors.empty() ? "" : "," + QuoteCsv(s.label + "_err"));
    }
    out += "\n";
    for (std::size_t i = 0; i < bars->categories.size(); ++i) {
      out += QuoteCsv(bars->categories[i]);
      for (const BarSeries& s : bars->series) {
        out += "," + Num(s.values[i]) + (s.errors.empty() ? "" : "," + Num(s.errors[i]));
      }
      out += "\n";
    }
  } else if (const auto* scatter = std::get_if<ScatterPanels>(&fig.data)) {
    out = "panel_index,measured,predicted,panel\n";
    for (std::size_t p = 0; p < scatter->panels.size(); ++p) {
      const ScatterPanel& panel = scatter->panels[p];
      AppendPoints(p, panel.measured, panel.predicted, panel.title, &out);
    }
  } else if (const auto* heat = std::get_if<HeatMap>(&fig.data)) {
    out = "column,row,value,column_label,row_label\n";
    for (std::size_t r = 0; r < heat->y_labels.size(); ++r) {
      for (std::size_t c = 0; c < heat->x_labels.size(); ++c) {
        out += Int(c) + "," + Int(r) + "," + Num(heat->values[r][c]) + "," +
               QuoteCsv(heat->x_labels[c]) + "," + QuoteCsv(heat->y_labels[r]) + "\n";
      }
    }
  } else if (const auto* lines = std::get_if<LinePlot>(&fig.data)) {
    out = "series_index,x,y,series\n";
    for (std::size_t i = 0; i < lines->series.size(); ++i) {
      const LineSeries& series = lines->series[i];
      AppendPoints(i, series.x, series.y, series.label, &out);
    }
  }
  return out;
}

namespace {

enum class Terminal { kPngcairo, kPng, kChoose };

std::string TerminalCommand(bool pngcairo, int width, int height) {
  return "set terminal " + std::string(pngcairo ? "pngcairo" : "png") + " noenhanced size " +
         std::to_string(width) + "," + std::to_string(height) + (pngcairo ? " font 'Sans,11'" : "");
}

std::string Script(const Figure& fig, Terminal terminal) {
  ValidateFigure(fig);
  const auto [width, height] = Size(fig);
  std::string out = "# " + fig.name + ": generated by idcal from " + fig.name +
                    ".csv. Re-run in this directory with: gnuplot " + fig.name + ".gp\n";
  out += "reset\n";  // several scripts may share one gnuplot process
  if (terminal == Terminal::kChoose) {
    out += "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n  " +
           TerminalCommand(true, width, height) + "\n} else {\n  " +
           TerminalCommand(false, width, height) + "\n}\n";
  } else {
    out += TerminalCommand(terminal == Terminal::kPngcairo, width, height) + "\n";
  }
  out += "set output " + GnuplotString(fig.name + ".png") + "\n";
  out += "set datafile separator comma\nset colorsequence podo\n";
  const bool scatter = fig.kind() == FigureKind::kScatterPanels;
  if (!scatter && !fig.title.empty()) out += "set title " + GnuplotString(fig.title) + "\n";
  const std::string x_label = fig.x_label.empty() && scatter ? "measured" : fig.x_label;
  const std::string y_label = fig.y_label.empty() && scatter ? "predicted" : fig.y_label;
  if (!x_label.empty()) out += "set xlabel " + GnuplotString(x_label) + "\n";
  if (!y_label.empty()) out += "set ylabel " + GnuplotString(y_label) + "\n";
  if (const auto* bars = std::get_if<BarChart>(&fig.data)) out += BarScript(fig, *bars);
  if (const auto* s = std::get_if<ScatterPanels>(&fig.data)) out += ScatterScript(fig, *s);
  if (const auto* heat = std::get_if<HeatMap>(&fig.data)) out += HeatMapScript(fig, *heat);
  if (const auto* lines = std::get_if<LinePlot>(&fig.data)) out += LineScript(fig, *lines);
  return out + "unset output\n";
}

}  // namespace

std::string FigureScript(const Figure& fig, bool use_pngcairo) {
  return Script(fig, use_pngcairo ? Terminal::kPngcairo : Terminal::kPng);
}

std::string FigureScript(const Figure& fig) { return Script(fig, Terminal::kChoose); }

bool GnuplotAvailable() { return !FindGnuplot().empty(); }

std::vector<FigureFiles> RenderFigures(const std::vector<Figure>& figs, RunDirectory* run,
                                       const std::string& subdir) {
  if (run == nullptr) throw std::invalid_argument("RenderFigures: run directory is null");
  std::vector<FigureFiles> out;
  if (figs.empty()) return out;
  const std::string gnuplot = FindGnuplot();
  if (gnuplot.empty()) throw std::runtime_error("gnuplot not found: install gnuplot-nox");
  const std::string prefix = subdir.empty() ? "" : subdir + "/";
  std::vector<std::string> args = {"-d"};
  for (const Figure& fig : figs) {
    const std::string csv = FigureCsv(fig);  // validates
    const FigureFiles files{prefix + fig.name + ".csv", prefix + fig.name + ".gp",
                            prefix + fig.name + ".png"};
    run->WriteFile(files.csv, csv);
    run->WriteFile(files.script, FigureScript(fig));
    std::error_code ec;
    fs::remove(run->Path(files.png), ec);  // a stale picture never passes for a new one
    args.push_back(fig.name + ".gp");
    out.push_back(files);
  }
  std::string err;
  RunProcess(gnuplot, args, fs::path(run->Path(out.front().script)).parent_path().string(), &err);
  for (size_t k = 0; k < figs.size(); ++k) {
    std::error_code ec;
    const std::string png = run->Path(out[k].png);
    if (!fs::is_regular_file(png, ec) || fs::file_size(png, ec) == 0) {
      RenderFigure(figs[k], run, subdir);  // alone, to throw gnuplot's message for this one
    }
  }
  return out;
}

FigureFiles RenderFigure(const Figure& fig, RunDirectory* run, const std::string& subdir) {
  if (run == nullptr) throw std::invalid_argument("RenderFigure: run directory is null");
  const std::string csv = FigureCsv(fig);  // validates
  const std::string gnuplot = FindGnuplot();
  if (gnuplot.empty()) throw std::runtime_error("gnuplot not found: install gnuplot-nox");
  const std::string script = FigureScript(fig);
  const std::string prefix = subdir.empty() ? "" : subdir + "/";
  const FigureFiles files{prefix + fig.name + ".csv", prefix + fig.name + ".gp",
                          prefix + fig.name + ".png"};
  run->WriteFile(files.csv, csv);
  run->WriteFile(files.script, script);
  const std::string png_path = run->Path(files.png);
  std::error_code ec;
  fs::remove(png_path, ec);  // so that a stale picture never passes for a new one
  std::string err;
  const int status = RunProcess(gnuplot, {"-d", fig.name + ".gp"},
                                fs::path(run->Path(files.script)).parent_path().string(), &err);
  if (status != 0 || !fs::is_regular_file(png_path, ec) || fs::file_size(png_path, ec) == 0) {
    throw std::runtime_error("gnuplot failed on " + run->Path(files.script) + " (exit status " +
                             std::to_string(status) +
                             "): " + (err.empty() ? "no PNG written" : err));
  }
  return files;
}

}  // namespace idcal
