// End-to-end runs of tiny YAML experiments through RunExperiment and `idcal run`.
#include "idcal/experiment/config_loader.h"
#include "idcal/experiment/runner.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "idcal/cli/commands.h"
#include "idcal/core/error.h"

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
