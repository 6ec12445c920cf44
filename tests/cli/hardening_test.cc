// The hardening audit's defects (issue 14), each as a regression test of the command line: hostile
// configs, output paths, joint inputs, tampered bundles and valid input that must stay accepted.
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idcal/cli/commands.h"
#include "test_support.h"

namespace idcal {
namespace {

namespace fs = std::filesystem;
using testing_util::kUr10Data;

class Hardening : public testing_util::CliTestBase {
 protected:
  // One small bundle for the whole suite (fitting is the slow part).
  static void SetUpTestSuite() {
    suite_dir_ = fs::temp_directory_path() / ("idcal_hardening_" + std::to_string(::getpid()));
    fs::remove_all(suite_dir_);
    fs::create_directories(suite_dir_);
    std::ofstream(suite_dir_ / "config.yaml") << SmallConfig(kUr10Data);
    std::ostringstream out, err;
    ASSERT_EQ(cli::Main({"fit", (suite_dir_ / "config.yaml").string(), "--out",
                         (suite_dir_ / "bundle").string()},
                        out, err),
              0)
        << err.str();
  }
  static void TearDownTestSuite() { fs::remove_all(suite_dir_); }

  static std::string SmallConfig(const std::string& data) {
    return "experiment: small\ndata: {train: " + data +
           "}\ncalibration: {model: mdh}\ndiffusion: {samples: 20}\n"
           "learners: [{name: gbdt, n_estimators: 20}]\n";
  }
  static std::string Bundle() { return (suite_dir_ / "bundle").string(); }

  // The first `rows` poses of the shipped data with columns q1..q6 and an id, transformed.
  std::string JointsFile(const std::string& name, int rows,
                         const std::function<std::string(int, const std::string&)>& id,
                         double scale = 1.0, double offset = 0.0) {
    std::ifstream in(kUr10Data);
    std::string line;
    std::getline(in, line);
    std::string text = "id,q1,q2,q3,q4,q5,q6\n";
    for (int r = 0; r < rows && std::getline(in, line); ++r) {
      std::stringstream cells(line);
      std::string cell, original_id;
      std::getline(cells, original_id, ',');
      text += id(r, original_id);
      for (int j = 0; j < 6 && std::getline(cells, cell, ','); ++j) {
        char b[40];
        std::snprintf(b, sizeof(b), ",%.17g", std::stod(cell) * scale + offset);
        text += b;
      }
      text += "\n";
    }
    return Write(name, text);
  }
  std::string Joints(const std::string& name, double scale = 1.0, double offset = 0.0) {
    return JointsFile(name, 5, [](int, const std::string& id) { return id; }, scale, offset);
  }

  // Runs `args`, expects exit 2 and an error holding every fragment.
  void ExpectBadInput(const std::vector<std::string>& args,
                      const std::vector<std::string>& fragments) {
    EXPECT_EQ(Run(args), 2) << err_.str();
    for (const std::string& f : fragments) {
      EXPECT_NE(err_.str().find(f), std::string::npos) << "want '" << f << "' in " << err_.str();
    }
  }

  std::set<std::string> Entries(const fs::path& dir) const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
  }

  static fs::path suite_dir_;
};

fs::path Hardening::suite_dir_;

TEST_F(Hardening, AliasExpansionAndLongAxesAreRefusedNamingTheKey) {
  std::string laughs = "experiment: bl\na0: &a0 [5, 5, 5, 5, 5, 5, 5, 5, 5, 5]\n";
  for (int i = 1; i <= 8; ++i) {
    laughs += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) laughs += (k ? ", *a" : "*a") + std::to_string(i - 1);
    laughs += "]\n";
  }
  laughs += "ablation: {diffusion.samples: *a8}\n";
  ExpectBadInput({"config", "--check", Write("laughs.yaml", laughs)},
                 {"laughs.yaml:", "alias expansion", "field 'a"});
  std::string axis = "experiment: big\nablation:\n  diffusion.samples: [";
  for (int i = 0; i < 200000; ++i) axis += (i ? "," : "") + std::to_string(5 + i % 60);
  axis += "]\n";
  ExpectBadInput({"config", "--check", Write("axis.yaml", axis)},
                 {"axis.yaml:3: field 'ablation.diffusion.samples'",
                  "200000 entries (limit 20000)"});
  ExpectBadInput({"run", Write("axis2.yaml", axis), "--out", (dir_ / "r").string()},
                 {"ablation.diffusion.samples"});
  // Below the list limit, the cell limit.
  std::string cells = "experiment: cells\nablation:\n  diffusion.samples: [";
  for (int i = 0; i < 15000; ++i) cells += (i ? "," : "") + std::to_string(5 + i % 60);
  ExpectBadInput({"config", "--check", Write("cells.yaml", cells + "]\n")},
                 {"cells.yaml:3: field 'ablation.diffusion.samples'", "more than 10000 cells"});
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

TEST_F(Hardening, ExperimentNamesCannotLeaveTheResultsDirectory) {
  const std::string config = Write("c.yaml", SmallConfig(kUr10Data));
  for (const std::string name : {"..", ".", ".hidden"}) {
    ExpectBadInput({"config", "--check", config, "--set", "experiment=" + name},
                   {"'--set experiment'", "may not be '.' or '..' or start with '.'"});
    ExpectBadInput({"run", config, "--set", "experiment=" + name}, {"'--set experiment'"});
  }
}

TEST_F(Hardening, FitOnDataItCannotUseIsBadInputNamingTheFile) {
  std::ifstream in(kUr10Data);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  const std::string one = Write("one.csv", header + "\n" + first + "\n");
  ExpectBadInput({"fit", Write("one.yaml", SmallConfig(one)), "--out", (dir_ / "b").string()},
                 {"one.yaml:", "field 'diffusion.enabled'", "1 pose(s)"});
  // Five joint columns for a six-joint robot.
  std::string five = "id,q1,q2,q3,q4,q5,meas_x,meas_y,meas_z\n";
  for (int i = 1; i <= 10; ++i) {
    five += std::to_string(i) + ",0.1,-1.2,1.1,-1.4,0." + std::to_string(i) + ",-600,200,900\n";
  }
  ExpectBadInput({"fit", Write("five.yaml", SmallConfig(Write("five.csv", five))), "--out",
                  (dir_ / "b").string()},
                 {"five.csv:1: field 'q5'", "data have 5 joints, robot 'ur10' has 6"});
  EXPECT_FALSE(fs::exists(dir_ / "b"));
}

TEST_F(Hardening, OutputPathsUnderAFileOrWithoutADirectoryAreBadInput) {
  const std::string file = Write("afile", "x");
  const std::string joints = Joints("j.csv");
  ExpectBadInput({"calibrate", "--train", kUr10Data, "--model", "dh", "--out", file + "/x"},
                 {"'" + file + "' is not a directory"});
  ExpectBadInput({"predict", "--model", Bundle(), "--joints", joints, "--out", file + "/x.csv"},
                 {"'" + file + "' is not a directory"});
  ExpectBadInput({"export", "--model", Bundle(), "--format", "urdf", "--geometric-only", "--out",
                  file + "/x.urdf"},
                 {"'" + file + "' is not a directory"});
  ExpectBadInput({"predict", "--model", Bundle(), "--joints", joints, "--out",
                  (dir_ / "no" / "x.csv").string()},
                 {"directory '" + (dir_ / "no").string() + "' does not exist"});
  ExpectBadInput({"export", "--model", Bundle(), "--format", "urdf", "--geometric-only", "--out",
                  (dir_ / "no" / "x.urdf").string()},
                 {"does not exist"});
  // predict --force onto a directory: refused, no DIR.part left.
  fs::create_directories(dir_ / "pdir");
  ExpectBadInput({"predict", "--model", Bundle(), "--joints", joints, "--out",
                  (dir_ / "pdir").string(), "--force"},
                 {"is a directory"});
  // A deep new --out of a calibration that fails: no new directories are left.
  ExpectBadInput({"calibrate", "--train", kUr10Data, "--model", "dh", "--set",
                  "calibration.max_pose_error=0.01", "--out", (dir_ / "n1" / "n2" / "out").string()},
                 {"max_pose_error"});
  EXPECT_EQ(Entries(dir_), (std::set<std::string>{"afile", "j.csv", "pdir"}));
}

TEST_F(Hardening, JointInputsFollowTheTrainingLoadersRules) {
  const std::string out = (dir_ / "p.csv").string();
  const auto predict = [&](const std::string& joints) {
    return std::vector<std::string>{"predict", "--model", Bundle(), "--joints", joints, "--out",
                                    out, "--force"};
  };
  ExpectBadInput(predict(JointsFile("dup.csv", 3, [](int, const std::string&) { return "1"; })),
                 {"dup.csv:3: field 'id'", "duplicate id 1 (first on line 2)"});
  ExpectBadInput(
      predict(JointsFile("frac.csv", 3, [](int r, const std::string&) {
        return std::to_string(r) + ".5";
      })),
      {"frac.csv:2: field 'id'", "not an integer: '0.5'"});
  ExpectBadInput(predict(Joints("deg.csv", 57.29577951308232)),
                 {"deg.csv:2: field 'q1'", "shoulder_pan_joint", "degrees"});
  // Within 2 pi but beyond the UR10's elbow limit (+-pi).
  ExpectBadInput(predict(Joints("far.csv", 1.0, 7.0)), {"far.csv:2: field 'q3'", "elbow_joint"});
  EXPECT_FALSE(fs::exists(out));
  // Blank lines are fine.
  std::ifstream in(Joints("ok.csv"));
  std::string text, line;
  while (std::getline(in, line)) text += line + "\n\n";
  EXPECT_EQ(Run(predict(Write("blank.csv", text))), 0) << err_.str();
  // compensate checks its seeds the same way.
  Write("t.csv", "id,x,y,z\n1,-672.3,234.9,914.0\n");
  ExpectBadInput({"compensate", "--model", Bundle(), "--targets", (dir_ / "t.csv").string(),
                  "--seed-joints",
                  JointsFile("seed.csv", 1, [](int, const std::string& id) { return id; },
                             57.29577951308232),
                  "--out", (dir_ / "c.csv").string()},
                 {"seed.csv:2: field 'q1'", "degrees"});
}

TEST_F(Hardening, ABundleThatIsNotTheOneFitWroteIsRefused) {
  const fs::path other = dir_ / "other";
  std::ifstream in(kUr10Data);
  std::string text, line;
  for (int r = 0; r <= 40 && std::getline(in, line); ++r) text += line + "\n";
  ASSERT_EQ(Run({"fit", Write("o.yaml", SmallConfig(Write("forty.csv", text))), "--out",
                 other.string()}),
            0)
      << err_.str();
  const std::string joints = Joints("j.csv");
  const auto tampered = [&](const std::string& name,
                            const std::function<void(const fs::path&)>& edit) {
    const fs::path copy = dir_ / name;
    fs::copy(Bundle(), copy, fs::copy_options::recursive);
    edit(copy);
    return std::vector<std::string>{"predict", "--model", copy.string(), "--joints", joints,
                                    "--out", (dir_ / "p.csv").string(), "--force"};
  };
  const auto replace = [](const fs::path& file, const std::string& from, const std::string& to) {
    std::string s = testing_util::ScratchDirTest::Slurp(file);
    const size_t at = s.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
    std::ofstream(file, std::ios::binary) << s;
  };
  ExpectBadInput(tampered("robot", [&](const fs::path& b) {
                   replace(b / "bundle.json", "\"name\": \"ur10\"", "\"name\": \"ur10e\"");
                 }),
                 {"bundle.json", "field 'digest'"});
  ExpectBadInput(tampered("learner", [&](const fs::path& b) {
                   replace(b / "bundle.json", "\"n_estimators\": 20", "\"n_estimators\": 21");
                 }),
                 {"bundle.json", "field 'digest'"});
  ExpectBadInput(tampered("kinematics", [&](const fs::path& b) {
                   replace(b / "bundle.json", "\"model\": \"mdh\"", "\"model\": \"dh\"");
                 }),
                 {"bundle.json"});
  ExpectBadInput(tampered("swapped", [&](const fs::path& b) {
                   fs::copy_file(other / "training_poses.csv", b / "training_poses.csv",
                                 fs::copy_options::overwrite_existing);
                 }),
                 {"training_poses.csv", "from another bundle"});
  EXPECT_FALSE(fs::exists(dir_ / "p.csv"));
}

TEST_F(Hardening, ConfigErrorsAboutTheDataNameTheConfigLineAndKey) {
  const std::string missing = Write("m.yaml", "experiment: m\ndata:\n  train: /nonexistent/x.csv\n");
  ExpectBadInput({"run", missing, "--out", (dir_ / "r").string()},
                 {"m.yaml:3: field 'data.train'", "/nonexistent/x.csv: cannot open file"});
  const std::string big = Write("big.yaml", "experiment: b\ndata: {train: " + kUr10Data +
                                                "}\nsplit:\n  train_size: 600\n");
  ExpectBadInput({"run", big, "--out", (dir_ / "r").string()},
                 {"big.yaml:4: field 'split.train_size'", "60 poses"});
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

TEST_F(Hardening, AnchorsNullsAndBlankLinesStayValid) {
  const std::string config = Write(
      "a.yaml", "experiment: a\ndata: {train: " + kUr10Data + ", test: null, dialect: null}\n"
                "calibration: {model: mdh, tool_point: null}\n"
                "diffusion: {mu: &mu [0.99], samples: 20}\n"
                "learners:\n  - &g {name: gbdt, n_estimators: 10}\n"
                "ablation:\n  diffusion.mu: [*mu, [0.9]]\n  learner: gbdt\n");
  EXPECT_EQ(Run({"config", "--check", config}), 0) << err_.str();
}

TEST_F(Hardening, InputLimitsAreEnforcedNamingTheFileAndLimit) {
  ExpectBadInput({"calibrate", "--train", Write("long.csv", std::string(2 << 20, 'a') + "\n"),
                  "--model", "dh", "--out", (dir_ / "o").string()},
                 {"long.csv:1: a line of more than 1048576 bytes (the limit)"});
  // The same limit in the joint-table and dialect readers (issue 30: enforced while reading).
  ExpectBadInput({"predict", "--model", Bundle(), "--joints",
                  Write("longq.csv", "id,q1,q2,q3,q4,q5,q6\n" + std::string(2 << 20, '1') + "\n"),
                  "--out", (dir_ / "p.csv").string()},
                 {"longq.csv:2: a line of more than 1048576 bytes"});
  Write("d.yaml", "joints: {columns: [a, b, c, d, e, f]}\nposition: {columns: [x, y, z]}\n");
  ExpectBadInput({"import", "--dialect", (dir_ / "d.yaml").string(), "--in",
                  Write("raw.csv", "a,b,c,d,e,f,x,y,z\n" + std::string(1 << 19, ',') + "\n"),
                  "--out", (dir_ / "i.csv").string()},
                 {"raw.csv:2: 4097 fields (limit 4096)"});
  std::string wide = "id";
  for (int c = 0; c < 5000; ++c) wide += ",c" + std::to_string(c);
  ExpectBadInput({"predict", "--model", Bundle(), "--joints", Write("wide.csv", wide + "\n"),
                  "--out", (dir_ / "p.csv").string()},
                 {"wide.csv:1: 5001 fields (limit 4096)"});
  ExpectBadInput({"config", "--check", Write("huge.yaml", "# " + std::string(17 << 20, 'x'))},
                 {"huge.yaml: a YAML file of", "(limit 16777216)"});
  EXPECT_EQ(Entries(dir_), (std::set<std::string>{"long.csv", "wide.csv", "huge.yaml", "longq.csv",
                                                  "d.yaml", "raw.csv"}));
}

// Issue 30, item 15: a write the system refuses (a full disk; here a file-size limit, which fails
// the same writes part-way) is exit 1 for every command, with the system's reason, and leaves
// nothing: no output, no staging file or directory, no lock.
TEST_F(Hardening, AWriteTheSystemRefusesIsExitOneWithItsReasonForEveryWriter) {
  const auto run_limited = [&](const std::vector<std::string>& args) {
    struct rlimit old {};
    ::getrlimit(RLIMIT_FSIZE, &old);
    struct rlimit small = old;
    small.rlim_cur = 2048;
    void (*previous)(int) = ::signal(SIGXFSZ, SIG_IGN);
    ::setrlimit(RLIMIT_FSIZE, &small);
    const int code = Run(args);
    ::setrlimit(RLIMIT_FSIZE, &old);
    ::signal(SIGXFSZ, previous);
    return code;
  };
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  Write("d.yaml", "joints: {columns: [q1, q2, q3, q4, q5, q6]}\n"
                  "position: {columns: [meas_x, meas_y, meas_z]}\n");
  const std::vector<std::vector<std::string>> commands = {
      {"calibrate", "--train", kUr10Data, "--model", "dh", "--out", (out / "cal").string()},
      {"predict", "--model", Bundle(), "--joints", kUr10Data, "--out", (out / "p.csv").string()},
      {"import", "--dialect", (dir_ / "d.yaml").string(), "--in", kUr10Data, "--out",
       (out / "i.csv").string()},
      {"select-poses", "--generate", "200", "--count", "40", "--out", (out / "s.csv").string()},
      {"fit", Write("c.yaml", SmallConfig(kUr10Data)), "--out", (out / "b").string()},
  };
  for (const std::vector<std::string>& args : commands) {
    EXPECT_EQ(run_limited(args), 1) << args[0] << ": " << err_.str();
    EXPECT_NE(err_.str().find("File too large"), std::string::npos) << args[0] << ": " << err_.str();
    EXPECT_EQ(err_.str().find("internal error"), std::string::npos) << err_.str();
    EXPECT_TRUE(Entries(out).empty()) << args[0] << " left " << *Entries(out).begin();
  }
}

// Issue 17: results that looked valid but were not.
TEST_F(Hardening, AFailedCompensationRowCarriesNoCommandAndJointsStayWithinLimits) {
  Write("t.csv", "id,x,y,z\n1,-672.3,234.9,914.0\n2,10000,0,0\n");
  ASSERT_EQ(Run({"compensate", "--model", Bundle(), "--targets", (dir_ / "t.csv").string(),
                 "--out", (dir_ / "c.csv").string()}),
            0)
      << err_.str();
  std::stringstream csv(Slurp(dir_ / "c.csv"));
  std::string header, ok_row, far_row;
  std::getline(csv, header);
  std::getline(csv, ok_row);
  std::getline(csv, far_row);
  EXPECT_NE(ok_row.find(",ok,"), std::string::npos) << ok_row;
  EXPECT_EQ(far_row.rfind("2,,,,,,,", 0), 0u) << far_row;  // no joints
  EXPECT_NE(far_row.find(",unreachable,,,,"), std::string::npos) << far_row;  // no nominal target
  std::stringstream cells(ok_row);
  std::string cell;
  std::getline(cells, cell, ',');
  for (int j = 0; j < 6 && std::getline(cells, cell, ','); ++j) {
    EXPECT_LE(std::abs(std::stod(cell)), j == 2 ? M_PI : 2 * M_PI) << ok_row;
  }
}

TEST_F(Hardening, FitRefusesAPipelineThatPredictsNonFinitePositions) {
  ExpectBadInput({"fit", Write("c.yaml", SmallConfig(kUr10Data)), "--set",
                  "learners=[{name: svr, kernel: poly, degree: 100, gamma: 1e3}]", "--out",
                  (dir_ / "b").string()},
                 {"field '--set learners'", "non-finite position", "nothing was written"});
  EXPECT_FALSE(fs::exists(dir_ / "b"));
}

TEST_F(Hardening, TooFewPosesAreAnErrorNamingTheCountsOrAWarningEverywhere) {
  std::ifstream in(kUr10Data);
  std::string text, line;
  for (int r = 0; r <= 3 && std::getline(in, line); ++r) text += line + "\n";
  const std::string three = Write("three.csv", text);
  ExpectBadInput({"calibrate", "--train", three, "--model", "mcpc", "--out",
                  (dir_ / "c").string()},
                 {"three.csv: field 'calibration.rank_check'",
                  "3 poses give 9 residuals for the 27 parameters model 'mcpc'",
                  "9 were fitted exactly", "18 held nominal", "at least 10 poses"});
  EXPECT_FALSE(fs::exists(dir_ / "c"));
  ASSERT_EQ(Run({"calibrate", "--train", three, "--model", "mcpc", "--set",
                 "calibration.rank_check=warning", "--out", (dir_ / "c").string()}),
            0)
      << err_.str();
  EXPECT_NE(Slurp(dir_ / "c" / "metrics.json").find("too few poses: 3 poses"), std::string::npos);
  // In a run, each split's warning reaches metrics.json, saying in how many splits.
  const std::string config = Write(
      "few.yaml", "experiment: few\ndata: {train: " + kUr10Data +
                      "}\nsplit: {kind: repeated_random, train_size: 4, repeats: 3}\n"
                      "calibration: {model: mcpc, rank_check: warning}\nlearners: []\n"
                      "outputs: {figures: false}\n");
  ASSERT_EQ(Run({"run", config, "--out", (dir_ / "r").string(), "--quiet"}), 0) << err_.str();
  EXPECT_NE(Slurp(dir_ / "r" / "metrics.json").find("12 residuals for the 27 parameters"),
            std::string::npos);
  EXPECT_NE(Slurp(dir_ / "r" / "metrics.json").find("(in 3 of 3 splits)"), std::string::npos);
  ExpectBadInput({"run", config, "--set", "calibration.rank_check=error", "--out",
                  (dir_ / "r2").string(), "--quiet"},
                 {"4 poses give 12 residuals"});
}

}  // namespace
}  // namespace idcal

namespace idcal {
namespace {

// Issue 30, items 8 and 14: a negative measurement std-dev is refused under weighting std (as
// zero is), a target beyond 1 km is not compensated, and a value that a dialect's unit turns
// into infinity is refused at its line and column instead of written as inf.
class HardeningNumbers : public testing_util::CliTestBase {};

TEST_F(HardeningNumbers, NegativeStdDevsHugeTargetsAndOverflowingUnitsAreBadInput) {
  // UR10 poses with meas_std_* columns, one of them negative.
  std::ifstream in(kUr10Data);
  std::string header, line;
  std::getline(in, header);
  if (!header.empty() && header.back() == '\r') header.pop_back();
  {
    std::ofstream out(dir_ / "std.csv");
    out << header << ",meas_std_x,meas_std_y,meas_std_z\n";
    for (int i = 0; std::getline(in, line); ++i) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      out << line << (i == 4 ? ",0.01,-0.02,0.01\n" : ",0.01,0.02,0.01\n");
    }
  }
  EXPECT_EQ(Run({"calibrate", "--train", (dir_ / "std.csv").string(), "--model", "mdh", "--set",
                 "calibration.weighting=std", "--out", (dir_ / "c").string()}),
            2);
  EXPECT_NE(err_.str().find("std.csv:6: field 'meas_std_y'"), std::string::npos) << err_.str();
  EXPECT_FALSE(fs::exists(dir_ / "c"));
  // A compensate target 1e200 mm away.
  std::ofstream(dir_ / "config.yaml")
      << "data: {train: " << kUr10Data << "}\ncalibration: {model: mdh}\ndiffusion: {enabled: false}\n"
      << "learners: [{name: bayesian_ridge}]\n";
  ASSERT_EQ(Run({"fit", (dir_ / "config.yaml").string(), "--out", (dir_ / "m").string()}), 0)
      << err_.str();
  std::ofstream(dir_ / "t.csv") << "id,x,y,z\n1,-600,200,1e200\n";
  EXPECT_EQ(Run({"compensate", "--model", (dir_ / "m").string(), "--targets",
                 (dir_ / "t.csv").string(), "--out", (dir_ / "q.csv").string()}),
            2);
  EXPECT_NE(err_.str().find("t.csv:2: field 'z'"), std::string::npos) << err_.str();
  EXPECT_FALSE(fs::exists(dir_ / "q.csv"));
  // A dialect in metres with 1E306: infinite in mm.
  std::ofstream(dir_ / "d.yaml") << "joints: {columns: [a, b, c, d, e, f]}\n"
                                 << "position: {columns: [x, y, z], unit: m}\n";
  std::ofstream(dir_ / "raw.csv") << "a,b,c,d,e,f,x,y,z\n0,0,0,0,0,0,1E306,0,0\n";
  EXPECT_EQ(Run({"import", "--dialect", (dir_ / "d.yaml").string(), "--in",
                 (dir_ / "raw.csv").string(), "--out", (dir_ / "p.csv").string()}),
            2);
  EXPECT_NE(err_.str().find("raw.csv:2: field 'x'"), std::string::npos) << err_.str();
  EXPECT_FALSE(fs::exists(dir_ / "p.csv"));
}

// Issue 30, item 9: a link planted where the old staging name was (OUT.part-<pid>) is never
// written through: the output is a new regular file, the link's target is untouched.
TEST_F(HardeningNumbers, AStagingFileNeverFollowsAPlantedLink) {
  std::ofstream(dir_ / "victim.txt") << "keep";
  std::ofstream(dir_ / "d.yaml") << "joints: {columns: [a, b, c, d, e, f]}\n"
                                 << "position: {columns: [x, y, z]}\n";
  std::ofstream(dir_ / "raw.csv") << "a,b,c,d,e,f,x,y,z\n0,0,0,0,0,0,1,2,3\n";
  const fs::path out = dir_ / "p.csv";
  fs::create_symlink(dir_ / "victim.txt", out.string() + ".part-" + std::to_string(::getpid()));
  ASSERT_EQ(Run({"import", "--dialect", (dir_ / "d.yaml").string(), "--in",
                 (dir_ / "raw.csv").string(), "--out", out.string()}),
            0)
      << err_.str();
  std::ifstream victim(dir_ / "victim.txt");
  std::string text;
  std::getline(victim, text);
  EXPECT_EQ(text, "keep");
  EXPECT_FALSE(fs::is_symlink(out));
  EXPECT_TRUE(fs::is_regular_file(out));
  // No staging file is left beside the output but the planted link.
  int staging = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    staging += e.path().filename().string().find(".part-") != std::string::npos;
  }
  EXPECT_EQ(staging, 1);
}

// Issue 30, item 7: 60 copies of one pose cannot determine an instrument frame: an input error,
// not an arbitrary rotation written as a result.
TEST_F(HardeningNumbers, IdenticalPosesCannotRegisterAFrame) {
  std::ifstream in(kUr10Data);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  if (!first.empty() && first.back() == '\r') first.pop_back();
  if (!header.empty() && header.back() == '\r') header.pop_back();
  {
    std::ofstream out(dir_ / "same.csv");
    out << header << "\n";
    for (int i = 1; i <= 60; ++i) out << i << first.substr(first.find(',')) << "\n";
  }
  EXPECT_EQ(Run({"calibrate", "--train", (dir_ / "same.csv").string(), "--model", "mdh", "--frame",
                 "instrument", "--out", (dir_ / "c").string()}),
            2);
  EXPECT_NE(err_.str().find("cannot determine the instrument frame"), std::string::npos)
      << err_.str();
  EXPECT_FALSE(fs::exists(dir_ / "c"));
}

}  // namespace
}  // namespace idcal
