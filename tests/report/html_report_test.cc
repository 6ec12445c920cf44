// idcal report: the HTML page of calibrate, run, fit and evaluate outputs. Every number the page
// takes from a file must be that file's text of it (data-value), found again here by an
// independent lookup of data-src / data-key (or data-row / data-col); strings are escaped;
// sections come and go with their files; a directory of no known kind is an InputError.
#include "idcal/report/html_report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "idcal/core/error.h"
#include "idcal/core/json_reader.h"
#include "idcal/yaml/yaml_reader.h"
#include "test_support.h"

namespace idcal {
namespace {

namespace fs = std::filesystem;
using testing_util::kSourceDir;
using testing_util::kUr10Data;

const std::string kPaperRun = kSourceDir + "/results/ur10_paper/20261215T064628Z";
const std::string kLandgrafRun = kSourceDir + "/results/landgraf2021_best/20261222T042106Z";

std::string Unescape(std::string s) {
  const std::vector<std::pair<std::string, std::string>> entities = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&amp;", "&"}};
  for (const auto& [from, to] : entities) {
    for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) {
      s.replace(p, from.size(), to);
    }
  }
  return s;
}

// The node at a dotted path of map keys and list indices (written here, not the renderer's).
const ConfigNode* Lookup(const ConfigNode& root, const std::string& path) {
  const ConfigNode* node = &root;
  size_t start = 0;
  while (node != nullptr && start <= path.size()) {
    const size_t dot = path.find('.', start);
    const std::string step =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (node->IsMap()) {
      node = node->Find(step);
    } else if (node->IsList() && !step.empty() &&
               step.find_first_not_of("0123456789") == std::string::npos &&
               std::stoul(step) < node->Size()) {
      node = &node->At(std::stoul(step));
    } else {
      return nullptr;
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return node;
}

// The attribute `name` of the tag starting at `tag` ("" when absent). The spans are written by
// the renderer in one form, so a plain search suffices (std::regex overflows its stack on the
// long base64 attributes).
std::string Attribute(const std::string& html, size_t tag, const std::string& name) {
  const size_t close = html.find('>', tag);
  const size_t at = html.find(" " + name + "=\"", tag);
  if (at == std::string::npos || at > close) return "";
  const size_t begin = at + name.size() + 3;
  return Unescape(html.substr(begin, html.find('"', begin) - begin));
}

// Reads a CSV with the simplest split (quoted fields may hold commas, not line breaks).
std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (char c : line) {
      if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        fields.push_back(field), field.clear();
      else
        field += c;
    }
    fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

// Checks every number span of `html` against the files of `dir`; returns the keys checked
// ("src:key" and "src:row:col").
std::set<std::string> CheckNumbers(const std::string& html, const std::string& dir) {
  std::set<std::string> checked;
  std::map<std::string, ConfigNode> trees;
  std::map<std::string, std::vector<std::vector<std::string>>> tables;
  const std::string marker = "<span class=\"v\" data-value=";
  for (size_t tag = html.find(marker); tag != std::string::npos; tag = html.find(marker, tag + 1)) {
    const std::string value = Attribute(html, tag, "data-value"),
                      src = Attribute(html, tag, "data-src");
    if (src.empty()) continue;  // computed for the page
    const size_t text_begin = html.find('>', tag) + 1;
    const std::string shown = html.substr(text_begin, html.find('<', text_begin) - text_begin);
    const std::string key = Attribute(html, tag, "data-key");
    if (!key.empty()) {
      if (!trees.count(src)) {
        const std::string path = dir + "/" + src;
        trees[src] = src.size() > 5 && src.substr(src.size() - 5) == ".yaml" ? ReadYamlFile(path)
                                                                             : ReadJsonFile(path);
      }
      const ConfigNode* node = Lookup(trees[src], key);
      EXPECT_TRUE(node != nullptr && node->IsScalar()) << src << " " << key;
      if (node == nullptr || !node->IsScalar()) continue;
      EXPECT_EQ(node->text(), value) << src << " " << key;
      // Errors in mm are shown with 3 decimals.
      if (key.size() > 3 && key.compare(key.size() - 3, 3, "_mm") == 0) {
        char expected[64];
        std::snprintf(expected, sizeof(expected), "%.3f", std::stod(value));
        std::string e = expected;
        if (e == "-0.000") e = "0.000";
        EXPECT_EQ(shown, e) << src << " " << key;
      }
      checked.insert(src + ":" + key);
      continue;
    }
    const std::string col = Attribute(html, tag, "data-col");
    const size_t row = std::stoul(Attribute(html, tag, "data-row"));
    if (!tables.count(src)) tables[src] = ReadCsv(dir + "/" + src);
    const auto& rows = tables[src];
    const auto c = std::find(rows[0].begin(), rows[0].end(), col);
    EXPECT_NE(c, rows[0].end()) << src << " " << col;
    EXPECT_LT(row, rows.size());
    if (c == rows[0].end() || row >= rows.size()) continue;
    EXPECT_EQ(rows[row][static_cast<size_t>(c - rows[0].begin())], value) << src << " " << col;
    checked.insert(src + ":" + std::to_string(row) + ":" + col);
  }
  return checked;
}

bool HasSection(const std::string& html, const std::string& id) {
  return html.find("<section id=\"" + id + "\">") != std::string::npos;
}

// Nothing is fetched: no script, no http(s) reference, every src a data: URI.
void ExpectSelfContained(const std::string& html) {
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  for (size_t p = html.find(" src=\""); p != std::string::npos; p = html.find(" src=\"", p + 1)) {
    EXPECT_EQ(html.compare(p + 6, 22, "data:image/png;base64,"), 0) << html.substr(p, 60);
  }
}

class HtmlReportTest : public testing_util::CliTestBase {
 protected:
  // A calibrate output of the shipped UR10 data (42 training, 18 test poses).
  std::string Calibrate() {
    std::ifstream in(kUr10Data);
    std::string header, line, train, test;
    std::getline(in, header);
    for (int k = 0; std::getline(in, line); ++k) (k < 42 ? train : test) += line + "\n";
    const std::string out = (dir_ / "cal").string();
    EXPECT_EQ(Run({"calibrate", "--train", Write("train.csv", header + "\n" + train), "--test",
                   Write("test.csv", header + "\n" + test), "--model", "mcpc", "--out", out}),
              0)
        << err_.str();
    return out;
  }
  std::string Report(const std::string& dir) { return RenderHtmlReport(ReadReportSources(dir)); }
};

TEST(EscapeHtmlTest, EscapesMarkupAndRepairsBytes) {
  EXPECT_EQ(EscapeHtml("<script>alert('x') & \"y\"</script>"),
            "&lt;script&gt;alert(&#39;x&#39;) &amp; &quot;y&quot;&lt;/script&gt;");
  EXPECT_EQ(EscapeHtml("\xC2\xB1 0.1 \xC2\xB5m"), "\xC2\xB1 0.1 \xC2\xB5m");  // valid UTF-8 kept
  EXPECT_EQ(EscapeHtml("a\x01z"), "a\xEF\xBF\xBDz");                          // control byte
  EXPECT_EQ(EscapeHtml("bad \xC3 end"), "bad \xEF\xBF\xBD end");              // truncated sequence
  EXPECT_EQ(EscapeHtml("\xED\xA0\x80"), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // a surrogate
  EXPECT_EQ(EscapeHtml("tab\tnew\nline"), "tab\tnew\nline");
}

TEST_F(HtmlReportTest, CalibrationReportShowsTheFilesNumbers) {
  const std::string dir = Calibrate();
  const std::string html = Report(dir);
  ExpectSelfContained(html);
  const std::set<std::string> checked = CheckNumbers(html, dir);
  for (const char* key :
       {"train.mean_mm", "train.rms_mm", "train.p95_mm", "train.max_mm", "test.mean_mm",
        "test.p95_mm", "nominal_train.mean_mm", "nominal_test.max_mm",
        "identifiability.condition_number", "identifiability.o4", "identifiability.rank",
        "support.test_outside_share", "drift.0.shift_mm"}) {
    EXPECT_TRUE(checked.count(std::string("metrics.json:") + key)) << key;
  }
  for (const char* key : {"parameters.0.delta", "parameters.0.stddev", "parameters.44.value"}) {
    EXPECT_TRUE(checked.count(std::string("calibration.yaml:") + key)) << key;
  }
  for (const char* id : {"errors", "poses", "parameters", "identifiability", "outliers", "coverage",
                         "spectrum", "figures"}) {
    EXPECT_TRUE(HasSection(html, id)) << id;
  }
  for (const char* id : {"learners", "paired", "learning-curve", "ablation", "tables"}) {
    EXPECT_FALSE(HasSection(html, id)) << id;
  }
  // One point per pose in the workspace, one ECDF per set, the spectrum's six joints.
  EXPECT_NE(html.find("data-figure=\"workspace_xy\" data-series=\"1\" data-points=\"60\""),
            std::string::npos);
  EXPECT_NE(html.find("data-figure=\"ecdf\" data-series=\"2\" data-points=\"60\""),
            std::string::npos);
  EXPECT_NE(html.find("data-figure=\"spectrum_q6\""), std::string::npos);
  EXPECT_NE(html.find("src=\"data:image/png;base64,iVBORw0KGgo"),
            std::string::npos);  // spectrum.png
  EXPECT_EQ(html, Report(dir));  // deterministic
}

TEST_F(HtmlReportTest, SectionsFollowTheirFiles) {
  const std::string dir = Calibrate();
  fs::remove(fs::path(dir) / "residuals.csv");
  fs::remove_all(fs::path(dir) / "figures");
  fs::remove(fs::path(dir) / "spectrum.csv");
  std::string html = Report(dir);
  // Without residuals.csv no per-pose figure; metrics.json's drift table remains.
  EXPECT_EQ(html.find("data-figure=\"ecdf\""), std::string::npos);
  EXPECT_EQ(html.find("data-figure=\"workspace_xy\""), std::string::npos);
  EXPECT_NE(html.find("data-key=\"drift.0.shift_mm\""), std::string::npos);
  EXPECT_FALSE(HasSection(html, "figures"));
  EXPECT_TRUE(HasSection(html, "spectrum"));  // the strongest orders in metrics.json remain
  EXPECT_EQ(html.find("data-figure=\"spectrum_q1\""), std::string::npos);
  // Without drift in metrics.json either, no per-pose section at all.
  ConfigNode metrics = ReadJsonFile((fs::path(dir) / "metrics.json").string());
  ASSERT_TRUE(metrics.Remove("drift"));
  std::ofstream(fs::path(dir) / "metrics.json") << ToJsonText(metrics);
  html = Report(dir);
  EXPECT_FALSE(HasSection(html, "poses"));
  EXPECT_TRUE(HasSection(html, "errors"));
  fs::remove(fs::path(dir) / "calibration.yaml");
  EXPECT_THROW(Report(dir), InputError);  // metrics.json alone is no known kind
}

TEST_F(HtmlReportTest, StringsFromTheFilesAreEscaped) {
  const std::string dir = Calibrate();
  const fs::path metrics = fs::path(dir) / "metrics.json";
  std::string text = Slurp(metrics);
  const std::string from = "\"robot\": \"ur10\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(),
               "\"robot\": \"<script>alert(1)</script><img src=x>&amp;\"");
  std::ofstream(metrics) << text;
  const std::string html = Report(dir);
  ExpectSelfContained(html);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;&lt;img src=x&gt;&amp;amp;"),
            std::string::npos);
}

TEST_F(HtmlReportTest, InMemorySourcesGiveTheDirectorysSummary) {
  const std::string dir = Calibrate();
  const ReportSources s = CalibrationReportSources(Slurp(fs::path(dir) / "metrics.json"),
                                                   Slurp(fs::path(dir) / "calibration.yaml"), dir);
  EXPECT_EQ(RenderHtmlSummary(s), RenderHtmlSummary(ReadReportSources(dir)));
}

TEST_F(HtmlReportTest, RunReportShowsLearnersTablesAndFigures) {
  const std::string html = Report(kPaperRun);
  ExpectSelfContained(html);
  const std::set<std::string> checked = CheckNumbers(html, kPaperRun);
  for (const char* key :
       {"nominal.test.mean_mm", "geometric.test.mean_mm", "calibration.0.held_out.test.rms_mm",
        "learners.0.compensated.test.mean_mm", "learners.0.compensated.test.mean_mm_std",
        "learners.20.residual.test.r2", "paired_comparisons.0.compensated_mean_mm.wilcoxon_p",
        "ablation.cells.53.test.compensated_mean_mm", "protocol.splits"}) {
    EXPECT_TRUE(checked.count(std::string("metrics.json:") + key)) << key;
  }
  EXPECT_TRUE(checked.count("tables/per_axis_errors.csv:1:geometric mean [mm]"));
  for (const char* id : {"errors", "poses", "identifiability", "learners", "paired", "ablation",
                         "figures", "tables"}) {
    EXPECT_TRUE(HasSection(html, id)) << id;
  }
  EXPECT_FALSE(HasSection(html, "parameters"));  // a run records no parameter values
  EXPECT_FALSE(HasSection(html, "learning-curve"));
  size_t images = 0;
  for (size_t p = html.find("data:image/png;base64,"); p != std::string::npos;
       p = html.find("data:image/png;base64,", p + 1))
    ++images;
  EXPECT_EQ(images, 8u);
  EXPECT_NE(html.find("data-figure=\"workspace_xz\" data-series=\"1\" data-points=\"60\""),
            std::string::npos);
}

TEST_F(HtmlReportTest, RunWithTermsAndMapsShowsThem) {
  const std::string html = Report(kLandgrafRun);
  const std::set<std::string> checked = CheckNumbers(html, kLandgrafRun);
  EXPECT_TRUE(checked.count("metrics.json:calibration.0.map.splits.0.cv_rms_mm"));
  EXPECT_TRUE(checked.count("metrics.json:calibration.0.selection.nested_test_mean_mm"));
  EXPECT_TRUE(checked.count("metrics.json:calibration.0.term_reach.workspace_max_mm"));
  EXPECT_TRUE(checked.count("metrics.json:paired_against_first.0.compensated_mean_mm.wilcoxon_p"));
  EXPECT_TRUE(HasSection(html, "terms"));
  EXPECT_TRUE(HasSection(html, "spectrum"));
  EXPECT_NE(html.find("chosen per split by inner CV from: compliance (all joints)"),
            std::string::npos);
}

TEST_F(HtmlReportTest, BundleAndEvaluationReports) {
  std::ofstream(dir_ / "config.yaml")
      << "data: {train: " << kUr10Data << "}\ncalibration: {model: mcpc}\n"
      << "diffusion: {samples: 20}\nlearners: [{name: gbdt, n_estimators: 30}]\n";
  const std::string model = (dir_ / "model").string(), eval = (dir_ / "eval").string();
  ASSERT_EQ(Run({"fit", (dir_ / "config.yaml").string(), "--out", model}), 0) << err_.str();
  ASSERT_EQ(
      Run({"evaluate", "--model", model, "--poses", kUr10Data, "--register", "10", "--out", eval}),
      0)
      << err_.str();
  const std::string bundle = Report(model);
  const std::set<std::string> in_bundle = CheckNumbers(bundle, model);
  EXPECT_TRUE(in_bundle.count("bundle.json:training_poses"));
  EXPECT_TRUE(in_bundle.count("bundle.json:robot.joints.5.upper"));
  EXPECT_TRUE(in_bundle.count("calibration.yaml:parameters.9.delta"));
  EXPECT_TRUE(in_bundle.count("calibration.yaml:identifiability.condition_number"));
  EXPECT_TRUE(HasSection(bundle, "parameters") && HasSection(bundle, "coverage"));
  EXPECT_FALSE(HasSection(bundle, "errors"));
  const std::string evaluation = Report(eval);
  ExpectSelfContained(evaluation);
  const std::set<std::string> in_eval = CheckNumbers(evaluation, eval);
  for (const char* key :
       {"nominal.mean_mm", "geometric.p95_mm", "compensated.max_mm",
        "rms_per_axis_mm.compensated.2", "reregistration.predicted_std_mm", "support.far_share"}) {
    EXPECT_TRUE(in_eval.count(std::string("metrics.json:") + key)) << key;
  }
  // 50 evaluated poses (10 re-registered the frame), three stages.
  EXPECT_NE(evaluation.find("data-figure=\"ecdf\" data-series=\"3\" data-points=\"150\""),
            std::string::npos);
  EXPECT_FALSE(HasSection(evaluation, "parameters"));
}

TEST_F(HtmlReportTest, UnknownDirectoriesAreInputErrors) {
  const std::string missing = (dir_ / "missing").string();
  testing_util::ExpectInputError([&] { ReadReportSources(missing); }, missing, 0, "",
                                 "no such directory");
  const std::string file = Write("file.txt", "x");
  testing_util::ExpectInputError([&] { ReadReportSources(file); }, file, 0, "", "not a directory");
  fs::create_directories(dir_ / "empty");
  testing_util::ExpectInputError([&] { ReadReportSources((dir_ / "empty").string()); },
                                 (dir_ / "empty").string(), 0, "",
                                 "expected an output directory of idcal calibrate");
  fs::create_directories(dir_ / "other");
  std::ofstream(dir_ / "other" / "metrics.json") << "{\"a\": 1}\n";
  testing_util::ExpectInputError([&] { ReadReportSources((dir_ / "other").string()); },
                                 (dir_ / "other").string(), 0, "", "none of the known kinds");
  std::ofstream(dir_ / "other" / "metrics.json") << "{\"a\": 1,\n \"b\": }\n";
  EXPECT_THROW(ReadReportSources((dir_ / "other").string()), InputError);
  fs::create_directories(dir_ / "fake_bundle");
  std::ofstream(dir_ / "fake_bundle" / "bundle.json") << "{\n\"format\": \"zip\"}\n";
  testing_util::ExpectInputError([&] { ReadReportSources((dir_ / "fake_bundle").string()); },
                                 (dir_ / "fake_bundle" / "bundle.json").string(), 2, "format",
                                 "idcal-bundle");
  // A CSV with a short row names its line.
  const std::string dir = Calibrate();
  std::ofstream(fs::path(dir) / "residuals.csv", std::ios::app) << "99,train,1\n";
  testing_util::ExpectInputError([&] { ReadReportSources(dir); },
                                 (fs::path(dir) / "residuals.csv").string(), 62, "",
                                 "a row of 3 fields");
}

TEST_F(HtmlReportTest, CommandWritesOnceAndRefusesBadDirectories) {
  const std::string dir = Calibrate();
  // calibrate wrote the page itself (outputs.report), before its directory was committed.
  const std::string staged = Slurp(fs::path(dir) / "report.html");
  EXPECT_EQ(staged.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(staged.find(".tmp-"), std::string::npos);  // it names the final directory
  EXPECT_EQ(Run({"report", dir}), cli::kExitBadInput);  // never overwritten silently
  EXPECT_NE(err_.str().find("--force"), std::string::npos) << err_.str();
  ASSERT_EQ(Run({"report", dir, "--force"}), 0) << err_.str();
  EXPECT_NE(out_.str().find("calibration report"), std::string::npos) << out_.str();
  const std::string written = Slurp(fs::path(dir) / "report.html");
  EXPECT_EQ(written, staged);  // the command's page
  const std::string out = (dir_ / "r.html").string();
  EXPECT_EQ(Run({"report", dir, "--out", out}), 0) << err_.str();
  EXPECT_EQ(Slurp(out), written);
  EXPECT_EQ(Run({"report", (dir_ / "nothing").string()}), cli::kExitBadInput);
  EXPECT_NE(err_.str().find((dir_ / "nothing").string()), std::string::npos) << err_.str();
  EXPECT_EQ(Run({"report"}), cli::kExitBadInput);
  EXPECT_EQ(Run({"report", "--help"}), 0);
  EXPECT_NE(out_.str().find("idcal report DIR"), std::string::npos);
}

}  // namespace
}  // namespace idcal
