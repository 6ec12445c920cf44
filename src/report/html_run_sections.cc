// The sections of a run: learners, paired tests, learning curves, ablation, term selection,
// joint maps, and the run's PNG figures.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "html_format.h"
#include "html_sections.h"
#include "html_svg.h"

namespace idcal {
namespace html {
namespace {

const std::string kMetrics = "metrics.json";

// One column of a table over a list of maps: a number (with its "_std" sibling when with_std),
// a scalar as text, or a map of settings as "key=value, ...".
struct ListColumn {
  enum class Kind { kNumber, kText, kSettings };
  std::string header;
  std::string key;  // relative to the list item
  Kind kind = Kind::kNumber;
  Fmt fmt = Fmt::kMm;
  bool with_std = false;
};

ListColumn Num(std::string header, std::string key, Fmt fmt = Fmt::kMm, bool with_std = false) {
  return {std::move(header), std::move(key), ListColumn::Kind::kNumber, fmt, with_std};
}
ListColumn Txt(std::string header, std::string key) {
  return {std::move(header), std::move(key), ListColumn::Kind::kText, Fmt::kMm, false};
}

std::string SettingsText(const ConfigNode* node) {
  std::string out;
  if (node == nullptr || !node->IsMap()) return out;
  for (const ConfigNode::Entry& e : node->entries()) {
    out += (out.empty() ? "" : ", ") + e.key + "=" +
           (e.value.IsScalar() ? e.value.text() : ToFlowYamlText(e.value));
  }
  return out;
}

std::string ListTable(const std::string& caption,
                      const std::string& list_path,
                      const std::vector<ListColumn>& columns,
                      const ConfigNode& root,
                      const std::string& src) {
  const ConfigNode* list = At(root, list_path);
  if (list == nullptr || !list->IsList()) return "";
  HtmlTable t;
  t.caption = caption;
  for (const ListColumn& c : columns) {
    t.header.push_back(c.header);
    t.numeric.push_back(c.kind == ListColumn::Kind::kNumber);
  }
  for (std::size_t i = 0; i < list->Size(); ++i) {
    const std::string item = Join(list_path, i);
    std::vector<std::string> row;
    for (const ListColumn& c : columns) {
      const std::string key = Join(item, c.key);
      switch (c.kind) {
        case ListColumn::Kind::kNumber:
          row.push_back(c.with_std ? MeanStdSpans(root, src, key, key + "_std", c.fmt)
                                   : NumSpan(root, src, key, c.fmt));
          break;
        case ListColumn::Kind::kText:
          row.push_back(EscapeHtml(ListText(At(root, key))));
          break;
        case ListColumn::Kind::kSettings:
          row.push_back(EscapeHtml(SettingsText(At(root, key))));
          break;
      }
    }
    t.rows.push_back(row);
  }
  return t.Render();
}

std::string Learners(const ReportSources& s) {
  return ListTable("Learners on the test poses (mean \xC2\xB1 std over the splits)", "learners",
                   {Txt("learner", "name"), Txt("model", "model"), Txt("variant", "variant"),
                    Num("residual MAE [mm]", "residual.test.mae", Fmt::kMm, true),
                    Num("residual MSE [mm\xC2\xB2]", "residual.test.mse", Fmt::kMm, true),
                    Num("residual R\xC2\xB2", "residual.test.r2", Fmt::kMm, true),
                    Num("compensated mean [mm]", "compensated.test.mean_mm", Fmt::kMm, true),
                    Num("compensated p95 [mm]", "compensated.test.p95_mm", Fmt::kMm, true),
                    Num("compensated max [mm]", "compensated.test.max_mm", Fmt::kMm, true),
                    Num("stacking kept", "stacking.kept", Fmt::kInt),
                    Num("of", "stacking.evaluated", Fmt::kInt)},
                   s.metrics, kMetrics);
}

// One row per compared metric of each entry of a paired-comparison list.
std::string Paired(const ReportSources& s,
                   const std::string& list_path,
                   const std::string& caption) {
  const ConfigNode* list = At(s.metrics, list_path);
  if (list == nullptr || list->Size() == 0) return "";
  HtmlTable t;
  t.caption = caption;
  t.header = {"comparison", "metric", "n",    "mean difference", "median difference",
              "wins a",     "wins b", "ties", "Wilcoxon p"};
  t.numeric = {false, false, true, true, true, true, true, true, true};
  for (std::size_t i = 0; i < list->Size(); ++i) {
    const ConfigNode& entry = list->At(i);
    std::string name = TextAt(entry, "a") + " vs " + TextAt(entry, "b");
    if (!TextAt(entry, "learner").empty())
      name = TextAt(entry, "model") + " + " + TextAt(entry, "learner") + ": " + name;
    for (const ConfigNode::Entry& metric : entry.entries()) {
      if (!metric.value.IsMap() || metric.value.Find("wilcoxon_p") == nullptr) continue;
      const std::string k = Join(Join(list_path, i), metric.key);
      std::vector<std::string> row = {EscapeHtml(name), EscapeHtml(metric.key),
                                      NumSpan(s.metrics, kMetrics, k + ".n", Fmt::kInt)};
      for (const char* d : {".mean_difference", ".median_difference"})
        row.push_back(NumSpan(s.metrics, kMetrics, k + d, Fmt::kMm));
      for (const char* w : {".wins_a", ".wins_b", ".ties"})
        row.push_back(NumSpan(s.metrics, kMetrics, k + w, Fmt::kInt));
      row.push_back(NumSpan(s.metrics, kMetrics, k + ".wilcoxon_p", Fmt::kP));
      t.rows.push_back(row);
    }
  }
  return t.Render() +
         Note(
             "Differences a \xE2\x88\x92 b over the same splits (lower is better for errors); "
             "two-sided Wilcoxon signed-rank test.");
}

// The learning curve: mean test error against the training-set size, per stage and selection rule.
std::string LearningCurve(const ReportSources& s) {
  const ConfigNode* curve = At(s.metrics, "learning_curve");
  if (curve == nullptr || curve->Size() == 0) return "";
  std::map<std::string, PlotSeries> series;
  HtmlTable t;
  t.caption = "Learning curve: test error (mean \xC2\xB1 std over the repeats)";
  t.header = {"training poses", "selection", "stage", "mean [mm]", "p95 [mm]", "max [mm]"};
  t.numeric = {true, false, false, true, true, true};
  for (std::size_t i = 0; i < curve->Size(); ++i) {
    const std::string item = Join("learning_curve", i);
    double size = 0;
    NumberAt(s.metrics, item + ".train_size", &size);
    const std::string selection = TextAt(s.metrics, item + ".selection");
    std::vector<std::pair<std::string, std::string>> stages = {{"nominal", item + ".nominal.test"}};
    for (const char* group : {"geometric", "compensated"}) {
      const ConfigNode* g = At(s.metrics, item + "." + group);
      for (std::size_t k = 0; g != nullptr && g->IsMap() && k < g->entries().size(); ++k) {
        const std::string& label = g->entries()[k].key;
        stages.emplace_back(std::string(group) + " " + label,
                            item + "." + group + "." + label + ".test");
      }
    }
    for (const auto& [stage, path] : stages) {
      const std::string label = selection.empty() ? stage : selection + ": " + stage;
      PlotSeries& ps = series[label];
      if (ps.label.empty()) {
        ps.label = label;
        ps.colour = static_cast<int>(series.size()) - 1;
      }
      double mean = NAN, std_dev = NAN;
      NumberAt(s.metrics, path + ".mean_mm", &mean);
      NumberAt(s.metrics, path + ".mean_mm_std", &std_dev);
      ps.x.push_back(size);
      ps.y.push_back(mean);
      ps.y_error.push_back(std_dev);
      t.rows.push_back(
          {NumSpan(s.metrics, kMetrics, item + ".train_size", Fmt::kInt), EscapeHtml(selection),
           EscapeHtml(stage),
           MeanStdSpans(s.metrics, kMetrics, path + ".mean_mm", path + ".mean_mm_std", Fmt::kMm),
           MeanStdSpans(s.metrics, kMetrics, path + ".p95_mm", path + ".p95_mm_std", Fmt::kMm),
           MeanStdSpans(s.metrics, kMetrics, path + ".max_mm", path + ".max_mm_std", Fmt::kMm)});
    }
  }
  Plot plot;
  plot.name = "learning_curve";
  plot.title =
      "Learning curve: mean test error against the number of training poses (\xC2\xB1 std)";
  plot.x_label = "training poses";
  plot.y_label = "mean test error [mm]";
  double lo = INFINITY, hi = 0;
  for (auto& [label, ps] : series) {
    for (double x : ps.x) lo = std::min(lo, x), hi = std::max(hi, x);
    plot.series.push_back(ps);
  }
  plot.log_x = lo > 0 && hi / lo > 20;  // sizes spanning decades
  if (plot.log_x) plot.x_label += " (log scale)";
  return SvgPlot(plot) + t.Render();
}

std::string Ablation(const ReportSources& s) {
  if (At(s.metrics, "ablation") == nullptr) return "";
  HtmlTable base;
  base.caption =
      "Ablation baseline: " + TextAt(s.metrics, "ablation.learner") + " without diffusion";
  base.header = {"residual MSE [mm\xC2\xB2]", "residual R\xC2\xB2", "compensated mean [mm]"};
  base.numeric = {true, true, true};
  base.rows.push_back({});
  for (const char* k : {"mse", "r2", "compensated_mean_mm"}) {
    const std::string key = std::string("ablation.baseline_no_diffusion.") + k;
    base.rows.back().push_back(MeanStdSpans(s.metrics, kMetrics, key, key + "_std", Fmt::kMm));
  }
  ListColumn settings{"settings", "settings", ListColumn::Kind::kSettings};
  return base.Render() +
         ListTable("Ablation cells (test poses, mean \xC2\xB1 std over the splits)",
                   "ablation.cells",
                   {settings, Num("residual MAE [mm]", "test.mae", Fmt::kMm, true),
                    Num("residual MSE [mm\xC2\xB2]", "test.mse", Fmt::kMm, true),
                    Num("residual R\xC2\xB2", "test.r2", Fmt::kMm, true),
                    Num("compensated mean [mm]", "test.compensated_mean_mm", Fmt::kMm, true)},
                   s.metrics, kMetrics);
}

std::string SelectionAndMap(const CalibrationRef& c) {
  std::string out;
  const std::string sel = c.Key("selection");
  if (At(*c.root, sel) != nullptr) {
    out +=
        ListTable("Error terms chosen by inner CV per split (" + c.model + ")", sel + ".splits",
                  {Num("split", "split", Fmt::kInt), Txt("terms", "terms"),
                   Num("prior weight", "prior_weight", Fmt::kSig),
                   Num("inner CV mean [mm]", "cv_mean_mm"), Num("test mean [mm]", "test_mean_mm")},
                  *c.root, c.src);
    out += "<p>Inner-CV estimate " + NumSpan(*c.root, c.src, sel + ".inner_cv_mean_mm", Fmt::kMm) +
           " mm, nested test " + NumSpan(*c.root, c.src, sel + ".nested_test_mean_mm", Fmt::kMm) +
           " mm, non-nested test " +
           NumSpan(*c.root, c.src, sel + ".non_nested_test_mean_mm", Fmt::kMm) + " mm.</p>";
  }
  const std::string map = c.Key("map");
  if (At(*c.root, map) != nullptr) {
    out += ListTable(
        "Joint error maps chosen by inner CV per split (" + c.model + "; orders joint:cut-off)",
        map + ".splits",
        {Num("split", "split", Fmt::kInt), Txt("orders", "orders"),
         Num("weight", "weight", Fmt::kSig), Num("geometry weight", "geometry_weight", Fmt::kSig),
         Txt("fit", "fit"), Num("inner CV rms [mm]", "cv_rms_mm"),
         Num("inner CV mean [mm]", "cv_mean_mm"), Num("test mean [mm]", "test_mean_mm")},
        *c.root, c.src);
    if (At(*c.root, map + ".all_training_rows") != nullptr) {
      out += "<p>On every training row: orders " +
             EscapeHtml(TextAt(*c.root, map + ".all_training_rows.orders")) + ", weight " +
             NumSpan(*c.root, c.src, map + ".all_training_rows.weight", Fmt::kSig) +
             ", inner CV rms " +
             NumSpan(*c.root, c.src, map + ".all_training_rows.cv_rms_mm", Fmt::kMm) +
             " mm (from " +
             NumSpan(*c.root, c.src, map + ".all_training_rows.cv_rms_start_mm", Fmt::kMm) +
             " mm without a map).</p>";
    }
  }
  return out;
}

}  // namespace

std::string RunSections(const ReportSources& s) {
  if (s.kind != ReportKind::kRun) return "";
  std::string terms;
  for (const CalibrationRef& c : Calibrations(s)) terms += SelectionAndMap(c);
  return Section("learners", "Learners", Learners(s)) +
         Section("paired", "Paired tests",
                 Paired(s, "paired_comparisons",
                        "Paired comparisons (metrics.json paired_comparisons)") +
                     Paired(s, "paired_against_first",
                            "Every learner against the first (paired_against_first)")) +
         Section("learning-curve", "Learning curve", LearningCurve(s)) +
         Section("ablation", "Ablation", Ablation(s)) +
         Section("terms", "Error terms and joint maps", terms);
}

std::string FigureSection(const ReportSources& s) {
  std::string body;
  for (const EmbeddedImage& image : s.images) {
    body += "<figure class=\"png\"><img alt=\"" + EscapeHtml(image.name) +
            "\" src=\"data:image/png;base64," + image.base64 + "\"><figcaption>" +
            EscapeHtml(image.name) + " (" + std::to_string(image.bytes) +
            " bytes, drawn by gnuplot when the directory was written)</figcaption></figure>";
  }
  return Section("figures", "Figures of the directory", body);
}

}  // namespace html
}  // namespace idcal
