// The sections about the calibration itself: parameters, identifiability, outliers, joint
// coverage and the residual spectrum.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "html_format.h"
#include "html_sections.h"
#include "html_svg.h"
#include "idcal/core/statistics.h"

namespace idcal {
namespace html {
namespace {

const std::string kYaml = "calibration.yaml";

// A small strip: the band +-2 sigma around 0 and the delta as a dot, on a scale of
// max(|delta|, 3 sigma).
std::string DeltaBar(double delta, double sigma) {
  if (!std::isfinite(delta) || !std::isfinite(sigma) || sigma <= 0) return "";
  const double scale = 1.1 * std::max(std::abs(delta), 3 * sigma), w = 120, c = w / 2;
  const auto px = [&](double v) { return c + v / scale * (w / 2 - 4); };
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << "<svg class=\"deltabar\" viewBox=\"0 0 120 12\" width=\"120\" height=\"12\" role=\"img\" "
       "aria-label=\"delta against two standard deviations\"><rect class=\"band\" x=\""
    << px(-2 * sigma) << "\" y=\"2\" width=\"" << px(2 * sigma) - px(-2 * sigma)
    << "\" height=\"8\"/><line class=\"zero\" x1=\"" << c << "\" x2=\"" << c
    << "\" y1=\"0\" y2=\"12\"/><circle class=\"" << (std::abs(delta) > 2 * sigma ? "out" : "in")
    << "\" cx=\"" << px(delta) << "\" cy=\"6\" r=\"3\"/></svg>";
  return s.str();
}

std::string ParameterTable(const ReportSources& s) {
  const ConfigNode* params = At(s.calibration, "parameters");
  if (params == nullptr || !params->IsList()) return "";
  HtmlTable t;
  t.header = {"parameter",
              "unit",
              "nominal",
              "identified",
              "delta",
              "std-dev",
              "|delta| / std-dev",
              "delta against \xC2\xB1"
              "2 std-dev",
              "status"};
  t.numeric = {false, false, true, true, true, true, true, false, false};
  t.css_class = "parameters";
  int fixed = 0;
  for (std::size_t i = 0; i < params->Size(); ++i) {
    const std::string k = Join("parameters", i);
    const std::string unit = TextAt(s.calibration, k + ".unit");
    const Fmt fmt = FormatOfUnit(unit);
    const bool is_fixed = TextAt(s.calibration, k + ".fixed") == "true";
    fixed += is_fixed;
    double delta = NAN, sigma = NAN;
    NumberAt(s.calibration, k + ".delta", &delta);
    NumberAt(s.calibration, k + ".stddev", &sigma);
    const bool has_sigma = !is_fixed && sigma > 0;
    const std::string status = is_fixed ? "<td class=\"fixed\">fixed</td>" : "<td>free</td>";
    t.rows.push_back({"<th>" + EscapeHtml(TextAt(s.calibration, k + ".name")) + "</th>",
                      EscapeHtml(unit), NumSpan(s.calibration, kYaml, k + ".nominal", fmt),
                      NumSpan(s.calibration, kYaml, k + ".value", fmt),
                      NumSpan(s.calibration, kYaml, k + ".delta", fmt),
                      NumSpan(s.calibration, kYaml, k + ".stddev", fmt),
                      has_sigma ? DerivedSpan(std::abs(delta) / sigma, Fmt::kRatio) : "",
                      has_sigma ? DeltaBar(delta, sigma) : "", status});
  }
  std::ostringstream note;
  note << params->Size() << " parameters, " << params->Size() - static_cast<std::size_t>(fixed)
       << " identified, " << fixed
       << " fixed at their nominal values (not identifiable from these poses, or fixed on "
          "request). The strip shows each delta (dot, orange beyond 2 std-dev) against the band "
          "\xC2\xB1"
          "2 std-dev around 0. Values from calibration.yaml.";
  return Note(note.str()) + t.Render();
}

std::string IdentifiabilityRows(const std::vector<CalibrationRef>& refs, const ReportSources& s) {
  HtmlTable t;
  t.caption = "Identification Jacobian at the nominal parameters (columns scaled to unit norm)";
  t.header = {"model", "parameters", "rank", "free", "condition number", "O1", "O2", "O3", "O4"};
  t.numeric = {false, true, true, true, true, true, true, true, true};
  const auto row = [&](const std::string& model, const ConfigNode& root, const std::string& src,
                       const std::string& path) {
    std::vector<std::string> cells = {EscapeHtml(model)};
    for (const char* k : {"parameters", "rank", "free"})
      cells.push_back(NumSpan(root, src, Join(path, k), Fmt::kInt));
    cells.push_back(NumSpan(root, src, Join(path, "condition_number"), Fmt::kSig));
    for (const char* k : {"o1", "o2", "o3", "o4"})
      cells.push_back(NumSpan(root, src, Join(path, k), Fmt::kSig));
    t.rows.push_back(cells);
  };
  for (const CalibrationRef& c : refs) row(c.model, *c.root, c.src, c.Key("identifiability"));
  if (s.kind == ReportKind::kBundle && At(s.calibration, "identifiability") != nullptr) {
    row(TextAt(s.calibration, "model"), s.calibration, kYaml, "identifiability");
  }
  return t.Render();
}

std::string SingularValues(const CalibrationRef& c) {
  const ConfigNode* values = At(*c.root, c.Key("identifiability.singular_values"));
  if (values == nullptr || values->Size() == 0) return "";
  PlotSeries bars = Series("singular value", SeriesStyle::kBars, 0);
  int zero = 0;
  for (std::size_t i = 0; i < values->Size(); ++i) {
    double v = 0;
    if (!values->At(i).IsScalar() || !ParseNumberText(values->At(i).text(), &v)) continue;
    zero += v <= 0;
    bars.x.push_back(static_cast<double>(i + 1));
    bars.y.push_back(v);
  }
  Plot plot;
  plot.name = "singular_values_" + c.model;
  plot.title = "Singular values of the scaled identification Jacobian, " + c.model +
               (zero > 0 ? " (" + std::to_string(zero) + " zero values not drawn)" : "");
  plot.x_label = "index";
  plot.y_label = "singular value";
  plot.log_y = true;
  plot.height = 240;
  plot.series.push_back(bars);
  std::string fixed = ListText(At(*c.root, c.Key("identifiability.fixed")));
  return SvgPlot(plot) + (fixed.empty() ? "" : Note("Fixed (" + c.model + "): " + fixed));
}

std::string SolverRows(const std::vector<CalibrationRef>& refs, const ReportSources& s) {
  HtmlTable t;
  t.caption = "Solver";
  t.header = {"model", "usable", "converged", "iterations", "seconds", "message"};
  t.numeric = {false, false, false, true, true, false};
  const auto row = [&](const std::string& model, const ConfigNode& root, const std::string& src,
                       const std::string& path) {
    if (At(root, path) == nullptr) return;
    t.rows.push_back({EscapeHtml(model), EscapeHtml(TextAt(root, Join(path, "usable"))),
                      EscapeHtml(TextAt(root, Join(path, "converged"))),
                      NumSpan(root, src, Join(path, "iterations"), Fmt::kInt),
                      NumSpan(root, src, Join(path, "seconds"), Fmt::kSig),
                      EscapeHtml(TextAt(root, Join(path, "message")))});
  };
  for (const CalibrationRef& c : refs) row(c.model, *c.root, c.src, c.Key("solver"));
  if (s.kind == ReportKind::kBundle)
    row(TextAt(s.calibration, "model"), s.calibration, kYaml, "solver");
  return t.Render();
}

std::string RegistrationTable(const ConfigNode& root,
                              const std::string& src,
                              const std::string& path,
                              const std::string& caption) {
  if (At(root, path) == nullptr) return "";
  HtmlTable t;
  t.caption = caption;
  t.header = {"quantity", "value"};
  t.numeric = {false, true};
  const auto add = [&](const std::string& label, const std::string& key, Fmt fmt) {
    if (At(root, Join(path, key)) != nullptr)
      t.rows.push_back({EscapeHtml(label), NumSpan(root, src, Join(path, key), fmt)});
  };
  t.rows.push_back({"frame", EscapeHtml(TextAt(root, Join(path, "frame")))});
  add("poses", "poses", Fmt::kInt);
  add("mean before [mm] (closed-form start)", "start_mean_mm", Fmt::kMm);
  add("mean [mm]", "mean_mm", Fmt::kMm);
  add("rms [mm]", "rms_mm", Fmt::kMm);
  add("max [mm]", "max_mm", Fmt::kMm);
  add("condition number", "condition_number", Fmt::kSig);
  add("predicted std-dev of the tool point [mm]", "predicted_std_mm", Fmt::kMm);
  const char* names[6] = {"tx [mm]", "ty [mm]", "tz [mm]", "rx [rad]", "ry [rad]", "rz [rad]"};
  for (int k = 0; k < 6; ++k) {
    add("instrument \xE2\x86\x90 base " + std::string(names[k]),
        "instrument_T_base." + std::to_string(k), k < 3 ? Fmt::kMm : Fmt::kRad);
  }
  if (!TextAt(root, Join(path, "determined")).empty()) {
    t.rows.push_back({"determined", EscapeHtml(TextAt(root, Join(path, "determined")))});
  }
  return t.Render();
}

std::string WarningList(const ConfigNode& root, const std::string& path, const std::string& what) {
  const ConfigNode* list = At(root, path);
  if (list == nullptr || list->Size() == 0) return "";
  std::string out = "<p>Warnings" + (what.empty() ? "" : " (" + EscapeHtml(what) + ")") +
                    ":</p><ul class=\"warnings\">";
  for (const ConfigNode& w : list->items()) out += "<li>" + EscapeHtml(w.text()) + "</li>";
  return out + "</ul>";
}

std::string OutlierTable(const CalibrationRef& c) {
  const ConfigNode* list = At(*c.root, c.Key("outliers"));
  if (list == nullptr) return "";
  if (list->Size() == 0) return Note("No outlier poses (" + c.model + ").");
  HtmlTable t;
  t.caption = "Outlier poses (" + c.model + ")";
  t.header = {"id", "line", "residual [mm]", "z", "rejected"};
  t.numeric = {true, true, true, true, false};
  for (std::size_t i = 0; i < list->Size(); ++i) {
    const std::string k = c.Key(Join("outliers", i));
    t.rows.push_back({NumSpan(*c.root, c.src, k + ".id", Fmt::kInt),
                      NumSpan(*c.root, c.src, k + ".line", Fmt::kInt),
                      NumSpan(*c.root, c.src, k + ".residual_mm", Fmt::kMm),
                      NumSpan(*c.root, c.src, k + ".z", Fmt::kRatio),
                      EscapeHtml(TextAt(*c.root, k + ".rejected"))});
  }
  return t.Render() +
         Note(
             "Training poses whose residual lies more than calibration.outlier_threshold "
             "robust standard deviations (1.4826 MAD) above the median; z is that distance.");
}

std::string TermReach(const CalibrationRef& c) {
  const std::string k = c.Key("term_reach");
  if (At(*c.root, k) == nullptr) return "";
  HtmlTable t;
  t.caption = "How far the error terms move the tool point (" + c.model + ")";
  t.header = {"on the training poses, max [mm]", "within the joint limits, max [mm]",
              "within the joint limits, p95 [mm]", "extrapolates"};
  t.numeric = {true, true, true, false};
  t.rows.push_back({NumSpan(*c.root, c.src, k + ".training_max_mm", Fmt::kMm),
                    NumSpan(*c.root, c.src, k + ".workspace_max_mm", Fmt::kMm),
                    NumSpan(*c.root, c.src, k + ".workspace_p95_mm", Fmt::kMm),
                    EscapeHtml(TextAt(*c.root, k + ".extrapolates"))});
  return t.Render();
}

// Range rows and a table of a support object's joints (min, max, p01, p99).
std::string SupportFromMetrics(const CalibrationRef& c) {
  const std::string k = c.Key("support");
  const ConfigNode* joints = At(*c.root, k + ".joints");
  if (joints == nullptr) return "";
  std::vector<RangeRow> rows;
  HtmlTable t;
  t.header = {"joint", "min [rad]", "p01 [rad]", "p99 [rad]", "max [rad]"};
  t.numeric = {false, true, true, true, true};
  for (std::size_t j = 0; j < joints->Size(); ++j) {
    const std::string jk = Join(k + ".joints", j);
    RangeRow r;
    r.label = "q" + TextAt(*c.root, jk + ".joint");
    NumberAt(*c.root, jk + ".min", &r.lo);
    NumberAt(*c.root, jk + ".max", &r.hi);
    r.has_inner =
        NumberAt(*c.root, jk + ".p01", &r.inner_lo) && NumberAt(*c.root, jk + ".p99", &r.inner_hi);
    rows.push_back(r);
    t.rows.push_back({EscapeHtml(r.label)});
    for (const char* q : {".min", ".p01", ".p99", ".max"})
      t.rows.back().push_back(NumSpan(*c.root, c.src, jk + q, Fmt::kRad));
  }
  std::string shares;
  double v = 0;
  if (NumberAt(*c.root, k + ".test_outside_share", &v)) {
    shares += "Test poses outside the training ranges: " +
              NumSpan(*c.root, c.src, k + ".test_outside_share", Fmt::kPercent);
  }
  if (NumberAt(*c.root, k + ".test_far_share", &v)) {
    shares += "; far from every training pose: " +
              NumSpan(*c.root, c.src, k + ".test_far_share", Fmt::kPercent);
  }
  return SvgRangeBars("coverage_" + c.model, "Joint ranges of the training poses (" + c.model + ")",
                      "joint angle [rad]", rows, "light: min to max, dark: 1 % to 99 % quantile") +
         (shares.empty() ? "" : "<p>" + shares + ".</p>") + t.Render();
}

// A bundle: the joint ranges of training_poses.csv against the robot's joint limits.
std::string SupportFromBundle(const ReportSources& s) {
  const CsvTable* poses = s.Table("training_poses.csv");
  if (poses == nullptr) return "";
  std::vector<RangeRow> rows;
  HtmlTable t;
  t.header = {"joint",     "lower limit [rad]", "min [rad]",        "p01 [rad]",
              "p99 [rad]", "max [rad]",         "upper limit [rad]"};
  t.numeric = {false, true, true, true, true, true, true};
  for (int j = 1; poses->Column("q" + std::to_string(j)) >= 0; ++j) {
    std::vector<double> q;
    for (std::size_t r = 0; r < poses->rows.size(); ++r)
      q.push_back(poses->Number(r, poses->Column("q" + std::to_string(j))));
    RangeRow row;
    row.label = "q" + std::to_string(j);
    row.lo = *std::min_element(q.begin(), q.end());
    row.hi = *std::max_element(q.begin(), q.end());
    row.has_inner = true;
    row.inner_lo = Quantile(q, 0.01);
    row.inner_hi = Quantile(q, 0.99);
    const std::string lk = Join("robot.joints", static_cast<std::size_t>(j - 1));
    row.has_limits = NumberAt(s.bundle, lk + ".lower", &row.limit_lo) &&
                     NumberAt(s.bundle, lk + ".upper", &row.limit_hi);
    rows.push_back(row);
    t.rows.push_back({row.label, NumSpan(s.bundle, "bundle.json", lk + ".lower", Fmt::kRad),
                      DerivedSpan(row.lo, Fmt::kRad), DerivedSpan(row.inner_lo, Fmt::kRad),
                      DerivedSpan(row.inner_hi, Fmt::kRad), DerivedSpan(row.hi, Fmt::kRad),
                      NumSpan(s.bundle, "bundle.json", lk + ".upper", Fmt::kRad)});
  }
  return SvgRangeBars(
             "coverage_bundle",
             "Joint ranges of the bundle's training poses within the joint limits",
             "joint angle [rad]", rows,
             "light: min to max, dark: 1 % to 99 % quantile, whiskers: the robot's limits") +
         t.Render();
}

}  // namespace

std::string ParameterSection(const ReportSources& s) {
  return Section("parameters", "Identified parameters", ParameterTable(s));
}

std::string IdentifiabilitySection(const ReportSources& s) {
  const std::vector<CalibrationRef> refs = Calibrations(s);
  std::string body = IdentifiabilityRows(refs, s);
  for (const CalibrationRef& c : refs) body += SingularValues(c);
  body += SolverRows(refs, s);
  for (const CalibrationRef& c : refs) {
    body += RegistrationTable(*c.root, c.src, c.Key("registration"),
                              "Registration of the instrument frame (" + c.model + ")");
  }
  if (s.kind == ReportKind::kEvaluation) {
    body += RegistrationTable(s.metrics, "metrics.json", "reregistration",
                              "Re-registration of the frame");
  }
  return Section("identifiability", "Identifiability, solver and frame", body);
}

std::string OutlierSection(const ReportSources& s) {
  std::string body;
  for (const CalibrationRef& c : Calibrations(s)) {
    body += OutlierTable(c);
    if (const ConfigNode* r = At(*c.root, c.Key("rejected_per_split")); r != nullptr) {
      body += "<p>Poses rejected per split (" + EscapeHtml(c.model) +
              "): " + EscapeHtml(ListText(r)) + "</p>";
    }
    body += TermReach(c);
    body += WarningList(*c.root, c.Key("warnings"), c.model);
  }
  if (s.kind == ReportKind::kEvaluation) {
    body += WarningList(s.metrics, "warnings", "");
    if (const CsvTable* p = s.Table("poses.csv")) {
      const int c = p->Column("extrapolation");
      std::map<std::string, int> counts;
      for (std::size_t r = 0; c >= 0 && r < p->rows.size(); ++r) {
        if (!p->rows[r][static_cast<std::size_t>(c)].empty())
          ++counts[p->rows[r][static_cast<std::size_t>(c)]];
      }
      std::string list;
      for (const auto& [why, n] : counts)
        list += "<li>" + EscapeHtml(why) + ": " + std::to_string(n) + " poses</li>";
      body += list.empty()
                  ? Note("No evaluated pose is flagged as an extrapolation (poses.csv).")
                  : "<p>Poses flagged as extrapolations (poses.csv):</p><ul>" + list + "</ul>";
    }
  }
  return Section("outliers", "Outliers, rejected poses and warnings", body);
}

std::string CoverageSection(const ReportSources& s) {
  std::string body;
  for (const CalibrationRef& c : Calibrations(s)) body += SupportFromMetrics(c);
  if (s.kind == ReportKind::kBundle) body += SupportFromBundle(s);
  if (s.kind == ReportKind::kEvaluation && At(s.metrics, "support") != nullptr) {
    body += "<p>Evaluated poses outside the bundle's training joint ranges: " +
            NumSpan(s.metrics, "metrics.json", "support.outside_share", Fmt::kPercent) +
            "; far from every training pose: " +
            NumSpan(s.metrics, "metrics.json", "support.far_share", Fmt::kPercent) + ".</p>";
  }
  if (!body.empty() && (s.kind == ReportKind::kCalibration || s.kind == ReportKind::kRun)) {
    body += Note(
        "The outputs record the test poses' share outside these ranges, not their joint "
        "values.");
  }
  return Section("coverage", "Joint coverage", body);
}

std::string SpectrumSection(const ReportSources& s) {
  const CsvTable* t = s.Table("spectrum.csv");
  std::string body;
  if (t != nullptr && !t->header.empty()) {
    // The first column names the series: "residual" (calibrate) or "model" (a run).
    const int series = 0, joint = t->Column("joint"), order = t->Column("order"),
              rms = t->Column("rms_um");
    std::map<int, std::map<std::string, PlotSeries>> panels;
    for (std::size_t r = 0; joint >= 0 && order >= 0 && rms >= 0 && r < t->rows.size(); ++r) {
      const std::string& name = t->rows[r][series];
      auto& panel = panels[static_cast<int>(t->Number(r, joint))];
      PlotSeries& ps = panel[name];
      if (ps.label.empty()) {
        ps.label = name;
        ps.style = SeriesStyle::kBars;
        ps.colour = static_cast<int>(panel.size()) - 1;
      }
      ps.x.push_back(t->Number(r, order));
      ps.y.push_back(t->Number(r, rms));
    }
    body += "<div class=\"panels small\">";
    for (auto& [j, by_name] : panels) {
      Plot plot;
      plot.name = "spectrum_q" + std::to_string(j);
      plot.title = "Joint " + std::to_string(j) + ": RMS position error explained per order";
      plot.x_label = "order (cycles per revolution)";
      plot.y_label = "RMS [\xC2\xB5m]";
      plot.width = 420;
      plot.height = 220;
      for (auto& [name, ps] : by_name) plot.series.push_back(ps);
      body += SvgPlot(plot);
    }
    body += "</div>" + Note(
                           "spectrum.csv: each order's best single cos/sin pair through the "
                           "joint's Jacobian (amplitude, RMS explained, share).");
  }
  for (const CalibrationRef& c : Calibrations(s)) {
    const ConfigNode* joints = At(*c.root, c.Key("spectrum.joints"));
    if (joints == nullptr) continue;
    HtmlTable table;
    table.caption = "Strongest orders of the residual per joint (" + c.model + ")";
    table.header = {"joint", "order", "amplitude [\xC2\xB5rad]", "RMS [\xC2\xB5m]", "share"};
    table.numeric = {false, true, true, true, true};
    for (std::size_t j = 0; j < joints->Size(); ++j) {
      const ConfigNode* strongest = At(joints->At(j), "strongest");
      for (std::size_t k = 0;
           strongest != nullptr && k < std::min<std::size_t>(3, strongest->Size()); ++k) {
        const std::string key = c.Key(Join(Join(Join("spectrum.joints", j), "strongest"), k));
        table.rows.push_back({k == 0 ? "q" + EscapeHtml(TextAt(joints->At(j), "joint")) : "",
                              NumSpan(*c.root, c.src, key + ".order", Fmt::kInt),
                              NumSpan(*c.root, c.src, key + ".amplitude_urad", Fmt::kSig),
                              NumSpan(*c.root, c.src, key + ".rms_um", Fmt::kSig),
                              NumSpan(*c.root, c.src, key + ".share", Fmt::kPercent)});
      }
    }
    body += table.Render();
  }
  return Section("spectrum", "Residual spectrum per joint", body);
}

}  // namespace html
}  // namespace idcal
