// End-to-end tests of the idcal command line, in-process through cli::Main and through the built
// binary (exit status).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idcal/cli/commands.h"
#include "test_support.h"

namespace idcal {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv";

class CliTest : public testing_util::CliTestBase {};

TEST_F(CliTest, CalibrateWritesTheThreeFiles) {
  const fs::path out = dir_ / "run";
  // Train on the file, test on the same file: both blocks get filled.
  ASSERT_EQ(Run({"calibrate", "--train", kData, "--test", kData, "--model", "mdh", "--out",
                 out.string()}),
            0)
      << err_.str();
  for (const char* name : {"calibration.yaml", "residuals.csv", "metrics.json"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
  }
  const std::string metrics = Slurp(out / "metrics.json");
  for (const char* key : {"\"model\": \"mdh\"", "\"train\"", "\"test\"", "\"nominal_train\"",
                          "\"nominal_test\"", "\"rank\": 27", "\"condition_number\"", "\"o1\"",
                          "\"fixed\"", "\"usable\": true", "\"iterations\"", "\"seconds\""}) {
    EXPECT_NE(metrics.find(key), std::string::npos) << key << "\n" << metrics;
  }
  const std::string yaml = Slurp(out / "calibration.yaml");
  EXPECT_NE(yaml.find("format: idcal-calibration"), std::string::npos);
  EXPECT_NE(yaml.find("{name: a2, unit: \"mm\", nominal: -612,"), std::string::npos) << yaml;
  const std::string residuals = Slurp(out / "residuals.csv");
  EXPECT_EQ(std::count(residuals.begin(), residuals.end(), '\n'), 1 + 60 + 60);
  EXPECT_NE(residuals.find("\n1,train,"), std::string::npos);
  EXPECT_NE(residuals.find("\n1,test,"), std::string::npos);
  EXPECT_NE(out_.str().find("rank 27"), std::string::npos) << out_.str();
}

TEST_F(CliTest, RefusesANonEmptyOutputDirectoryUnlessForced) {
  const fs::path out = dir_ / "run";
  fs::create_directories(out);
  std::ofstream(out / "keep.txt") << "earlier results";
  const std::vector<std::string> args = {"calibrate", "--train", kData, "--model", "dh",
                                         "--out", out.string()};
  EXPECT_EQ(Run(args), 2);
  EXPECT_NE(err_.str().find("--force"), std::string::npos) << err_.str();
  EXPECT_EQ(Slurp(out / "keep.txt"), "earlier results");
  std::vector<std::string> forced = args;
  forced.push_back("--force");
  EXPECT_EQ(Run(forced), 0) << err_.str();
  EXPECT_FALSE(fs::exists(out / "keep.txt"));
  EXPECT_TRUE(fs::exists(out / "metrics.json"));
}

TEST_F(CliTest, BadDataNamesFileLineAndColumnAndWritesNothing) {
  const fs::path out = dir_ / "run";
  const std::string bad = std::string(IDCAL_SOURCE_DIR) + "/tests/data_files/degrees.csv";
  EXPECT_EQ(Run({"calibrate", "--train", bad, "--model", "dh", "--out", out.string()}), 2);
  EXPECT_NE(err_.str().find("degrees.csv:3"), std::string::npos) << err_.str();
  EXPECT_NE(err_.str().find("q2"), std::string::npos) << err_.str();
  EXPECT_FALSE(fs::exists(out));
  const std::string missing = std::string(IDCAL_SOURCE_DIR) + "/tests/data_files/missing_meas_z.csv";
  EXPECT_EQ(Run({"calibrate", "--train", missing, "--model", "dh", "--out", out.string()}), 2);
  EXPECT_NE(err_.str().find("meas_z"), std::string::npos) << err_.str();
  EXPECT_EQ(Run({"calibrate", "--train", "/nonexistent.csv", "--model", "dh", "--out",
                 out.string()}),
            2);
  EXPECT_FALSE(fs::exists(out));
}

// The absurd value: one coordinate of 1e308 mm (finite, so the CSV reader takes it) is an
// input error at its line and column, and nothing is written; shifted poses are reported.
TEST_F(CliTest, AbsurdCoordinatesExitTwoAndGrossErrorsAreReported) {
  std::ifstream in(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  // meas_x is the 8th column (id, q1..q6, meas_x).
  const auto with_meas_x = [&](int row, const std::string& value) {
    std::vector<std::string> copy = lines;
    std::string& line = copy[row];
    size_t start = 0;
    for (int c = 0; c < 7; ++c) start = line.find(',', start) + 1;
    const size_t end = line.find(',', start);
    line.replace(start, end - start, value);
    std::string text;
    for (const std::string& l : copy) text += l + "\n";
    return text;
  };
  const fs::path out = dir_ / "run";
  const std::string absurd = Write("absurd.csv", with_meas_x(5, "1e308"));
  EXPECT_EQ(Run({"calibrate", "--train", absurd, "--model", "mcpc", "--out", out.string()}), 2);
  EXPECT_NE(err_.str().find("absurd.csv:6: field 'meas_x'"), std::string::npos) << err_.str();
  EXPECT_FALSE(fs::exists(out));
  // One pose moved by about 70 mm in x: calibrated (within max_pose_error) and listed as an
  // outlier in metrics.json.
  const std::string shifted = Write("shifted.csv", with_meas_x(9, "-600"));
  EXPECT_EQ(Run({"calibrate", "--train", shifted, "--model", "mcpc", "--set",
                 "calibration.pose_check=warning", "--out", out.string()}),
            0)
      << err_.str();
  const std::string metrics = Slurp(out / "metrics.json");
  const size_t at = metrics.find("\"outliers\"");
  ASSERT_NE(at, std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"id\": 13", at), std::string::npos) << metrics.substr(at, 200);
}

TEST_F(CliTest, BadFlagsAreUsageErrors) {
  const std::string out = (dir_ / "run").string();
  EXPECT_EQ(Run({"calibrate", "--train", kData, "--model", "screw", "--out", out}), 2);
  EXPECT_NE(err_.str().find("mcpc"), std::string::npos) << err_.str();
  EXPECT_EQ(Run({"calibrate", "--train", kData, "--model", "dh"}), 2);
  EXPECT_NE(err_.str().find("--out"), std::string::npos) << err_.str();
  EXPECT_EQ(Run({"calibrate", "--train", kData, "--model", "dh", "--out", out, "--loss", "l3"}), 2);
  EXPECT_EQ(Run({"calibrate", "--bogus"}), 2);
  EXPECT_EQ(Run({"frobnicate"}), 2);
  EXPECT_EQ(Run({}), 2);
  EXPECT_EQ(Run({"calibrate", "--train", kData, "--model", "none", "--out", out}), 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, HelpDescribesEveryFlag) {
  EXPECT_EQ(Run({"--help"}), 0);
  EXPECT_NE(out_.str().find("calibrate"), std::string::npos);
  EXPECT_NE(out_.str().find("run"), std::string::npos);
  EXPECT_EQ(Run({"calibrate", "--help"}), 0);
  for (const char* flag : {"--train", "--test", "--model", "--robot", "--loss", "--solver",
                           "--max-iterations", "--fix", "--set", "--out", "--force"}) {
    EXPECT_NE(out_.str().find(flag), std::string::npos) << flag;
  }
  EXPECT_EQ(Run({"--version"}), 0);
  EXPECT_NE(out_.str().find("idcal "), std::string::npos);
}

TEST_F(CliTest, CompareIsACalibrationOnlyConfig) {
  EXPECT_EQ(Run({"compare", "--data", kData}), 2);
  EXPECT_NE(err_.str().find("configs/ur10_calibration.yaml"), std::string::npos) << err_.str();
  const fs::path config = dir_ / "calibration.yaml";
  std::ofstream(config) << "data: {train: " << kData << "}\nsplit: {train_size: 42, repeats: 3}\n"
                        << "seed: 5\ncalibration: {model: [dh, mcpc]}\nlearners: []\n"
                        << "outputs: {figures: false}\n";
  const fs::path a = dir_ / "a", b = dir_ / "b";
  ASSERT_EQ(Run({"run", config.string(), "--out", a.string(), "--quiet"}), 0) << err_.str();
  ASSERT_EQ(Run({"run", config.string(), "--out", b.string(), "--quiet"}), 0) << err_.str();
  EXPECT_EQ(Slurp(a / "per_split.csv"), Slurp(b / "per_split.csv"));
  const std::string table = Slurp(a / "tables" / "calibration.md");
  EXPECT_NE(table.find("| dh    |     33 |   25 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| mcpc  |     45 |   27 |"), std::string::npos) << table;
  const std::string splits = Slurp(a / "per_split.csv");
  EXPECT_EQ(std::count(splits.begin(), splits.end(), '\n'), 1 + 2 * 3);
  for (const char* f : {"metrics.json", "provenance.json", "tables/calibration.csv"}) {
    EXPECT_TRUE(fs::exists(a / f)) << f;
  }
  EXPECT_FALSE(fs::exists(a / "predictions.csv"));
}

TEST_F(CliTest, CalibrateFlagsAreConfigKeys) {
  // --set reaches every calibration key; a flag and its key are one declaration.
  ASSERT_EQ(Run({"calibrate", "--train", kData, "--model", "mcpc", "--max-iterations", "3",
                 "--set", "calibration.rank_tolerance=0.01", "--out", (dir_ / "k").string()}),
            0)
      << err_.str();
  const std::string yaml = Slurp(dir_ / "k" / "calibration.yaml");
  EXPECT_NE(yaml.find("iterations: 3"), std::string::npos) << yaml.substr(0, 600);
  EXPECT_EQ(Run({"calibrate", "--train", kData, "--model", "mcpc", "--max-iterations", "0",
                 "--out", (dir_ / "bad").string()}),
            2);
  EXPECT_NE(err_.str().find("--max-iterations"), std::string::npos) << err_.str();
  EXPECT_NE(err_.str().find("[1, 100000]"), std::string::npos) << err_.str();
  EXPECT_EQ(Run({"calibrate", "--train", kData, "--model", "mcpc", "--set",
                 "calibration.rank_tolerance=2", "--out", (dir_ / "bad").string()}),
            2);
  EXPECT_NE(err_.str().find("--set calibration.rank_tolerance"), std::string::npos) << err_.str();
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  Run({"calibrate", "--help"});
  EXPECT_NE(out_.str().find("key calibration.max_iterations"), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("[default: 200]"), std::string::npos) << out_.str();
}

TEST_F(CliTest, BinaryExitStatuses) {
  const std::string binary = IDCAL_BINARY;
  const std::string quiet = " >/dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system((binary + " --help" + quiet).c_str())), 0);
  EXPECT_EQ(WEXITSTATUS(std::system((binary + " calibrate --train /nonexistent.csv --model dh --out " +
                                     (dir_ / "x").string() + quiet)
                                        .c_str())),
            2);
  EXPECT_EQ(WEXITSTATUS(std::system((binary + " calibrate --train " + kData +
                                     " --model poe --out " + (dir_ / "ok").string() + quiet)
                                        .c_str())),
            0);
}

}  // namespace
}  // namespace idcal
