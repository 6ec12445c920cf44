// Per-pose errors: distribution (ECDF), pose order (drift) and the workspace.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>

#include "html_format.h"
#include "html_sections.h"
#include "html_svg.h"
#include "idcal/core/statistics.h"

namespace idcal {
namespace html {
namespace {

// The per-pose errors of one stage (nominal, geometric/calibrated, compensated).
struct Stage {
  std::string label;
  std::vector<double> values;  // one per pose, NaN when the pose has none
  int colour = 0;
};

// The per-pose errors a directory holds, in pose order.
struct PoseErrors {
  std::string note;               // where the values come from
  std::vector<std::string> sets;  // per pose: "train", "test" or ""
  std::vector<Stage> stages;      // the last one is the final error
  std::vector<double> x, y, z;    // positions [mm], empty when the files have none
  std::string position_label;
  std::string order_label = "pose (order in the file)";
  bool Empty() const { return sets.empty(); }
};

std::vector<double> Column(const CsvTable& t, const std::string& name) {
  std::vector<double> v;
  const int c = t.Column(name);
  for (std::size_t r = 0; r < t.rows.size(); ++r) v.push_back(t.Number(r, c));
  return v;
}

// calibrate's residuals.csv: the calibrated error of every pose, train then test.
PoseErrors FromResiduals(const CsvTable& t) {
  PoseErrors p;
  p.note = "residuals.csv: the calibrated model's error per pose, in file order";
  const int set = t.Column("set");
  for (const auto& row : t.rows)
    p.sets.push_back(set >= 0 ? row[static_cast<std::size_t>(set)] : "");
  p.stages.push_back({"calibrated", Column(t, "error_norm"), 0});
  p.x = Column(t, "calibrated_x");
  p.y = Column(t, "calibrated_y");
  p.z = Column(t, "calibrated_z");
  p.position_label = "calibrated position";
  return p;
}

// evaluate's poses.csv: nominal, geometric and compensated error of each evaluated pose.
PoseErrors FromEvaluation(const CsvTable& t) {
  PoseErrors p;
  p.note = "poses.csv: the evaluated poses in file order (registration poses left out)";
  const int set = t.Column("set");
  std::vector<std::size_t> keep;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (set < 0 || t.rows[r][static_cast<std::size_t>(set)] == "test") keep.push_back(r);
  }
  const auto pick = [&](const std::string& column) {
    std::vector<double> v;
    for (std::size_t r : keep) v.push_back(t.Number(r, t.Column(column)));
    return v;
  };
  p.sets.assign(keep.size(), "test");
  p.stages = {{"nominal", pick("nominal_error_norm"), 1},
              {"geometric", pick("geometric_error_norm"), 0},
              {"compensated", pick("compensated_error_norm"), 2}};
  return p;
}

// A run's predictions.csv: for its first model + learner + variant, each test pose's mean error
// over the splits that tested it, geometric (compensated - predicted residual, as
// fitted_pipeline.h defines compensated) and compensated; poses in id order.
PoseErrors FromPredictions(const CsvTable& t) {
  PoseErrors p;
  const int id = t.Column("id"), model = t.Column("model"), learner = t.Column("learner"),
            variant = t.Column("variant");
  if (id < 0 || model < 0 || learner < 0 || variant < 0 || t.rows.empty()) return p;
  const auto key = [&](std::size_t r) {
    return t.rows[r][static_cast<std::size_t>(model)] + " + " +
           t.rows[r][static_cast<std::size_t>(learner)] + " (" +
           t.rows[r][static_cast<std::size_t>(variant)] + ")";
  };
  const std::string first = key(0);
  struct Sum {
    double geometric = 0, compensated = 0, x = 0, y = 0, z = 0;
    int n = 0;
  };
  std::map<double, Sum> by_id;
  std::vector<int> c(9);
  const char* names[9] = {"pred_residual_x", "pred_residual_y", "pred_residual_z",
                          "compensated_x",   "compensated_y",   "compensated_z",
                          "measured_x",      "measured_y",      "measured_z"};
  for (int k = 0; k < 9; ++k) {
    c[static_cast<std::size_t>(k)] = t.Column(names[k]);
    if (c[static_cast<std::size_t>(k)] < 0) return p;
  }
  int splits = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (key(r) != first) continue;
    double v[9];
    for (int k = 0; k < 9; ++k) v[k] = t.Number(r, c[static_cast<std::size_t>(k)]);
    double g = 0, e = 0;
    for (int a = 0; a < 3; ++a) {
      g += std::pow(v[6 + a] - (v[3 + a] - v[a]), 2);
      e += std::pow(v[6 + a] - v[3 + a], 2);
    }
    Sum& s = by_id[t.Number(r, id)];
    s.geometric += std::sqrt(g);
    s.compensated += std::sqrt(e);
    s.x = v[6];
    s.y = v[7];
    s.z = v[8];
    splits = std::max(splits, ++s.n);
  }
  Stage geometric{"geometric", {}, 0}, compensated{"compensated", {}, 2};
  for (const auto& [pose, s] : by_id) {
    geometric.values.push_back(s.geometric / s.n);
    compensated.values.push_back(s.compensated / s.n);
    p.x.push_back(s.x);
    p.y.push_back(s.y);
    p.z.push_back(s.z);
    p.sets.push_back("test");
  }
  p.stages = {geometric, compensated};
  p.position_label = "measured position";
  p.order_label = "pose (in id order)";
  p.note = "predictions.csv, " + first +
           ": each test pose's mean error over the splits that "
           "tested it (up to " +
           std::to_string(splits) +
           "), poses in id order; geometric = "
           "measured \xE2\x88\x92 (compensated \xE2\x88\x92 predicted residual)";
  return p;
}

std::string Ecdf(const PoseErrors& p, const ReportSources& s) {
  Plot plot;
  plot.name = "ecdf";
  plot.title = "Distribution of the per-pose error (empirical CDF)";
  plot.x_label = "position error [mm]";
  plot.y_label = "share of poses";
  plot.legend_bottom = true;
  int colour = 0;
  for (const Stage& stage : p.stages) {
    for (const std::string set : {"train", "test"}) {
      std::vector<double> v;
      for (std::size_t i = 0; i < stage.values.size(); ++i) {
        if (p.sets[i] == set && std::isfinite(stage.values[i])) v.push_back(stage.values[i]);
      }
      if (v.empty()) continue;
      std::sort(v.begin(), v.end());
      PlotSeries series = Series(stage.label + ", " + set + " (" + std::to_string(v.size()) + ")",
                                 SeriesStyle::kStep, p.stages.size() > 1 ? stage.colour : colour++);
      series.x = v;
      for (std::size_t k = 0; k < v.size(); ++k) series.y.push_back((k + 1.0) / v.size());
      plot.series.push_back(series);
    }
  }
  // calibrate's files have no per-pose nominal errors: its statistics as reference lines.
  double v = 0;
  if (s.kind == ReportKind::kCalibration) {
    if (NumberAt(s.metrics, "nominal_train.mean_mm", &v))
      plot.markers.push_back({v, "nominal train mean", 1});
    if (NumberAt(s.metrics, "nominal_train.p95_mm", &v))
      plot.markers.push_back({v, "nominal train p95", 4});
  }
  return SvgPlot(plot);
}

std::string Drift(const PoseErrors& p) {
  Plot plot;
  plot.name = "drift";
  plot.title = "Error per pose in pose order (drift)";
  plot.x_label = p.order_label;
  plot.y_label = "position error [mm]";
  for (const Stage& stage : p.stages) {
    for (const std::string set : {"train", "test"}) {
      PlotSeries series = Series(stage.label + ", " + set, SeriesStyle::kPoints, stage.colour);
      if (p.stages.size() == 1 && set == "test") series.colour = 1;
      for (std::size_t i = 0; i < stage.values.size(); ++i) {
        if (p.sets[i] != set) continue;
        series.x.push_back(static_cast<double>(i + 1));
        series.y.push_back(stage.values[i]);
      }
      if (!series.x.empty()) plot.series.push_back(series);
    }
  }
  return SvgPlot(plot);
}

std::string Workspace(const PoseErrors& p) {
  if (p.x.empty()) return "";
  const Stage& final_stage = p.stages.back();
  // The colour scale ends at the 95th percentile, so that a few large errors do not flatten it.
  std::vector<double> finite;
  for (double v : final_stage.values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.empty()) return "";
  const double lo = *std::min_element(finite.begin(), finite.end()), hi = Quantile(finite, 0.95);
  std::string out = "<div class=\"panels\">";
  for (const auto& [name, axis, label] :
       {std::tuple{"workspace_xy", &p.y, "y"}, std::tuple{"workspace_xz", &p.z, "z"}}) {
    Plot plot;
    plot.name = name;
    plot.title = std::string("Workspace, x\xE2\x80\x93") + label + " projection, coloured by the " +
                 final_stage.label + " error";
    plot.x_label = "x [mm] (" + p.position_label + ")";
    plot.y_label = std::string(label) + " [mm]";
    plot.width = 420;
    plot.height = 340;
    plot.y_from_zero = false;
    plot.colour_label = final_stage.label + " error [mm] (to its p95)";
    plot.colour_min = lo;
    plot.colour_max = hi;
    PlotSeries points = Series("", SeriesStyle::kPoints, 0);
    points.x = p.x;
    points.y = *axis;
    points.colour_values = final_stage.values;
    plot.series.push_back(points);
    out += SvgPlot(plot);
  }
  return out + "</div>";
}

std::string DriftTable(const ReportSources& s) {
  const ConfigNode* drift = At(s.metrics, "drift");
  if (drift == nullptr || !drift->IsList()) return "";
  HtmlTable t;
  t.caption = "Drift over pose order (metrics.json drift; slopes in mm per 1000 poses)";
  t.header = {"session",
              "poses",
              "correlation with |error|",
              "slope x",
              "slope y",
              "slope z",
              "shift first \xE2\x86\x92 last quarter [mm]"};
  t.numeric = {false, true, true, true, true, true, true};
  for (std::size_t i = 0; i < drift->Size(); ++i) {
    const std::string k = Join("drift", i);
    const std::string session = TextAt(s.metrics, k + ".session");
    t.rows.push_back({EscapeHtml(session.empty() ? "(all)" : session),
                      NumSpan(s.metrics, "metrics.json", k + ".poses", Fmt::kInt),
                      NumSpan(s.metrics, "metrics.json", k + ".order_correlation", Fmt::kRatio),
                      NumSpan(s.metrics, "metrics.json", k + ".slope_mm_per_1000.0", Fmt::kMm),
                      NumSpan(s.metrics, "metrics.json", k + ".slope_mm_per_1000.1", Fmt::kMm),
                      NumSpan(s.metrics, "metrics.json", k + ".slope_mm_per_1000.2", Fmt::kMm),
                      NumSpan(s.metrics, "metrics.json", k + ".shift_mm", Fmt::kMm)});
  }
  return t.Render();
}

}  // namespace

std::string PoseSection(const ReportSources& s) {
  PoseErrors p;
  if (const CsvTable* t = s.Table("residuals.csv");
      t != nullptr && s.kind == ReportKind::kCalibration) {
    p = FromResiduals(*t);
  } else if (const CsvTable* e = s.Table("poses.csv");
             e != nullptr && s.kind == ReportKind::kEvaluation) {
    p = FromEvaluation(*e);
  } else if (const CsvTable* r = s.Table("predictions.csv"); r != nullptr) {
    p = FromPredictions(*r);
  }
  if (p.Empty()) return Section("poses", "Errors per pose", DriftTable(s));
  return Section("poses", "Errors per pose",
                 Note(p.note) + Ecdf(p, s) + Drift(p) + DriftTable(s) + Workspace(p));
}

}  // namespace html
}  // namespace idcal
