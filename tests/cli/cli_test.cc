// End-to-end tests of the idcal command line, in-process through cli::Main and through the built
// binary (exit status).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idcal/cli/commands.h"
#include "idcal/core/fields.h"
#include "idcal/experiment/experiment_config.h"
#include "test_support.h"

namespace idcal {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv";

class CliTest : public testing_util::CliTestBase {};

// calibrate's --help offers the models it fits (not none, not a list), and refuses the others.
TEST_F(CliTest, CalibrateModelFlagSaysWhatItTakes) {
  ASSERT_EQ(Run({"calibrate", "--help"}), 0);
  const std::string help = out_.str();
  const size_t at = help.find("  --model NAME");
  ASSERT_NE(at, std::string::npos) << help;
  const std::string line = help.substr(at, help.find('\n', at) - at);
  EXPECT_NE(line.find("dh, mdh, poe, cpc, mcpc"), std::string::npos) << line;
  EXPECT_EQ(line.find("none"), std::string::npos) << line;
  EXPECT_EQ(line.find("a list"), std::string::npos) << line;
  const fs::path out = dir_ / "x";
  EXPECT_EQ(Run({"calibrate", "--train", kData, "--model", "none", "--out", out.string()}), 2);
  EXPECT_EQ(Run({"calibrate", "--train", kData, "--model", "dh", "--set", "calibration.model=[dh, mdh]",
                 "--out", out.string()}),
            2);
  EXPECT_NE(err_.str().find("calibrate fits one model"), std::string::npos) << err_.str();
}

TEST_F(CliTest, CalibrateWritesTheThreeFiles) {
  const fs::path out = dir_ / "run";
  // Train on the file, test on the same file: refused as a leak (the same poses in both), unless
  // allowed; then both blocks get filled and the warning is printed.
  EXPECT_EQ(Run({"calibrate", "--train", kData, "--test", kData, "--model", "mdh", "--out",
                 out.string()}),
            2);
  EXPECT_NE(err_.str().find("the same poses (equal joints)"), std::string::npos) << err_.str();
  ASSERT_EQ(Run({"calibrate", "--train", kData, "--test", kData, "--model", "mdh", "--out",
                 out.string(), "--set", "data.repeated_poses=warning"}),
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

// The subcommands src/cli/main_dispatch.cc dispatches ("compare" only redirects to `run`, so it
// is not listed).
const std::vector<std::string>& DispatchedCommands() {
  static const std::vector<std::string> commands = {"calibrate", "run",         "config", "fit",
                                                    "predict",   "compensate",  "evaluate", "export",
                                                    "import",
                                                    "robot",     "select-poses", "next-poses", "report"};
  return commands;
}

// The flags of `idcal calibrate` that set a config key, as src/cli/calibrate_command.cc declares
// them (CalibrateKeyFlags): flag, key, placeholder, required, list-valued.
struct KeyFlagSpec {
  std::string flag, key, placeholder;
  bool required, list;
};
const std::vector<KeyFlagSpec>& CalibrateKeyFlagSpecs() {
  static const std::vector<KeyFlagSpec> flags = {
      {"train", "data.train", "FILE", true, false},
      {"test", "data.test", "FILE", false, false},
      {"dialect", "data.dialect", "FILE", false, false},
      {"frame", "data.frame", "base|instrument", false, false},
      {"model", "calibration.model", "NAME", true, false},
      {"robot", "calibration.robot", "NAME|FILE", false, false},
      {"base-link", "calibration.base_link", "LINK", false, false},
      {"tip-link", "calibration.tip_link", "LINK", false, false},
      {"tool-point", "calibration.tool_point", "X,Y,Z", false, true},
      {"orientation", "calibration.orientation", "true|false", false, false},
      {"weighting", "calibration.weighting", "none|std", false, false},
      {"loss", "calibration.loss", "KIND[:SCALE]", false, false},
      {"solver", "calibration.solver", "NAME", false, false},
      {"max-iterations", "calibration.max_iterations", "N", false, false},
      {"fix", "calibration.fix", "NAMES", false, true},
      {"reject-outliers", "calibration.reject_outliers", "K", false, false},
      {"pose-check", "calibration.pose_check", "error|warning", false, false},
  };
  return flags;
}

// One entry of a FlagSet help (src/cli/flags.cc): "  --name PLACEHOLDER" padded to column 28,
// then the help; a left part of 28 characters or more puts the help on the next line, indented
// by 28.
struct HelpEntry {
  std::string name, placeholder, help;
  bool aligned = true;  // the help starts at column 28
};

std::vector<HelpEntry> ParseFlagHelp(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::vector<HelpEntry> out;
  size_t i = 0;
  while (i < lines.size() && lines[i] != "flags:") ++i;
  for (++i; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (line.rfind("  --", 0) != 0) {
      ADD_FAILURE() << "not a flag line: '" << line << "'";
      continue;
    }
    HelpEntry entry;
    const size_t gap = line.find("  ", 4);
    const std::string left = line.substr(4, gap == std::string::npos ? std::string::npos : gap - 4);
    const size_t space = left.find(' ');
    entry.name = left.substr(0, space);
    entry.placeholder = space == std::string::npos ? "" : left.substr(space + 1);
    if (gap == std::string::npos) {
      // Wrapped: the help is the next line, indented by 28.
      if (i + 1 < lines.size()) {
        const std::string& next = lines[++i];
        entry.aligned = next.size() > 28 && next.find_first_not_of(' ') == 28;
        entry.help = next.substr(std::min<size_t>(28, next.size()));
      }
    } else {
      const size_t start = line.find_first_not_of(' ', gap);
      entry.aligned = start == 28;
      entry.help = start == std::string::npos ? "" : line.substr(start);
    }
    out.push_back(entry);
  }
  return out;
}

TEST_F(CliTest, HelpListsEveryCommand) {
  ASSERT_EQ(Run({"--help"}), 0);
  const std::string help = out_.str();
  // The "commands:" block: "  name   description" per line up to the blank line.
  std::vector<std::string> listed;
  std::stringstream in(help);
  std::string line;
  while (std::getline(in, line) && line != "commands:") {
  }
  while (std::getline(in, line) && !line.empty()) {
    ASSERT_EQ(line.rfind("  ", 0), 0u) << line;
    const size_t end = line.find(' ', 2);
    ASSERT_NE(end, std::string::npos) << "no description: " << line;
    const size_t description = line.find_first_not_of(' ', end);
    EXPECT_NE(description, std::string::npos) << "no description: " << line;
    listed.push_back(line.substr(2, end - 2));
  }
  EXPECT_EQ(listed, DispatchedCommands()) << help;
  // Every listed command is dispatched (its own --help, exit 0), none is unknown.
  for (const std::string& command : listed) {
    EXPECT_EQ(Run({command, "--help"}), 0) << command << ": " << err_.str();
    EXPECT_EQ(err_.str().find("unknown command"), std::string::npos) << command;
    EXPECT_FALSE(out_.str().empty()) << command;
  }
  EXPECT_EQ(Run({"help"}), 0);
  EXPECT_EQ(out_.str(), help);
  EXPECT_EQ(Run({"--version"}), 0);
  EXPECT_EQ(out_.str().rfind("idcal ", 0), 0u) << out_.str();
}

TEST_F(CliTest, HelpDescribesEveryFlag) {
  ASSERT_EQ(Run({"calibrate", "--help"}), 0);
  const std::string help = out_.str();
  EXPECT_EQ(help.rfind("usage: idcal calibrate --train FILE --model NAME --out DIR [flags]\n", 0),
            0u)
      << help;
  const std::vector<HelpEntry> entries = ParseFlagHelp(help);
  // Every flag in declaration order: the key flags, then --set, --out, --force, --help.
  std::vector<std::string> expected_names;
  for (const KeyFlagSpec& f : CalibrateKeyFlagSpecs()) expected_names.push_back(f.flag);
  for (const char* name : {"set", "out", "force", "help"}) expected_names.push_back(name);
  std::vector<std::string> names;
  for (const HelpEntry& e : entries) names.push_back(e.name);
  ASSERT_EQ(names, expected_names) << help;
  for (const HelpEntry& e : entries) EXPECT_TRUE(e.aligned) << "--" << e.name << " help column";
  // The declarations of the keys: each key flag shows its key's description, key and default.
  ExperimentConfig defaults;
  const std::vector<DescribedField> fields = DescribeFields(FieldsOf(&defaults));
  const auto default_of = [](const std::string& help_text) -> std::string {
    const std::string tag = " [default: ";
    const size_t at = help_text.rfind(tag);
    if (at == std::string::npos || help_text.back() != ']') return "";
    return help_text.substr(at + tag.size(), help_text.size() - at - tag.size() - 1);
  };
  for (size_t i = 0; i < CalibrateKeyFlagSpecs().size(); ++i) {
    const KeyFlagSpec& flag = CalibrateKeyFlagSpecs()[i];
    const HelpEntry& e = entries[i];
    SCOPED_TRACE("--" + flag.flag + ": " + e.help);
    const DescribedField* field = nullptr;
    for (const DescribedField& f : fields) {
      if (f.path == flag.key) field = &f;
    }
    ASSERT_NE(field, nullptr) << flag.key << " is not a config key";
    EXPECT_EQ(e.placeholder, flag.placeholder);
    if (flag.flag == "model") {
      // calibrate fits one model: its own help (CalibrateModelFlagSaysWhatItTakes).
      EXPECT_NE(e.help.find("(key calibration.model)"), std::string::npos);
      continue;
    }
    EXPECT_EQ(e.help.rfind(field->spec.description + " (key " + flag.key + ")", 0), 0u);
    const std::string allowed = AllowedText(field->spec);
    if (!allowed.empty()) {
      EXPECT_NE(e.help.find("(key " + flag.key + "): " + allowed), std::string::npos) << allowed;
    }
    const bool required = e.help.find(" (required)") != std::string::npos;
    EXPECT_EQ(required, flag.required);
    // No default shown for a required flag, a null key or an empty list (flags.cc, FlagFor).
    std::string expected_default = field->default_text;
    if (flag.required || expected_default == "null" || (flag.list && expected_default == "[]")) {
      expected_default = "";
    }
    EXPECT_EQ(default_of(e.help), expected_default);
  }
  // Defaults worth pinning down on their own (README, configs/README.md).
  std::map<std::string, std::string> shown;
  for (const HelpEntry& e : entries) shown[e.name] = default_of(e.help);
  EXPECT_EQ(shown["frame"], "base");
  EXPECT_EQ(shown["robot"], "ur10");
  EXPECT_EQ(shown["loss"], "none");
  EXPECT_EQ(shown["solver"], "dense_qr");
  EXPECT_EQ(shown["max-iterations"], "200");
  EXPECT_EQ(shown["pose-check"], "error");
  EXPECT_EQ(shown["train"], "");
  EXPECT_EQ(shown["fix"], "");
  // The flags that are not keys.
  const auto find = [&](const std::string& name) -> const HelpEntry& {
    for (const HelpEntry& e : entries) {
      if (e.name == name) return e;
    }
    return entries.front();
  };
  EXPECT_EQ(find("set").placeholder, "KEY=VALUE");
  EXPECT_EQ(find("out").placeholder, "DIR");
  EXPECT_NE(find("out").help.find("(required)"), std::string::npos);
  EXPECT_EQ(find("force").placeholder, "");
  EXPECT_EQ(find("help").help, "show this help");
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

// The fit of a run on every training row is reported as `idcal calibrate` reports its fit on the
// same poses: calibrations/<model>.json is calibrate's metrics.json (GeometricFit::ToJson of the
// same fit), timings aside.
TEST_F(CliTest, ARunsCalibrationSummaryIsCalibratesMetrics) {
  const fs::path config = dir_ / "calibration.yaml";
  std::ofstream(config) << "data: {train: " << kData << "}\nsplit: {train_size: 42, repeats: 2}\n"
                        << "calibration: {model: [dh, mcpc]}\nlearners: []\n"
                        << "outputs: {figures: false}\n";
  ASSERT_EQ(Run({"run", config.string(), "--out", (dir_ / "run").string(), "--quiet"}), 0)
      << err_.str();
  const auto without_times = [](const std::string& text) {
    std::istringstream in(text);
    std::string line, out;
    while (std::getline(in, line)) {
      if (line.find("seconds\"") == std::string::npos) out += line + "\n";
    }
    return out;
  };
  for (const char* model : {"dh", "mcpc"}) {
    const fs::path alone = dir_ / (std::string("alone_") + model);
    ASSERT_EQ(Run({"calibrate", "--train", kData, "--model", model, "--out", alone.string()}), 0)
        << err_.str();
    const std::string summary = Slurp(dir_ / "run" / "calibrations" / (std::string(model) + ".json"));
    EXPECT_NE(summary.find("\"identifiability\""), std::string::npos) << summary;
    EXPECT_EQ(without_times(summary), without_times(Slurp(alone / "metrics.json"))) << model;
  }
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
