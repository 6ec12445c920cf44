// The report's summary and its error tables.
#include <cmath>
#include <regex>
#include <set>
#include <sstream>

#include <Eigen/Core>

#include "html_format.h"
#include "html_sections.h"
#include "idcal/core/error_stats.h"

#ifndef IDCAL_VERSION
#define IDCAL_VERSION "unknown"
#endif

namespace idcal {
namespace html {
namespace {

using Rows = std::vector<std::vector<std::string>>;

// A config's list of error terms: "compliance (all joints); joint_map (joints 1, 2; max order
// 32)"; "none" for an empty list.
std::string TermsText(const ConfigNode* terms) {
  if (terms == nullptr || terms->Size() == 0) return "none";
  std::string out;
  for (const ConfigNode& t : terms->items()) {
    const std::string kind = TextAt(t, "kind");
    const std::string joints = ListText(At(t, "joints"));
    std::string detail = joints.empty() ? "all joints" : "joints " + joints;
    if (kind == "harmonics") detail += "; orders " + ListText(At(t, "orders"));
    if (kind == "joint_map") detail += "; max order " + TextAt(t, "max_order");
    if (TextAt(t, "payload") == "true") detail += "; payload";
    out += (out.empty() ? "" : "; ") + kind + " (" + detail + ")";
  }
  return out;
}

// calibration.yaml's parameters grouped by the error term their names belong to (error_terms.h
// names them k<i>, payload_*, gs<i>_*, h<i>_*, m<i>_*): "compliance (5), harmonics (4)".
std::string TermsOfParameters(const ConfigNode& calibration) {
  const ConfigNode* params = At(calibration, "parameters");
  if (params == nullptr) return "";
  static const std::vector<std::pair<std::regex, std::string>> kKinds = {
      {std::regex("k[0-9]+|payload_.*"), "compliance"},
      {std::regex("gs[0-9]+_.*"), "gravity_shape"},
      {std::regex("h[0-9]+_[sc][0-9]+"), "harmonics"},
      {std::regex("m[0-9]+_[cs][0-9]+"), "joint_map"}};
  std::vector<int> counts(kKinds.size(), 0);
  for (const ConfigNode& p : params->items()) {
    const std::string name = TextAt(p, "name");
    for (std::size_t k = 0; k < kKinds.size(); ++k) {
      if (std::regex_match(name, kKinds[k].first)) ++counts[k];
    }
  }
  std::string out;
  for (std::size_t k = 0; k < kKinds.size(); ++k) {
    if (counts[k] > 0) {
      out += (out.empty() ? "" : ", ") + kKinds[k].second + " (" + std::to_string(counts[k]) +
             " parameters)";
    }
  }
  return out.empty() ? "none" : out;
}

struct Facts {
  std::vector<std::pair<std::string, std::string>> rows;  // label, HTML
  void Text(const std::string& label, const std::string& text) {
    if (!text.empty()) rows.emplace_back(label, EscapeHtml(text));
  }
  void Html(const std::string& label, const std::string& html) {
    if (!html.empty()) rows.emplace_back(label, html);
  }
};

void ProvenanceFacts(const ConfigNode& p, Facts* f) {
  if (p.IsNull()) {
    f->Text("provenance", "not recorded (no provenance.json)");
    return;
  }
  f->Text("date", TextAt(p, "start_utc"));
  std::string version = "idcal " + TextAt(p, "idcal_version");
  const std::string commit = TextAt(p, "git_commit");
  if (!commit.empty()) version += ", commit " + commit;
  if (TextAt(p, "git_dirty") == "true") version += " (uncommitted changes)";
  f->Text("version", version);
  f->Text("command", TextAt(p, "command_line"));
  f->Text("host", TextAt(p, "host"));
  f->Text("seed", TextAt(p, "seed"));
  std::string libraries;
  if (const ConfigNode* libs = At(p, "libraries"); libs != nullptr && libs->IsMap()) {
    for (const ConfigNode::Entry& e : libs->entries()) {
      if (e.value.IsScalar())
        libraries += (libraries.empty() ? "" : ", ") + e.key + " " + e.value.text();
    }
  }
  f->Text("libraries", libraries);
}

// "27 of 45 identified (rank 27, condition number 192.1)" from an identifiability object.
void IdentifiabilityFact(const ConfigNode& root,
                         const std::string& src,
                         const std::string& path,
                         Facts* f) {
  if (At(root, path) == nullptr) return;
  f->Html("parameters", NumSpan(root, src, Join(path, "free"), Fmt::kInt) + " of " +
                            NumSpan(root, src, Join(path, "parameters"), Fmt::kInt) +
                            " identified (Jacobian rank " +
                            NumSpan(root, src, Join(path, "rank"), Fmt::kInt) +
                            ", condition number " +
                            NumSpan(root, src, Join(path, "condition_number"), Fmt::kSig) + ")");
}

// "before -> after" of the headline mean errors.
std::string Arrow() { return " \xE2\x86\x92 "; }

void CalibrationFacts(const ReportSources& s, Facts* f) {
  const ConfigNode& m = s.metrics;
  f->Text("robot", TextAt(m, "robot"));
  f->Text("model", TextAt(m, "model"));
  f->Text("error terms", TermsOfParameters(s.calibration));
  std::string poses = NumSpan(m, "metrics.json", "train.n", Fmt::kInt) + " training";
  if (At(m, "test") != nullptr)
    poses += ", " + NumSpan(m, "metrics.json", "test.n", Fmt::kInt) + " test";
  f->Html("poses", poses);
  if (At(m, "registration") != nullptr) {
    f->Html("frame", EscapeHtml(TextAt(m, "registration.frame")) + ": registered on " +
                         NumSpan(m, "metrics.json", "registration.poses", Fmt::kInt) +
                         " poses, mean residual " +
                         NumSpan(m, "metrics.json", "registration.mean_mm", Fmt::kMm) + " mm");
  } else {
    f->Text("frame", "base (measurements in the robot's base frame)");
  }
  f->Text("loss", TextAt(s.calibration, "loss"));
  IdentifiabilityFact(m, "metrics.json", "identifiability", f);
  std::string mean = NumSpan(m, "metrics.json", "nominal_train.mean_mm", Fmt::kMm) + Arrow() +
                     NumSpan(m, "metrics.json", "train.mean_mm", Fmt::kMm) + " mm (training poses)";
  if (At(m, "test") != nullptr) {
    mean += "; " + NumSpan(m, "metrics.json", "nominal_test.mean_mm", Fmt::kMm) + Arrow() +
            NumSpan(m, "metrics.json", "test.mean_mm", Fmt::kMm) + " mm (test poses)";
  }
  f->Html("mean error, nominal" + Arrow() + "calibrated", mean);
}

void RunFacts(const ReportSources& s, Facts* f) {
  const ConfigNode& m = s.metrics;
  f->Text("experiment", TextAt(m, "experiment"));
  f->Html("protocol", EscapeHtml(TextAt(m, "protocol.kind")) + ", " +
                          NumSpan(m, "metrics.json", "protocol.splits", Fmt::kInt) +
                          " splits, seed " + EscapeHtml(TextAt(m, "protocol.seed")) +
                          (TextAt(m, "protocol.leak_free") == "true" ? ", leak-free" : ""));
  f->Text("robot", TextAt(s.config, "calibration.robot"));
  std::string models = ListText(At(s.config, "calibration.model"));
  if (models.empty()) {
    for (const CalibrationRef& c : Calibrations(s))
      models += (models.empty() ? "" : ", ") + c.model;
  }
  f->Text("model", models);
  if (!s.config.IsNull()) {
    std::string terms = TermsText(At(s.config, "calibration.terms"));
    const ConfigNode* candidates = At(s.config, "calibration.selection.candidates");
    if (candidates != nullptr && candidates->Size() > 0) {
      terms += "; chosen per split by inner CV from: " + TermsText(candidates);
    }
    if (TextAt(s.config, "calibration.map.enabled") == "true") {
      terms += "; joint error maps chosen by inner CV";
    }
    f->Text("error terms", terms);
    std::string data = TextAt(s.config, "data.train");
    if (!TextAt(s.config, "data.test").empty())
      data += " (test: " + TextAt(s.config, "data.test") + ")";
    f->Text("data", data);
    f->Text("frame", TextAt(s.config, "data.frame"));
  }
  f->Html("poses", NumSpan(m, "metrics.json", "calibration.0.nominal.n", Fmt::kInt));
  std::set<std::string> seen;
  std::string learners;
  if (const ConfigNode* names = At(m, "learners"); names != nullptr) {
    for (const ConfigNode& l : names->items()) {
      if (seen.insert(TextAt(l, "name")).second)
        learners += (learners.empty() ? "" : ", ") + TextAt(l, "name");
    }
  }
  f->Text("learners", learners.empty() ? "none (calibration only)" : learners);
  std::string mean = NumSpan(m, "metrics.json", "nominal.test.mean_mm", Fmt::kMm) + Arrow() +
                     NumSpan(m, "metrics.json", "geometric.test.mean_mm", Fmt::kMm) + " mm";
  // The learner with the lowest mean compensated error, when there are learners.
  int best = -1;
  double best_mean = INFINITY, v = 0;
  const ConfigNode* list = At(m, "learners");
  for (std::size_t j = 0; list != nullptr && j < list->Size(); ++j) {
    if (TextAt(list->At(j), "leaky") == "true") continue;  // not an estimate for new poses
    if (NumberAt(list->At(j), "compensated.test.mean_mm", &v) && v < best_mean) {
      best_mean = v;
      best = static_cast<int>(j);
    }
  }
  if (best >= 0) {
    const std::string key = "learners." + std::to_string(best);
    mean += Arrow() + NumSpan(m, "metrics.json", key + ".compensated.test.mean_mm", Fmt::kMm) +
            " mm (" + EscapeHtml(TextAt(m, key + ".name") + " " + TextAt(m, key + ".variant")) +
            ")";
  }
  f->Html("mean test error, nominal" + Arrow() + "geometric" +
              (best >= 0 ? Arrow() + "compensated" : ""),
          mean);
}

void BundleFacts(const ReportSources& s, Facts* f) {
  const ConfigNode& b = s.bundle;
  f->Text("robot", TextAt(b, "robot.name"));
  f->Text("model", TextAt(b, "geometry.model"));
  f->Text("error terms", TermsText(At(b, "pipeline.calibration.terms")));
  std::string learner = TextAt(b, "pipeline.learner.name");
  if (!TextAt(b, "pipeline.learner.label").empty())
    learner += " (" + TextAt(b, "pipeline.learner.label") + ")";
  f->Text("learner", learner.empty() ? "none" : learner);
  f->Html("poses", NumSpan(b, "bundle.json", "training_poses", Fmt::kInt) + " training");
  f->Text("frame", TextAt(b, "pipeline.data.frame"));
  IdentifiabilityFact(s.calibration, "calibration.yaml", "identifiability", f);
  f->Text("bundle format", TextAt(b, "format") + " version " + TextAt(b, "version"));
  f->Text("errors",
          "a bundle holds no error statistics: idcal evaluate --model DIR --poses FILE "
          "measures them");
}

void EvaluationFacts(const ReportSources& s, Facts* f) {
  const ConfigNode& m = s.metrics;
  f->Text("model bundle", TextAt(m, "model"));
  f->Text("measured poses", TextAt(m, "data"));
  f->Html("poses", NumSpan(m, "metrics.json", "evaluated", Fmt::kInt) + " evaluated of " +
                       NumSpan(m, "metrics.json", "poses", Fmt::kInt));
  f->Text("re-registration", At(m, "reregistration") == nullptr ? "none (the frame as fitted)"
                                                                : "on part of the poses (below)");
  f->Html("mean error, nominal" + Arrow() + "geometric" + Arrow() + "compensated",
          NumSpan(m, "metrics.json", "nominal.mean_mm", Fmt::kMm) + Arrow() +
              NumSpan(m, "metrics.json", "geometric.mean_mm", Fmt::kMm) + Arrow() +
              NumSpan(m, "metrics.json", "compensated.mean_mm", Fmt::kMm) + " mm");
}

// n, mean, rms, p95, max of the statistics object at `path` (with "±" std-devs when present).
std::vector<std::string> StatsCells(const ConfigNode& root,
                                    const std::string& src,
                                    const std::string& path,
                                    bool with_n) {
  std::vector<std::string> cells;
  if (with_n) cells.push_back(NumSpan(root, src, Join(path, "n"), Fmt::kInt));
  for (const char* key : {"mean_mm", "rms_mm", "p95_mm", "max_mm"}) {
    const std::string k = Join(path, key);
    cells.push_back(MeanStdSpans(root, src, k, k.substr(0, k.size() - 3) + "_mm_std", Fmt::kMm));
  }
  return cells;
}

HtmlTable StatsTable(const std::string& caption, bool with_n, bool with_set) {
  HtmlTable t;
  t.caption = caption;
  if (with_set) t.header.push_back("poses");
  t.header.push_back("stage");
  if (with_n) t.header.push_back("n");
  for (const char* h : {"mean [mm]", "rms [mm]", "p95 [mm]", "max [mm]"}) t.header.push_back(h);
  t.numeric.assign(t.header.size(), true);
  t.numeric[0] = false;
  if (with_set) t.numeric[1] = false;
  return t;
}

void AddStatsRow(HtmlTable* t,
                 std::vector<std::string> lead,
                 const ConfigNode& root,
                 const std::string& src,
                 const std::string& path,
                 bool with_n) {
  if (At(root, path) == nullptr) return;
  for (std::string& c : lead) c = EscapeHtml(c);
  for (std::string& c : StatsCells(root, src, path, with_n)) lead.push_back(c);
  t->rows.push_back(lead);
}

// Per-axis statistics of |error| of the rows of `table` whose `set` column is `set` (all rows
// when set is empty), computed for the page.
Rows PerAxisRows(const CsvTable& table,
                 const std::string& prefix,
                 const std::string& set,
                 const std::string& label) {
  Rows rows;
  const int set_col = table.Column("set");
  for (const char* axis : {"x", "y", "z"}) {
    const int c = table.Column(prefix + axis);
    if (c < 0) return {};
    std::vector<double> values;
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      if (!set.empty() && (set_col < 0 || table.rows[r][static_cast<std::size_t>(set_col)] != set))
        continue;
      const double v = table.Number(r, c);
      if (std::isfinite(v)) values.push_back(std::abs(v));
    }
    if (values.empty()) continue;
    const ErrorStats e = StatsOfNorms(
        Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size())));
    rows.push_back({EscapeHtml(label), axis, DerivedSpan(e.n, Fmt::kInt),
                    DerivedSpan(e.mean_mm, Fmt::kMm), DerivedSpan(e.rms_mm, Fmt::kMm),
                    DerivedSpan(e.p95_mm, Fmt::kMm), DerivedSpan(e.max_mm, Fmt::kMm)});
  }
  return rows;
}

HtmlTable PerAxisTable(const std::string& caption) {
  HtmlTable t;
  t.caption = caption;
  t.header = {"poses / stage", "axis",         "n",           "mean |e| [mm]",
              "rms [mm]",      "p95 |e| [mm]", "max |e| [mm]"};
  t.numeric = {false, false, true, true, true, true, true};
  return t;
}

// A CSV table of the directory as it is (numbers with data-src, data-row, data-col).
std::string CsvAsHtml(const CsvTable& table, const std::string& caption) {
  HtmlTable t;
  t.caption = caption;
  t.header = table.header;
  t.numeric.assign(table.header.size(), false);
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    bool numeric = !table.rows.empty();
    for (std::size_t r = 0; r < table.rows.size() && numeric; ++r) {
      numeric = table.rows[r][c].empty() || !std::isnan(table.Number(r, static_cast<int>(c)));
    }
    t.numeric[c] = numeric;
  }
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    std::vector<std::string> row;
    for (std::size_t c = 0; c < table.header.size(); ++c) {
      const bool is_mm = table.header[c].find("[mm") != std::string::npos;
      row.push_back(t.numeric[c]
                        ? CsvSpan(table, r, static_cast<int>(c), is_mm ? Fmt::kMm : Fmt::kSig)
                        : EscapeHtml(table.rows[r][c]));
    }
    t.rows.push_back(row);
  }
  return t.Render();
}

}  // namespace

std::vector<CalibrationRef> Calibrations(const ReportSources& s) {
  std::vector<CalibrationRef> out;
  if (s.kind == ReportKind::kCalibration) {
    out.push_back({TextAt(s.metrics, "model"), &s.metrics, "metrics.json", ""});
  } else if (s.kind == ReportKind::kRun) {
    const ConfigNode* list = At(s.metrics, "calibration");
    for (std::size_t i = 0; list != nullptr && i < list->Size(); ++i) {
      out.push_back(
          {TextAt(list->At(i), "model"), &s.metrics, "metrics.json", Join("calibration", i)});
    }
  }
  return out;
}

std::string SummaryFragment(const ReportSources& s) {
  Facts f;
  switch (s.kind) {
    case ReportKind::kCalibration:
      CalibrationFacts(s, &f);
      break;
    case ReportKind::kRun:
      RunFacts(s, &f);
      break;
    case ReportKind::kBundle:
      BundleFacts(s, &f);
      break;
    case ReportKind::kEvaluation:
      EvaluationFacts(s, &f);
      break;
  }
  ProvenanceFacts(s.provenance, &f);
  std::ostringstream out;
  out << "<div class=\"idcal-summary\" data-kind=\"" << ReportKindName(s.kind) << "\">"
      << "<style>.idcal-summary table{border-collapse:collapse;font-size:0.9em}"
         ".idcal-summary th{text-align:left;padding:2px 12px 2px 0;vertical-align:top;"
         "font-weight:600;white-space:nowrap}.idcal-summary td{padding:2px 0}</style>"
      << "<p class=\"idcal-kind\"><b>idcal " << ReportKindName(s.kind) << "</b> "
      << EscapeHtml(s.dir) << "</p><table class=\"facts\"><tbody>";
  for (const auto& [label, html] : f.rows) {
    out << "<tr><th>" << EscapeHtml(label) << "</th><td>" << html << "</td></tr>";
  }
  out << "</tbody></table></div>";
  return out.str();
}

std::string ErrorSection(const ReportSources& s) {
  std::string body;
  if (s.kind == ReportKind::kCalibration) {
    HtmlTable t =
        StatsTable("Position error per pose (norm of measured \xE2\x88\x92 predicted)", true, true);
    AddStatsRow(&t, {"train", "nominal"}, s.metrics, "metrics.json", "nominal_train", true);
    AddStatsRow(&t, {"train", "calibrated"}, s.metrics, "metrics.json", "train", true);
    AddStatsRow(&t, {"test", "nominal"}, s.metrics, "metrics.json", "nominal_test", true);
    AddStatsRow(&t, {"test", "calibrated"}, s.metrics, "metrics.json", "test", true);
    body += t.Render();
    if (const CsvTable* r = s.Table("residuals.csv")) {
      HtmlTable axes = PerAxisTable(
          "Per axis, calibrated (computed from residuals.csv; calibrate "
          "writes no per-pose nominal errors)");
      for (const char* set : {"train", "test"}) {
        for (auto& row : PerAxisRows(*r, "error_", set, set)) axes.rows.push_back(row);
      }
      body += axes.Render();
    }
  } else if (s.kind == ReportKind::kRun) {
    HtmlTable test = StatsTable("Test poses: mean \xC2\xB1 std over the splits", false, false);
    AddStatsRow(&test, {"nominal"}, s.metrics, "metrics.json", "nominal.test", false);
    for (const CalibrationRef& c : Calibrations(s)) {
      AddStatsRow(&test, {"geometric " + c.model}, s.metrics, "metrics.json",
                  c.Key("held_out.test"), false);
    }
    const ConfigNode* learners = At(s.metrics, "learners");
    for (std::size_t j = 0; learners != nullptr && j < learners->Size(); ++j) {
      const ConfigNode& l = learners->At(j);
      AddStatsRow(
          &test,
          {TextAt(l, "model") + " + " + TextAt(l, "name") + " (" + TextAt(l, "variant") + ")"},
          s.metrics, "metrics.json", Join(Join("learners", j), "compensated.test"), false);
    }
    body += test.Render();
    bool leaky = false;
    for (std::size_t j = 0; learners != nullptr && j < learners->Size(); ++j) {
      leaky |= TextAt(learners->At(j), "leaky") == "true";
    }
    if (leaky) {
      body += Note(
          "leaky: the named ablation that applies ID-DE before splitting, so the test poses "
          "inform the training set; not an estimate of the error on new poses.");
    }
    HtmlTable train = StatsTable(
        "Training poses: each model fitted on every training row (in-sample)", true, true);
    for (const CalibrationRef& c : Calibrations(s)) {
      AddStatsRow(&train, {c.model, "nominal"}, s.metrics, "metrics.json", c.Key("nominal"), true);
      AddStatsRow(&train, {c.model, "calibrated"}, s.metrics, "metrics.json", c.Key("in_sample"),
                  true);
    }
    body += train.Render();
    if (const CsvTable* axes = s.Table("tables/per_axis_errors.csv")) {
      body += CsvAsHtml(*axes, "Per axis (tables/per_axis_errors.csv)");
    }
  } else if (s.kind == ReportKind::kEvaluation) {
    HtmlTable t = StatsTable("Position error per evaluated pose", true, false);
    for (const char* stage : {"nominal", "geometric", "compensated"}) {
      AddStatsRow(&t, {stage}, s.metrics, "metrics.json", stage, true);
    }
    body += t.Render();
    HtmlTable axes =
        PerAxisTable("Per axis (rms from metrics.json; the others computed from poses.csv)");
    if (const CsvTable* p = s.Table("poses.csv")) {
      for (const char* stage : {"geometric", "compensated"}) {
        Rows rows = PerAxisRows(*p, std::string(stage) + "_error_", "", stage);
        for (std::size_t a = 0; a < rows.size(); ++a) {
          rows[a][4] =
              NumSpan(s.metrics, "metrics.json",
                      "rms_per_axis_mm." + std::string(stage) + "." + std::to_string(a), Fmt::kMm);
          axes.rows.push_back(rows[a]);
        }
      }
    }
    body += axes.Render();
  }
  return Section("errors", "Position errors", body);
}

std::string TablesSection(const ReportSources& s) {
  std::string body;
  for (const CsvTable& t : s.tables) {
    if (t.name.rfind("tables/", 0) == 0) body += CsvAsHtml(t, t.name);
  }
  return Section("tables", "Tables of the run", body);
}

}  // namespace html
}  // namespace idcal
