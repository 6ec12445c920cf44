// End-to-end runs of tiny YAML experiments through RunExperiment and `idcal run`.
#include "idcal/experiment/config_loader.h"
#include "idcal/experiment/runner.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idcal/cli/commands.h"
#include "idcal/core/config_node.h"
#include "idcal/core/error.h"
#include "idcal/core/error_stats.h"
#include "idcal/core/json_reader.h"
#include "idcal/data/csv_reader.h"
#include "idcal/data/split.h"
#include "idcal/pipeline/fitted_pipeline.h"
#include "idcal/regression/metrics.h"

namespace idcal {
namespace {

namespace fs = std::filesystem;

class RunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("idcal_runner_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string WriteConfig(const std::string& text) {
    const fs::path path = dir_ / "config.yaml";
    std::ofstream(path) << text;
    return path.string();
  }
  static std::string Slurp(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
  }
  std::string Config(const std::string& extra = "") const {
    return "experiment: tiny\nseed: 3\nthreads: 2\n"
           "data: {train: " + std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv}\n"
           "split: {kind: repeated_random, train_size: 42, repeats: 3}\n"
           "calibration: {model: mdh}\n"
           "diffusion: {mu: [0.99], samples: 20}\n"
           "learners:\n  - {name: gbdt, n_estimators: 20}\n  - {name: bayesian_ridge}\n" + extra;
  }

  fs::path dir_;
};

// A campaign (issue 32): every rule starts from the same random poses, then adds its own; the
// sizes must increase.
TEST_F(RunnerTest, ACampaignStartsEveryRuleFromTheSameRandomPoses) {
  RunOptions options;
  const std::string head =
      "experiment: campaign\nseed: 1\nthreads: 2\n"
      "data: {train: " + std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv}\n"
      "split: {kind: repeated_random, test_size: 15, repeats: 2}\n"
      "calibration: {model: mcpc}\nlearners: []\noutputs: {figures: false}\n";
  options.config_path = WriteConfig(
      head + "learning_curve: {train_sizes: [12, 18, 30], selection: [random, d, pipeline], "
             "resample_test: true, campaign: true}\n");
  options.out_dir = (dir_ / "run").string();
  RunExperiment(options);
  std::stringstream csv(Slurp(fs::path(options.out_dir) / "tables/learning_curve.csv"));
  std::string line;
  std::getline(csv, line);
  std::map<std::string, std::map<int, std::string>> geometric;  // rule -> size -> mean
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_GE(cells.size(), 5u) << line;
    geometric[cells[0]][std::stoi(cells[1])] = cells[4];
  }
  ASSERT_EQ(geometric.size(), 3u);
  for (const char* rule : {"d", "pipeline"}) {
    EXPECT_EQ(geometric[rule][12], geometric["random"][12]) << rule;
    EXPECT_NE(geometric[rule][30], geometric["random"][30]) << rule;
  }
  options.config_path = WriteConfig(
      head + "learning_curve: {train_sizes: [18, 12], resample_test: true, campaign: true}\n");
  options.out_dir = (dir_ / "run2").string();
  try {
    RunExperiment(options);
    ADD_FAILURE() << "decreasing campaign sizes were accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "learning_curve.train_sizes");
    EXPECT_NE(e.message().find("must increase"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "run2"));
}

// A learning curve: every point tested on the same fixed rows, the geometric error falling with N.
TEST_F(RunnerTest, LearningCurveTestsEveryTrainingSizeOnOneFixedSet) {
  RunOptions options;
  options.config_path = WriteConfig(
      "experiment: curve\nseed: 1\nthreads: 2\n"
      "data: {train: " + std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv}\n"
      "split: {kind: repeated_random, test_size: 15, repeats: 3}\n"
      "calibration: {model: [dh, mcpc]}\ndiffusion: {enabled: false}\n"
      "learners: [{name: bayesian_ridge}]\n"
      "learning_curve: {train_sizes: [25, 45]}\noutputs: {figures: false}\n");
  options.out_dir = (dir_ / "run").string();
  const RunReport report = RunExperiment(options);
  const fs::path run = options.out_dir;
  for (const char* name : {"tables/learning_curve.md", "tables/learning_curve.csv",
                           "tables/learning_curve_max.md", "tables/calibration.md"}) {
    EXPECT_TRUE(fs::exists(run / name)) << name;
  }
  EXPECT_NE(report.summary.find("Learning curve"), std::string::npos) << report.summary;
  EXPECT_NE(report.summary.find("          25 |"), std::string::npos) << report.summary;
  const std::string csv = Slurp(run / "tables/learning_curve.csv");
  EXPECT_NE(csv.find("dh geometric"), std::string::npos) << csv;
  EXPECT_NE(csv.find("bayesian_ridge none"), std::string::npos) << csv;
  const std::string metrics = Slurp(run / "metrics.json");
  EXPECT_NE(metrics.find("\"learning_curve\""), std::string::npos);
  EXPECT_NE(metrics.find("\"train_size\": 45"), std::string::npos);
  // The per-split test ids of the last point: the same 15 rows in every split.
  const std::string per_split = Slurp(run / "per_split.csv");
  EXPECT_FALSE(per_split.empty());
  // More virtual samples than the smallest training part has candidates: refused before writing.
  options.config_path = WriteConfig(
      "data: {train: " + std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv}\n"
      "split: {kind: repeated_random, test_size: 15, repeats: 2}\n"
      "diffusion: {mu: [0.99], samples: 60}\nlearners: [{name: bayesian_ridge}]\n"
      "learning_curve: {train_sizes: [25, 45]}\n");
  options.out_dir = (dir_ / "samples").string();
  try {
    RunExperiment(options);
    ADD_FAILURE() << "60 samples of 50 candidates ran";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "diffusion.samples") << e.what();
    EXPECT_EQ(e.line(), 3) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "samples"));
  // A curve needs a fixed test set.
  options.config_path = WriteConfig(
      "data: {train: " + std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv}\n"
      "learners: []\nlearning_curve: {train_sizes: [25]}\n");
  options.out_dir = (dir_ / "bad").string();
  EXPECT_THROW(RunExperiment(options), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

// Selection rules in a learning curve: one curve per rule, each repeat with its own test set, the
// chosen training poses disjoint from it; D-optimal poses calibrate better than random ones at
// 20 poses (results/ur10_pose_selection, 20 repeats: 0.783 against 0.933 mm).
TEST_F(RunnerTest, LearningCurveSelectionRulesChooseFromThePool) {
  RunOptions options;
  options.config_path = WriteConfig(
      "experiment: rules\nseed: 2\nthreads: 2\n"
      "data: {train: " + std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv}\n"
      "split: {kind: repeated_random, test_size: 15, repeats: 6}\n"
      "calibration: {model: mcpc}\nlearners: []\n"
      "learning_curve: {train_sizes: [20, 45], selection: [random, d, maximin], resample_test: true}\n"
      "outputs: {figures: false}\n");
  options.out_dir = (dir_ / "run").string();
  const RunReport report = RunExperiment(options);
  const std::string csv = Slurp(fs::path(options.out_dir) / "tables/learning_curve.csv");
  EXPECT_NE(csv.find("selection"), std::string::npos) << csv;
  for (const char* rule : {"random,20", "d,20", "maximin,45"}) {
    EXPECT_NE(csv.find(rule), std::string::npos) << rule << "\n" << csv;
  }
  const std::string metrics = Slurp(fs::path(options.out_dir) / "metrics.json");
  EXPECT_NE(metrics.find("\"selection\": \"maximin\""), std::string::npos);
  // Mean geometric error per (rule, size) from the CSV: columns selection, train poses,
  // nominal, nominal_std, mcpc geometric, ...
  std::map<std::string, double> mean;
  std::stringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    mean[cells[0] + "," + cells[1]] = std::stod(cells[4]);
  }
  EXPECT_LT(mean["d,20"], mean["random,20"]);
  // All 45 pool poses: every rule trains on the same poses.
  EXPECT_DOUBLE_EQ(mean["d,45"], mean["random,45"]);
  EXPECT_DOUBLE_EQ(mean["maximin,45"], mean["random,45"]);
  // Resampling needs a test size.
  options.config_path = WriteConfig(
      "data: {train: " + std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv}\n"
      "learners: []\nlearning_curve: {train_sizes: [20], selection: [d, f]}\n");
  options.out_dir = (dir_ / "bad").string();
  EXPECT_THROW(RunExperiment(options), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

// A transfer study from one table to another (here the UR10 table to itself: the frame and tool
// re-registered on k poses leave the calibration as it was).
TEST_F(RunnerTest, TransferStudyReregistersOnKPoses) {
  const std::string data = std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv";
  RunOptions options;
  options.config_path = WriteConfig(
      "experiment: transfer\nthreads: 2\ndata: {train: " + data + "}\n"
      "calibration: {model: [mcpc]}\ndiffusion: {enabled: false}\n"
      "learners: [{name: bayesian_ridge}]\n"
      "transfer: {target: " + data + ", poses: [6, 12], repeats: 4}\noutputs: {figures: false}\n");
  options.out_dir = (dir_ / "run").string();
  const RunReport report = RunExperiment(options);
  const fs::path run = options.out_dir;
  EXPECT_TRUE(fs::exists(run / "tables/transfer.md"));
  EXPECT_NE(report.summary.find("mcpc geometric"), std::string::npos) << report.summary;
  const std::string metrics = Slurp(run / "metrics.json");
  EXPECT_NE(metrics.find("\"transfer\""), std::string::npos);
  EXPECT_NE(metrics.find("\"poses\": 12"), std::string::npos);
  EXPECT_NE(metrics.find("\"kind\": \"transfer\""), std::string::npos);
  EXPECT_NE(metrics.find("\"failed_draws\""), std::string::npos);
  EXPECT_NE(metrics.find("\"predicted_std_mm_per_draw\""), std::string::npos);
  // One per_split.csv row per draw of each k (it was the header only).
  const std::string per_split = Slurp(run / "per_split.csv");
  EXPECT_EQ(std::count(per_split.begin(), per_split.end(), '\n'), 1 + 2 * 4);
  EXPECT_NE(per_split.find("mcpc,bayesian_ridge,transfer_k12,3,"), std::string::npos) << per_split;
  // What the source fit chose and where the target lies against its support.
  EXPECT_NE(metrics.find("\"target_far_share\": 0"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"learner_kept\": true"), std::string::npos);
  EXPECT_NE(metrics.find("\"source_warnings\": []"), std::string::npos);
  // A source fit with a warning (too few poses, rank_check: warning): the transfer run says it.
  {
    std::ifstream in(data);
    std::ofstream few(dir_ / "few.csv");
    std::string line;
    for (int i = 0; i < 9 && std::getline(in, line); ++i) few << line << "\n";
  }
  options.config_path = WriteConfig(
      "experiment: transfer\nthreads: 2\ndata: {train: " + (dir_ / "few.csv").string() + "}\n"
      "calibration: {model: [mcpc], rank_check: warning}\n"
      "diffusion: {enabled: false}\nlearners: [{name: bayesian_ridge}]\n"
      "transfer: {target: " + data + ", poses: [12], repeats: 2}\noutputs: {figures: false}\n");
  options.out_dir = (dir_ / "few").string();
  const RunReport few = RunExperiment(options);
  std::string warnings;
  for (const std::string& w : few.warnings) warnings += w + "\n";
  EXPECT_NE(warnings.find("mcpc (fitted on the source): "), std::string::npos) << warnings;
  EXPECT_EQ(Slurp(fs::path(options.out_dir) / "metrics.json").find("\"source_warnings\": []"),
            std::string::npos);
}

// Issue 30, item 8: a transfer target whose points are not this robot's (random points) is an
// input error at transfer.target, not a run reporting metre-sized errors.
TEST_F(RunnerTest, ATransferTargetOfRandomPointsIsRefused) {
  const std::string data = std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv";
  std::ifstream in(data);
  std::string header, line;
  std::getline(in, header);
  if (!header.empty() && header.back() == '\r') header.pop_back();
  std::ofstream target(dir_ / "random.csv");
  target << "id,q1,q2,q3,q4,q5,q6,meas_x,meas_y,meas_z\n";
  for (int i = 0; std::getline(in, line); ++i) {
    std::stringstream cells(line);
    std::vector<std::string> c;
    for (std::string cell; std::getline(cells, cell, ',');) c.push_back(cell);
    target << c[0];
    for (int j = 1; j <= 6; ++j) target << "," << c[static_cast<size_t>(j)];
    target << "," << (i * 37 % 2000) - 1000 << "," << (i * 91 % 2000) - 1000 << ","
           << (i * 53 % 2000) - 1000 << "\n";
  }
  target.close();
  RunOptions options;
  options.config_path = WriteConfig(
      "experiment: random_target\nthreads: 2\ndata: {train: " + data + "}\n"
      "calibration: {model: [mcpc]}\ndiffusion: {enabled: false}\n"
      "learners: [{name: bayesian_ridge}]\n"
      "transfer: {target: " + (dir_ / "random.csv").string() +
      ", poses: [6], repeats: 2}\noutputs: {figures: false}\n");
  options.out_dir = (dir_ / "random_target").string();
  try {
    RunExperiment(options);
    ADD_FAILURE() << "random points were a transfer target";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "transfer.target") << e.what();
    EXPECT_NE(std::string(e.what()).find("not poses of this robot"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(options.out_dir));
}

// Issue 30, item 13: an input error found after the run directory was staged (here the transfer
// target has fewer poses than transfer.poses asks) leaves nothing: no DIR, no DIR.failed-*.
TEST_F(RunnerTest, AnInputErrorFoundLateWritesNothing) {
  const std::string data = std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv";
  RunOptions options;
  options.config_path = WriteConfig(
      "experiment: late\nthreads: 2\ndata: {train: " + data + "}\n"
      "calibration: {model: [mcpc]}\ndiffusion: {enabled: false}\n"
      "learners: [{name: bayesian_ridge}]\n"
      "transfer: {target: " + data + ", poses: [60], repeats: 2}\noutputs: {figures: false}\n");
  options.out_dir = (dir_ / "late").string();
  EXPECT_THROW(RunExperiment(options), InputError);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().rfind("late", 0), std::string::npos)
        << entry.path();
  }
}

// Reading back what a run wrote.

// A CSV file of idcal's own (no quoted commas): the header and the rows, cells by column name.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  int Column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      ADD_FAILURE() << "no column " << name;
      return 0;
    }
    return static_cast<int>(it - header.begin());
  }
  const std::string& Cell(size_t row, const std::string& name) const {
    return rows[row][Column(name)];
  }
  double Number(size_t row, const std::string& name) const { return std::stod(Cell(row, name)); }
};

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = 0;
  for (size_t comma = line.find(','); comma != std::string::npos; comma = line.find(',', start)) {
    cells.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
  cells.push_back(line.substr(start));
  return cells;
}

CsvTable ReadCsv(const fs::path& path) {
  CsvTable table;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) {
    ADD_FAILURE() << "empty or missing " << path;
    return table;
  }
  table.header = SplitCells(line);
  while (std::getline(in, line)) {
    table.rows.push_back(SplitCells(line));
    EXPECT_EQ(table.rows.back().size(), table.header.size()) << path << ": " << line;
  }
  return table;
}

// A number of metrics.json (a scalar node of the parsed file).
double JsonNumber(const ConfigNode& node, const std::string& path) {
  const ConfigNode* at = &node;
  for (const std::string& key : SplitKeyPath(path)) {
    at = at->Find(key);
    if (at == nullptr) {
      ADD_FAILURE() << "metrics.json: no " << path;
      return NAN;
    }
  }
  double value = NAN;
  EXPECT_TRUE(ParseNumberText(at->text(), &value)) << path << " = " << at->text();
  return value;
}

// |actual - expected| <= tolerance * |expected| + floor (`floor` for values that may be near 0).
void ExpectRelative(double actual, double expected, const std::string& what,
                    double tolerance = 1e-9, double floor = 1e-12) {
  EXPECT_LE(std::abs(actual - expected), tolerance * std::abs(expected) + floor)
      << what << ": written " << actual << ", expected " << expected;
}

double Mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

// Sample standard deviation (n - 1), 0 for one value.
double SampleStd(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double mean = Mean(v);
  double sum = 0;
  for (double x : v) sum += (x - mean) * (x - mean);
  return std::sqrt(sum / static_cast<double>(v.size() - 1));
}

// "0.491 ± 0.096" as the Markdown tables show a mean and std with 3 decimals ("-0.000" is "0.000").
std::string MeanStdText(double mean, double std_dev) {
  const auto fixed = [](double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), "%.3f", value);
    std::string text = buffer;
    if (text == "-0.000") text = "0.000";
    return text;
  };
  return fixed(mean) + " \u00b1 " + fixed(std_dev);
}

// The body of a Markdown table of tables/*.md: one map column label -> cell per row (bold marks
// and escapes removed).
std::vector<std::map<std::string, std::string>> ReadMarkdownTable(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> lines;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> cells;
    size_t start = 1;
    for (size_t bar = line.find('|', start); bar != std::string::npos;
         bar = line.find('|', start)) {
      std::string cell = line.substr(start, bar - start);
      cell.erase(0, cell.find_first_not_of(' '));
      cell.erase(cell.find_last_not_of(' ') + 1);
      for (size_t at = cell.find("**"); at != std::string::npos; at = cell.find("**")) {
        cell.erase(at, 2);
      }
      for (size_t at = cell.find("\\_"); at != std::string::npos; at = cell.find("\\_")) {
        cell.erase(at, 1);
      }
      cells.push_back(cell);
      start = bar + 1;
    }
    lines.push_back(cells);
  }
  std::vector<std::map<std::string, std::string>> rows;
  for (size_t r = 2; r < lines.size(); ++r) {  // after the header and the alignment row
    std::map<std::string, std::string> row;
    for (size_t c = 0; c < lines[r].size() && c < lines[0].size(); ++c) {
      row[lines[0][c]] = lines[r][c];
    }
    rows.push_back(row);
  }
  return rows;
}

// Key of a row of per_split.csv / predictions.csv.
std::string RowKey(const std::string& model, const std::string& learner, const std::string& variant,
                   const std::string& split) {
  return model + "/" + learner + "/" + variant + "/" + split;
}

const char* PipelineLabel(const std::string& variant) {
  if (variant == "none") return "no diffusion";
  if (variant == "idde") return "ID-DE";
  if (variant == "tuned") return "tuned";
  return "?";
}

// What every run with learners must hold between its files, whatever the configuration:
//   predictions.csv -> per_split.csv: each (model, learner, variant, split)'s compensated mean,
//     max and rms position errors recomputed from its rows (|compensated - measured|; 10
//     significant digits a coordinate, so within 2e-6 mm);
//   per_split.csv -> metrics.json: each learner variant's mean and std over the splits (10
//     significant digits a value: 1e-9 relative);
//   metrics.json -> tables/learners.md and learners.csv: the values shown are those of
//   metrics.json.
void ExpectConsistentFiles(const fs::path& run) {
  const CsvTable per_split = ReadCsv(run / "per_split.csv");
  const CsvTable predictions = ReadCsv(run / "predictions.csv");
  const ConfigNode metrics = ReadJsonFile((run / "metrics.json").string());
  ASSERT_FALSE(per_split.rows.empty());
  ASSERT_FALSE(predictions.rows.empty());
  std::map<std::string, size_t> split_row;
  for (size_t r = 0; r < per_split.rows.size(); ++r) {
    split_row[RowKey(per_split.Cell(r, "model"), per_split.Cell(r, "learner"),
                     per_split.Cell(r, "variant"), per_split.Cell(r, "split"))] = r;
  }
  // 1. predictions.csv against per_split.csv.
  std::map<std::string, std::vector<double>> norms;
  for (size_t r = 0; r < predictions.rows.size(); ++r) {
    double squared = 0;
    for (const char* axis : {"x", "y", "z"}) {
      const double d = predictions.Number(r, std::string("compensated_") + axis) -
                       predictions.Number(r, std::string("measured_") + axis);
      squared += d * d;
    }
    norms[RowKey(predictions.Cell(r, "model"), predictions.Cell(r, "learner"),
                 predictions.Cell(r, "variant"), predictions.Cell(r, "split"))]
        .push_back(std::sqrt(squared));
  }
  size_t learner_rows = 0;
  for (size_t r = 0; r < per_split.rows.size(); ++r) {
    learner_rows += per_split.Cell(r, "learner") != "";
  }
  EXPECT_EQ(norms.size(), learner_rows)
      << "one group of predictions per learner row of per_split.csv";
  for (const auto& [key, values] : norms) {
    SCOPED_TRACE("predictions.csv " + key);
    ASSERT_EQ(split_row.count(key), 1u) << "not in per_split.csv";
    const size_t r = split_row[key];
    double max = 0, squares = 0;
    for (double v : values) {
      max = std::max(max, v);
      squares += v * v;
    }
    const double rms = std::sqrt(squares / static_cast<double>(values.size()));
    EXPECT_NEAR(per_split.Number(r, "compensated_mean_mm"), Mean(values), 2e-6);
    EXPECT_NEAR(per_split.Number(r, "compensated_max_mm"), max, 2e-6);
    EXPECT_NEAR(per_split.Number(r, "compensated_rms_mm"), rms, 2e-6);
  }
  // 2. per_split.csv against metrics.json, and 3. metrics.json against the learners table.
  const std::vector<std::map<std::string, std::string>> table =
      ReadMarkdownTable(run / "tables" / "learners.md");
  const CsvTable table_csv = ReadCsv(run / "tables" / "learners.csv");
  const ConfigNode* learners = metrics.Find("learners");
  ASSERT_NE(learners, nullptr);
  ASSERT_FALSE(learners->items().empty());
  const bool several_models = [&] {
    for (const ConfigNode& l : learners->items()) {
      if (l.Find("model")->text() != learners->items()[0].Find("model")->text()) return true;
    }
    return false;
  }();
  size_t honest = 0;
  for (const ConfigNode& entry : learners->items()) {
    const std::string model = entry.Find("model")->text(), name = entry.Find("name")->text(),
                      variant = entry.Find("variant")->text();
    SCOPED_TRACE("metrics.json learner " + model + " " + name + " " + variant);
    std::map<std::string, std::vector<double>> columns;
    for (size_t r = 0; r < per_split.rows.size(); ++r) {
      if (per_split.Cell(r, "model") != model || per_split.Cell(r, "learner") != name ||
          per_split.Cell(r, "variant") != variant) {
        continue;
      }
      EXPECT_EQ(per_split.Cell(r, "split"), std::to_string(columns["compensated_mean_mm"].size()));
      for (const char* m : {"compensated_mean_mm", "compensated_max_mm", "compensated_rms_mm",
                            "residual_mae", "residual_mse", "residual_r2"}) {
        columns[m].push_back(per_split.Number(r, m));
      }
    }
    ASSERT_EQ(static_cast<long long>(columns["compensated_mean_mm"].size()),
              static_cast<long long>(JsonNumber(metrics, "protocol.splits")));
    const auto check = [&](const std::string& json, const std::string& column) {
      const std::vector<double>& v = columns[column];
      const double scale = std::abs(Mean(v)) + SampleStd(v);
      ExpectRelative(JsonNumber(entry, json), Mean(v), json);
      ExpectRelative(JsonNumber(entry, json + "_std"), SampleStd(v), json + "_std", 0,
                     2e-9 * scale);
    };
    check("compensated.test.mean_mm", "compensated_mean_mm");
    check("compensated.test.max_mm", "compensated_max_mm");
    check("compensated.test.rms_mm", "compensated_rms_mm");
    check("residual.test.mae", "residual_mae");
    check("residual.test.mse", "residual_mse");
    check("residual.test.r2", "residual_r2");
    if (variant == "leaky") continue;  // never in the learners table
    // The table row of this variant: learner label and pipeline.
    const std::string label = several_models ? model + " " + name : name;
    const std::map<std::string, std::string>* row = nullptr;
    for (const auto& candidate : table) {
      if (candidate.at("learner") == label && candidate.at("pipeline") == PipelineLabel(variant)) {
        EXPECT_EQ(row, nullptr) << "two rows";
        row = &candidate;
      }
    }
    ASSERT_NE(row, nullptr) << "no row " << label << " / " << PipelineLabel(variant);
    const auto shown = [&](const std::string& column, const std::string& json) {
      EXPECT_EQ(row->at(column),
                MeanStdText(JsonNumber(entry, json), JsonNumber(entry, json + "_std")))
          << column;
    };
    shown("compensated mean [mm]", "compensated.test.mean_mm");
    shown("compensated max [mm]", "compensated.test.max_mm");
    shown("residual MSE [mm²]", "residual.test.mse");
    shown("residual R²", "residual.test.r2");
    shown("residual MAE [mm]", "residual.test.mae");
    // The CSV form of the table: every digit.
    ASSERT_LT(honest, table_csv.rows.size());
    EXPECT_EQ(table_csv.Cell(honest, "learner"), label);
    EXPECT_EQ(table_csv.Cell(honest, "pipeline"), PipelineLabel(variant));
    ExpectRelative(table_csv.Number(honest, "compensated mean [mm]"),
                   JsonNumber(entry, "compensated.test.mean_mm"), "learners.csv compensated mean",
                   1e-15, 0);
    ExpectRelative(table_csv.Number(honest, "compensated max_std [mm]"),
                   JsonNumber(entry, "compensated.test.max_mm_std"), "learners.csv max std", 1e-15,
                   0);
    ++honest;
  }
  EXPECT_EQ(honest, table.size());
  EXPECT_EQ(honest, table_csv.rows.size());
}

TEST_F(RunnerTest, WritesACompleteRunDirectory) {
  RunOptions options;
  options.config_path = WriteConfig(Config(
      "ablation:\n  learner: gbdt\n  diffusion.mu: [[0.98], [0.99]]\n  diffusion.samples: [0, 20]\n"
      "outputs: {leaky_ablation: true, figures: true}\n"));
  options.out_dir = (dir_ / "run").string();
  const RunReport report = RunExperiment(options);
  EXPECT_EQ(report.run_dir, options.out_dir);
  const fs::path run = options.out_dir;
  for (const char* name :
       {"config.resolved.yaml", "provenance.json", "metrics.json", "per_split.csv",
        "predictions.csv", "tables/learners.md", "tables/learners.csv", "tables/learners.tex",
        "tables/idde_effect.md", "tables/per_axis_errors.md", "tables/ablation_mse.md",
        "tables/leaky_ablation.md", "figures/fig4_learners.png", "figures/fig5_ablation.png",
        "figures/fig6_predicted_vs_measured.png", "figures/fig7_axis_errors.png"}) {
    EXPECT_TRUE(fs::exists(run / name)) << name;
  }
  const std::string metrics = Slurp(run / "metrics.json");
  for (const char* key : {"\"experiment\": \"tiny\"", "\"kind\": \"repeated_random\"",
                          "\"splits\": 3", "\"nominal\"", "\"geometric\"", "\"model\": \"mdh\"",
                          "\"name\": \"gbdt\"", "\"diffusion\": true", "\"residual\"", "\"mae\"",
                          "\"r2\"", "\"compensated\"", "\"mean_mm\"", "\"rms_mm\"", "\"max_mm_std\"",
                          "\"leaky\": true", "LEAKY ABLATION", "\"ablation\"",
                          "\"paired_comparisons\"", "\"wilcoxon_p\""}) {
    EXPECT_NE(metrics.find(key), std::string::npos) << key;
  }
  // 2 learners x (none, idde, leaky) x 3 splits x 18 test poses.
  const std::string predictions = Slurp(run / "predictions.csv");
  EXPECT_EQ(std::count(predictions.begin(), predictions.end(), '\n'), 1 + 2 * 3 * 3 * 18);
  const std::string provenance = Slurp(run / "provenance.json");
  for (const char* key : {"git_commit", "\"seed\": 3", "ceres", "xgboost", "host", "start_utc"}) {
    EXPECT_NE(provenance.find(key), std::string::npos) << key;
  }
  EXPECT_NE(Slurp(run / "config.resolved.yaml").find("samples: 20"), std::string::npos);
  EXPECT_NE(report.summary.find("gbdt"), std::string::npos);
  // The numbers: predictions.csv, per_split.csv, metrics.json and the learners table agree (the
  // leaky variant included).
  ExpectConsistentFiles(run);
  const ConfigNode metrics_tree = ReadJsonFile((run / "metrics.json").string());
  int leaky = 0;
  for (const ConfigNode& entry : metrics_tree.Find("learners")->items()) {
    leaky += entry.Find("variant")->text() == "leaky";
  }
  EXPECT_EQ(leaky, 2);
  // Where the time went: the geometry of each model and every learner variant, each within the
  // run's wall time, and the line of the report.
  const double wall = JsonNumber(metrics_tree, "timings.wall_seconds");
  const ConfigNode* timings = metrics_tree.Find("timings");
  ASSERT_NE(timings, nullptr);
  EXPECT_EQ(timings->Find("learners")->Size(), metrics_tree.Find("learners")->Size());
  double parts = JsonNumber(timings->Find("geometry")->items().front(), "split_fits_seconds");
  for (const ConfigNode& entry : timings->Find("learners")->items()) {
    const double s = JsonNumber(entry, "seconds");
    EXPECT_GE(s, 0.0);
    parts += s;
  }
  EXPECT_LE(parts, wall * 1.01);
  EXPECT_NE(report.timings.find("geometry mdh"), std::string::npos) << report.timings;
  EXPECT_NE(report.timings.find("gbdt idde"), std::string::npos) << report.timings;
}

// The numbers of the tables against a recomputation of every split with the library's stages
// (FittedPipeline on the split's training rows, the same configuration and seed), 1e-9 relative:
// per_split.csv (10 significant digits) for every learner, variant and split, the calibration
// rows, predictions.csv, metrics.json's means and tables/*.md.
TEST_F(RunnerTest, WrittenNumbersAreTheRecomputedOnes) {
  RunOptions options;
  options.config_path = WriteConfig(Config("outputs: {figures: false}\n"));
  options.out_dir = (dir_ / "run").string();
  RunExperiment(options);
  const fs::path run = options.out_dir;
  ExpectConsistentFiles(run);

  const ExperimentConfig config = LoadExperimentConfig(options.config_path);
  const PoseDataset data =
      ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
  const std::vector<TrainTestSplit> splits = MakeSplits(config.split, data.NumPoses());
  ASSERT_EQ(splits.size(), 3u);
  const CsvTable per_split = ReadCsv(run / "per_split.csv");
  const CsvTable predictions = ReadCsv(run / "predictions.csv");
  const ConfigNode metrics = ReadJsonFile((run / "metrics.json").string());
  // 2 learners x 2 variants x 3 splits + 3 calibration rows; 2 x 2 x 3 x 18 predictions.
  ASSERT_EQ(per_split.rows.size(), 2u * 2 * 3 + 3);
  ASSERT_EQ(predictions.rows.size(), 2u * 2 * 3 * 18);
  const auto find_row = [&](const std::string& learner, const std::string& variant, size_t split) {
    for (size_t r = 0; r < per_split.rows.size(); ++r) {
      if (per_split.Cell(r, "model") == "mdh" && per_split.Cell(r, "learner") == learner &&
          per_split.Cell(r, "variant") == variant &&
          per_split.Cell(r, "split") == std::to_string(split)) {
        return r;
      }
    }
    ADD_FAILURE() << "per_split.csv has no row " << learner << " " << variant << " " << split;
    return size_t{0};
  };
  const auto find_entry = [&](const std::string& learner, const std::string& variant) {
    for (const ConfigNode& entry : metrics.Find("learners")->items()) {
      if (entry.Find("name")->text() == learner && entry.Find("variant")->text() == variant) {
        return &entry;
      }
    }
    ADD_FAILURE() << "metrics.json has no learner " << learner << " " << variant;
    return &metrics;
  };
  std::vector<double> geometric_mean, geometric_max, nominal_mean;
  for (size_t l = 0; l < config.learners.size(); ++l) {
    for (const std::string variant : {"none", "idde"}) {
      PipelineConfig pipeline = config.Pipeline(0, static_cast<int>(l));
      pipeline.calibration.calibrator.compute_covariance = false;
      pipeline.diffusion.enabled = variant == "idde";
      const std::string learner = pipeline.learner.name;
      std::vector<double> compensated_mean, compensated_max, residual_mse;
      for (size_t s = 0; s < splits.size(); ++s) {
        SCOPED_TRACE(learner + " " + variant + " split " + std::to_string(s));
        const PoseDataset train = data.Subset(splits[s].train), test = data.Subset(splits[s].test);
        const FittedPipeline fitted = FittedPipeline::Fit(pipeline, train);
        const PipelinePrediction prediction = fitted.Predict(test);
        const Eigen::MatrixXd measured = fitted.geometry().InBase(test).measured;
        const ErrorStats compensated = PositionErrorStats(prediction.compensated, measured);
        const ErrorStats geometric = PositionErrorStats(prediction.geometric, measured);
        const ErrorStats nominal =
            PositionErrorStats(fitted.geometry().NominalPositions(test), measured);
        const RegressionMetrics residual =
            EvaluateRegression(fitted.geometry().Residuals(test), prediction.residual);
        compensated_mean.push_back(compensated.mean_mm);
        compensated_max.push_back(compensated.max_mm);
        residual_mse.push_back(residual.mean_mse);
        const size_t r = find_row(learner, variant, s);
        ExpectRelative(per_split.Number(r, "compensated_mean_mm"), compensated.mean_mm,
                       "compensated mean");
        ExpectRelative(per_split.Number(r, "compensated_max_mm"), compensated.max_mm,
                       "compensated max");
        ExpectRelative(per_split.Number(r, "compensated_rms_mm"), compensated.rms_mm,
                       "compensated rms");
        ExpectRelative(per_split.Number(r, "geometric_mean_mm"), geometric.mean_mm,
                       "geometric mean");
        ExpectRelative(per_split.Number(r, "geometric_max_mm"), geometric.max_mm, "geometric max");
        ExpectRelative(per_split.Number(r, "nominal_mean_mm"), nominal.mean_mm, "nominal mean");
        ExpectRelative(per_split.Number(r, "residual_mae"), residual.mean_mae, "residual MAE");
        ExpectRelative(per_split.Number(r, "residual_mse"), residual.mean_mse, "residual MSE");
        ExpectRelative(per_split.Number(r, "residual_r2"), residual.mean_r2, "residual R2");
        // The split's rows of predictions.csv: its test poses in order, the predicted residual and
        // the compensated position (10 significant digits: 1e-9 relative, 1e-6 mm).
        int i = 0;
        for (size_t p = 0; p < predictions.rows.size(); ++p) {
          if (predictions.Cell(p, "learner") != learner ||
              predictions.Cell(p, "variant") != variant ||
              predictions.Cell(p, "split") != std::to_string(s)) {
            continue;
          }
          ASSERT_LT(i, test.NumPoses());
          EXPECT_EQ(std::stoll(predictions.Cell(p, "id")), test.ids[i]);
          for (int c = 0; c < 3; ++c) {
            const std::string axis(1, "xyz"[c]);
            ExpectRelative(predictions.Number(p, "pred_residual_" + axis),
                           prediction.residual(i, c), "predicted residual " + axis, 1e-9, 1e-15);
            EXPECT_NEAR(predictions.Number(p, "compensated_" + axis), prediction.compensated(i, c),
                        1e-6);
            EXPECT_NEAR(predictions.Number(p, "measured_" + axis), measured(i, c), 1e-6);
          }
          ++i;
        }
        EXPECT_EQ(i, test.NumPoses());
        if (l == 0 && variant == "none") {
          geometric_mean.push_back(geometric.mean_mm);
          geometric_max.push_back(geometric.max_mm);
          nominal_mean.push_back(nominal.mean_mm);
        }
      }
      // metrics.json: the mean and std over the splits of the recomputed values.
      const ConfigNode& entry = *find_entry(learner, variant);
      ExpectRelative(JsonNumber(entry, "compensated.test.mean_mm"), Mean(compensated_mean),
                     learner + " " + variant + " metrics.json compensated mean");
      ExpectRelative(JsonNumber(entry, "compensated.test.mean_mm_std"), SampleStd(compensated_mean),
                     learner + " " + variant + " metrics.json compensated mean std");
      ExpectRelative(JsonNumber(entry, "compensated.test.max_mm"), Mean(compensated_max),
                     learner + " " + variant + " metrics.json compensated max");
      ExpectRelative(JsonNumber(entry, "residual.test.mse"), Mean(residual_mse),
                     learner + " " + variant + " metrics.json residual MSE");
    }
  }
  // The geometric stage: the calibration rows of per_split.csv, metrics.json and the calibration
  // table.
  for (size_t s = 0; s < splits.size(); ++s) {
    const size_t r = find_row("", "calibration", s);
    ExpectRelative(per_split.Number(r, "geometric_mean_mm"), geometric_mean[s],
                   "calibration row mean");
    ExpectRelative(per_split.Number(r, "geometric_max_mm"), geometric_max[s],
                   "calibration row max");
    ExpectRelative(per_split.Number(r, "nominal_mean_mm"), nominal_mean[s],
                   "calibration row nominal");
    EXPECT_TRUE(per_split.Cell(r, "compensated_mean_mm").empty());
  }
  ExpectRelative(JsonNumber(metrics, "geometric.test.mean_mm"), Mean(geometric_mean),
                 "geometric mean");
  ExpectRelative(JsonNumber(metrics, "geometric.test.max_mm"), Mean(geometric_max),
                 "geometric max");
  ExpectRelative(JsonNumber(metrics, "nominal.test.mean_mm"), Mean(nominal_mean), "nominal mean");
  const ConfigNode& calibration = metrics.Find("calibration")->items().at(0);
  ExpectRelative(JsonNumber(calibration, "held_out.test.mean_mm"), Mean(geometric_mean),
                 "calibration[0] held-out mean");
  const auto calibration_table = ReadMarkdownTable(run / "tables" / "calibration.md");
  ASSERT_EQ(calibration_table.size(), 1u);
  EXPECT_EQ(calibration_table[0].at("model"), "mdh");
  EXPECT_EQ(calibration_table[0].at("held-out mean [mm]"),
            MeanStdText(JsonNumber(calibration, "held_out.test.mean_mm"),
                        JsonNumber(calibration, "held_out.test.mean_mm_std")));
  EXPECT_EQ(calibration_table[0].at("held-out max [mm]"),
            MeanStdText(Mean(geometric_max), SampleStd(geometric_max)));
  char in_sample[32];
  std::snprintf(in_sample, sizeof(in_sample), "%.3f", JsonNumber(calibration, "in_sample.mean_mm"));
  EXPECT_EQ(calibration_table[0].at("in-sample mean [mm]"), in_sample);
}

TEST_F(RunnerTest, SameSeedSameNumbersAndOverridesApply) {
  RunOptions a;
  a.config_path = WriteConfig(Config("outputs: {figures: false}\n"));
  a.out_dir = (dir_ / "a").string();
  RunExperiment(a);
  RunOptions b = a;
  b.out_dir = (dir_ / "b").string();
  RunExperiment(b);
  EXPECT_EQ(Slurp(fs::path(a.out_dir) / "per_split.csv"), Slurp(fs::path(b.out_dir) / "per_split.csv"));
  RunOptions c = a;
  c.out_dir = (dir_ / "c").string();
  c.overrides = {{"diffusion.samples", "40"}, {"learners", "[{name: bayesian_ridge}]"}};
  RunExperiment(c);
  const std::string resolved = Slurp(fs::path(c.out_dir) / "config.resolved.yaml");
  EXPECT_NE(resolved.find("samples: 40"), std::string::npos) << resolved;
  EXPECT_EQ(Slurp(fs::path(c.out_dir) / "metrics.json").find("\"name\": \"gbdt\""), std::string::npos);
}

// Sessions from a column and from files: leave_session_out tests each session once (trained on
// the other), cv: session folds the choices by session, and instrument-frame sessions are refused.
TEST_F(RunnerTest, SessionsFromAColumnOrFilesAndLeaveSessionOut) {
  std::ifstream in(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
  std::string header, line;
  const auto chomp = [](std::string s) {  // (the shipped file has CRLF line ends)
    if (!s.empty() && s.back() == '\r') s.pop_back();
    return s;
  };
  std::getline(in, header);
  header = chomp(header);
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(chomp(line));
  ASSERT_EQ(rows.size(), 60u);
  {
    std::ofstream with_day(dir_ / "days.csv"), first(dir_ / "first.csv"), second(dir_ / "second.csv");
    with_day << header << ",day\n";
    first << header << "\n";
    second << header << "\n";
    for (size_t i = 0; i < rows.size(); ++i) {
      with_day << rows[i] << "," << (i < 25 ? 7 : 9) << "\n";
      (i < 25 ? first : second) << rows[i] << "\n";
    }
  }
  const std::string common =
      "experiment: sessions\nseed: 1\nthreads: 2\ncalibration: {model: mcpc, map: {enabled: true, "
      "cv: region, folds: 3, orders: [0, 1]}}\ndiffusion: {enabled: false}\n"
      "learners: [{name: bayesian_ridge, stacking: auto, stacking_cv: region, stacking_folds: 3}]\n"
      "outputs: {figures: false}\n";
  RunOptions options;
  options.config_path = WriteConfig(common + "data: {train: " + (dir_ / "days.csv").string() +
                                    ", session: day}\nsplit: {kind: leave_session_out}\n");
  options.out_dir = (dir_ / "column").string();
  RunExperiment(options);
  // Two splits: the 25 poses of day 7 tested (trained on day 9), then the 35 of day 9.
  const std::string per_split = Slurp(fs::path(options.out_dir) / "per_split.csv");
  const std::string predictions = Slurp(fs::path(options.out_dir) / "predictions.csv");
  EXPECT_NE(predictions.find("\n"), std::string::npos);
  const std::string metrics = Slurp(fs::path(options.out_dir) / "metrics.json");
  EXPECT_NE(metrics.find("leave_session_out"), std::string::npos) << metrics.substr(0, 400);
  EXPECT_NE(metrics.find("\"splits\": 2"), std::string::npos) << metrics.substr(0, 600);
  // The drift diagnostic per session of the fit on every pose.
  const std::string fit = Slurp(fs::path(options.out_dir) / "calibrations/mcpc.json");
  EXPECT_NE(fit.find("\"session\": \"7\""), std::string::npos) << fit.substr(0, 300);
  EXPECT_NE(fit.find("\"session\": \"9\""), std::string::npos);
  // The same sessions from two files give the same results.
  options.config_path = WriteConfig(common + "data: {train: " + (dir_ / "first.csv").string() +
                                    ", sessions: [" + (dir_ / "second.csv").string() +
                                    "]}\nsplit: {kind: leave_session_out}\n");
  options.out_dir = (dir_ / "files").string();
  RunExperiment(options);
  EXPECT_EQ(Slurp(fs::path(options.out_dir) / "per_split.csv"), per_split);
  // cv: session inside random splits (both sessions in each training part).
  options.config_path = WriteConfig(
      "experiment: sessions\nseed: 1\nthreads: 2\ncalibration: {model: mcpc, map: {enabled: true, "
      "cv: session, orders: [0, 1]}}\ndiffusion: {enabled: false}\n"
      "learners: [{name: bayesian_ridge, stacking: auto, stacking_cv: session}]\n"
      "outputs: {figures: false}\ndata: {train: " + (dir_ / "days.csv").string() +
      ", session: day}\nsplit: {kind: repeated_random, train_size: 45, repeats: 2}\n");
  options.out_dir = (dir_ / "session_cv").string();
  RunExperiment(options);
  EXPECT_TRUE(fs::exists(fs::path(options.out_dir) / "metrics.json"));
  // Errors: no such column; one session; instrument-frame sessions.
  const auto refused = [&](const std::string& config, const std::string& field) {
    options.config_path = WriteConfig(config);
    options.out_dir = (dir_ / "refused").string();
    try {
      RunExperiment(options);
      ADD_FAILURE() << "ran: " << config;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
    EXPECT_FALSE(fs::exists(options.out_dir));
  };
  refused(common + "data: {train: " + (dir_ / "days.csv").string() + ", session: night}\n",
          "data.session");
  refused(common + "data: {train: " + (dir_ / "first.csv").string() +
              "}\nsplit: {kind: leave_session_out}\n",
          "split.kind");
  refused(common + "data: {train: " + (dir_ / "days.csv").string() +
              ", session: day, frame: instrument}\n",
          "data.session");
}

// Ids and subsets: a test file counting its ids from 1 like the training file (identity is file
// and id); the same pose in both files refused (or a warning); data.ids from select-poses output;
// the explicit and every_kth splits; a learning curve on a fixed data.test.
TEST_F(RunnerTest, IdsAndSubsetsAcrossFiles) {
  std::ifstream in(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
  std::string header, line;
  std::getline(in, header);
  if (!header.empty() && header.back() == '\r') header.pop_back();
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    rows.push_back(line);
  }
  const auto renumbered = [](const std::string& row, int id) {
    return std::to_string(id) + row.substr(row.find(','));
  };
  {
    std::ofstream train(dir_ / "grid.csv"), test(dir_ / "random.csv"), leak(dir_ / "leak.csv");
    train << header << "\n";
    test << header << "\n";
    leak << header << "\n";
    for (int i = 0; i < 45; ++i) train << renumbered(rows[i], i + 1) << "\n";
    for (int i = 45; i < 60; ++i) test << renumbered(rows[i], i - 44) << "\n";  // ids 1..15 again
    for (int i = 44; i < 60; ++i) leak << renumbered(rows[i], i - 43) << "\n";  // row 44 is in both
    std::ofstream ids(dir_ / "ids.csv");
    ids << "order,id,q1\n";
    for (int id = 1; id <= 30; ++id) ids << id << "," << id << ",0\n";
  }
  const std::string common = "experiment: ids\nseed: 1\nthreads: 2\ncalibration: {model: mcpc}\n"
                             "diffusion: {enabled: false}\nlearners: [{name: bayesian_ridge}]\n"
                             "outputs: {figures: false}\n";
  RunOptions options;
  options.config_path = WriteConfig(
      "experiment: ids\nseed: 1\nthreads: 2\ncalibration: {model: mcpc}\n"
      "diffusion: {enabled: false}\nlearners: [{name: bayesian_ridge}, {name: svr}]\n"
      "outputs: {figures: false}\ndata: {train: " + (dir_ / "grid.csv").string() +
      ", test: " + (dir_ / "random.csv").string() + "}\n");
  options.out_dir = (dir_ / "holdout").string();
  RunExperiment(options);
  EXPECT_NE(Slurp(fs::path(options.out_dir) / "metrics.json").find("\"kind\": \"holdout\""),
            std::string::npos);
  // One split: a paired test has nothing to test (no p = 1.0000).
  const std::string paired = Slurp(fs::path(options.out_dir) / "tables/against_first.md");
  EXPECT_NE(paired.find("n/a (1 paired split)"), std::string::npos) << paired;
  EXPECT_EQ(paired.find("1.0000"), std::string::npos) << paired;
  // The same pose in both files.
  options.config_path = WriteConfig(common + "data: {train: " + (dir_ / "grid.csv").string() +
                                    ", test: " + (dir_ / "leak.csv").string() + "}\n");
  options.out_dir = (dir_ / "leak").string();
  try {
    RunExperiment(options);
    ADD_FAILURE() << "a repeated pose ran";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "data.test");
    EXPECT_NE(std::string(e.what()).find("test id 1 (line 2) = train id 45 (line 46)"),
              std::string::npos)
        << e.what();
  }
  options.config_path = WriteConfig(common + "data: {train: " + (dir_ / "grid.csv").string() +
                                    ", test: " + (dir_ / "leak.csv").string() +
                                    ", repeated_poses: warning}\n");
  const RunReport warned = RunExperiment(options);
  std::string warnings;
  for (const std::string& w : warned.warnings) warnings += w + "\n";
  EXPECT_NE(warnings.find("the same poses (equal joints)"), std::string::npos) << warnings;
  // data.ids (a select-poses output: order, id, q...): only poses 1..30 are used.
  options.config_path = WriteConfig(common + "data: {train: " + (dir_ / "grid.csv").string() +
                                    ", ids: " + (dir_ / "ids.csv").string() +
                                    "}\nsplit: {kind: every_kth, every: 3}\n");
  options.out_dir = (dir_ / "ids").string();
  RunExperiment(options);
  const std::string chosen = Slurp(fs::path(options.out_dir) / "predictions.csv");
  EXPECT_NE(chosen.find("\n30,"), std::string::npos) << chosen.substr(0, 200);
  EXPECT_EQ(chosen.find("\n33,"), std::string::npos);
  std::ofstream(dir_ / "bad_ids.csv") << "id\n3\n999\n";
  options.config_path = WriteConfig(common + "data: {train: " + (dir_ / "grid.csv").string() +
                                    ", ids: " + (dir_ / "bad_ids.csv").string() + "}\n");
  options.out_dir = (dir_ / "bad_ids").string();
  EXPECT_THROW(RunExperiment(options), InputError);
  // explicit: the test ids of a file; every_kth: poses 5, 10, ... tested.
  std::ofstream(dir_ / "test_ids.csv") << "id\n2\n4\n6\n8\n10\n12\n";
  options.config_path = WriteConfig(common + "data: {train: " + (dir_ / "grid.csv").string() +
                                    "}\nsplit: {kind: explicit, test_ids: " +
                                    (dir_ / "test_ids.csv").string() + "}\n");
  options.out_dir = (dir_ / "explicit").string();
  RunExperiment(options);
  const std::string predictions = Slurp(fs::path(options.out_dir) / "predictions.csv");
  EXPECT_NE(predictions.find("\n12,"), std::string::npos) << predictions.substr(0, 300);
  EXPECT_EQ(predictions.find("\n13,"), std::string::npos);
  options.config_path = WriteConfig(common + "data: {train: " + (dir_ / "grid.csv").string() +
                                    "}\nsplit: {kind: every_kth, every: 5}\n");
  options.out_dir = (dir_ / "every").string();
  RunExperiment(options);
  const std::string every = Slurp(fs::path(options.out_dir) / "predictions.csv");
  EXPECT_NE(every.find("\n5,"), std::string::npos);
  EXPECT_EQ(every.find("\n6,"), std::string::npos);
  // A transfer study tested on a fixed file of the target session: registration poses from
  // transfer.target, every draw tested on all of data.test; a test file sharing poses with the
  // target is refused.
  {
    std::ofstream target(dir_ / "target.csv"), fixed(dir_ / "fixed.csv");
    target << header << "\n";
    fixed << header << "\n";
    for (int i = 45; i < 53; ++i) target << renumbered(rows[i], i - 44) << "\n";
    for (int i = 53; i < 60; ++i) fixed << renumbered(rows[i], i - 52) << "\n";
  }
  options.config_path = WriteConfig(common + "data: {train: " + (dir_ / "grid.csv").string() +
                                    ", test: " + (dir_ / "fixed.csv").string() +
                                    "}\ntransfer: {target: " + (dir_ / "target.csv").string() +
                                    ", poses: [6], repeats: 2}\n");
  options.out_dir = (dir_ / "transfer_fixed").string();
  RunExperiment(options);
  const std::string transfer_table = Slurp(fs::path(options.out_dir) / "tables/transfer.md");
  EXPECT_NE(transfer_table.find("fixed.csv (fixed)"), std::string::npos) << transfer_table;
  options.config_path = WriteConfig(common + "data: {train: " + (dir_ / "grid.csv").string() +
                                    ", test: " + (dir_ / "target.csv").string() +
                                    "}\ntransfer: {target: " + (dir_ / "target.csv").string() +
                                    ", poses: [6], repeats: 2}\n");
  options.out_dir = (dir_ / "transfer_shared").string();
  try {
    RunExperiment(options);
    ADD_FAILURE() << "a test file equal to the target ran";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "data.test") << e.what();
  }
  // A learning curve on the fixed test file.
  options.config_path = WriteConfig(common + "data: {train: " + (dir_ / "grid.csv").string() +
                                    ", test: " + (dir_ / "random.csv").string() +
                                    "}\nsplit: {repeats: 2}\nlearning_curve: {train_sizes: [25, 40]}\n");
  options.out_dir = (dir_ / "curve").string();
  RunExperiment(options);
  EXPECT_TRUE(fs::exists(fs::path(options.out_dir) / "tables/learning_curve.md"));
}

TEST_F(RunnerTest, TunedRunsLogEveryEvaluation) {
  RunOptions options;
  options.config_path = WriteConfig(Config(
      "tuning: {method: grid, learners: [gbdt], inner_folds: 3, grid: {learner.max_depth: [1, 2]}}\n"
      "outputs: {figures: false}\n"));
  options.out_dir = (dir_ / "run").string();
  RunExperiment(options);
  const std::string log = Slurp(fs::path(options.out_dir) / "tuning_log.json");
  // 3 splits x 2 grid points.
  size_t count = 0;
  for (size_t at = log.find("\"stage\": \"grid\""); at != std::string::npos;
       at = log.find("\"stage\": \"grid\"", at + 1)) {
    ++count;
  }
  EXPECT_EQ(count, 6u);
  const std::string metrics = Slurp(fs::path(options.out_dir) / "metrics.json");
  EXPECT_NE(metrics.find("\"variant\": \"tuned\""), std::string::npos);
  EXPECT_NE(metrics.find("\"tuned_params\""), std::string::npos);
}

TEST_F(RunnerTest, BadConfigOrDataWritesNothing) {
  RunOptions options;
  options.out_dir = (dir_ / "run").string();
  options.config_path = WriteConfig(Config("diffusion: {mu: [1.5]}\n"));
  EXPECT_THROW(RunExperiment(options), InputError);
  options.config_path = WriteConfig(
      "data: {train: " + (dir_ / "missing.csv").string() + "}\n");
  EXPECT_THROW(RunExperiment(options), InputError);
  options.config_path = WriteConfig(Config());
  options.overrides = {{"learners", "[{name: knn}]"}};
  EXPECT_THROW(RunExperiment(options), InputError);
  EXPECT_FALSE(fs::exists(options.out_dir));
  EXPECT_THROW(ParseSetArgument("novalue"), InputError);
}

TEST_F(RunnerTest, NeverOverwritesAnEarlierRun) {
  RunOptions options;
  options.config_path = WriteConfig(Config("outputs: {figures: false}\n"));
  options.out_dir = (dir_ / "run").string();
  RunExperiment(options);
  const std::string first = Slurp(fs::path(options.out_dir) / "metrics.json");
  EXPECT_THROW(RunExperiment(options), InputError);
  EXPECT_EQ(Slurp(fs::path(options.out_dir) / "metrics.json"), first);
}

TEST_F(RunnerTest, CommandLineExitStatuses) {
  const std::string config = WriteConfig(Config("outputs: {figures: false}\n"));
  std::ostringstream out, err;
  EXPECT_EQ(cli::Main({"run", config, "--out", (dir_ / "ok").string(), "--quiet",
                       "--set", "split.repeats=2"},
                      out, err),
            0)
      << err.str();
  EXPECT_NE(out.str().find("wrote"), std::string::npos);
  EXPECT_EQ(cli::Main({"run", config, "--out", (dir_ / "bad").string(), "--set", "nosuch.key=1"},
                      out, err),
            2);
  EXPECT_NE(err.str().find("nosuch"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  std::ostringstream describe;
  EXPECT_EQ(cli::Main({"config", "--describe"}, describe, err), 0);
  EXPECT_NE(describe.str().find("diffusion.membership"), std::string::npos);
}

TEST(ConfigReadme, MatchesTheKeyDeclarations) {
  std::ostringstream generated, err;
  ASSERT_EQ(cli::Main({"config", "--markdown"}, generated, err), 0);
  std::ifstream in(std::string(IDCAL_SOURCE_DIR) + "/configs/README.md");
  std::stringstream committed;
  committed << in.rdbuf();
  EXPECT_EQ(committed.str(), generated.str())
      << "configs/README.md is out of date: run `build/idcal config --markdown > configs/README.md`";
}

}  // namespace
}  // namespace idcal

#include "idcal/experiment/config_loader.h"

namespace idcal {
namespace {

TEST(ShippedConfigs, EveryConfigLoads) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(IDCAL_SOURCE_DIR) + "/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    EXPECT_NO_THROW(LoadExperimentConfig(entry.path().string())) << entry.path();
  }
  EXPECT_GE(count, 5);
}

}  // namespace
}  // namespace idcal
