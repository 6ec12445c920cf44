// `idcal import`, in-process through cli::Main and through the built binary (exit status).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idcal/cli/commands.h"
#include "test_support.h"
#include "idcal/data/csv_reader.h"
#include "idcal/experiment/data_loading.h"

namespace idcal {
namespace {

namespace fs = std::filesystem;
using testing_util::kSeriesA;
using testing_util::kSeriesD;
const std::string& kDialect = testing_util::kLandgrafDialect;


class ImportCommandTest : public testing_util::CliTestBase {
 protected:
  // Names of the files in the test directory.
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }
};

TEST_F(ImportCommandTest, SeriesDBecomesAnIdcalCsvWithTheSameNumbers) {
  const std::string out = (dir_ / "series_d.csv").string();
  ASSERT_EQ(Run({"import", "--dialect", kDialect, "--in", kSeriesD, "--out", out}), 0)
      << err_.str();
  EXPECT_EQ(out_.str(),
            "imported 632 rows, 6 joints; kept orientation, position_std, orientation_std, "
            "temperature; wrote " + out + "\n");
  const PoseDataset raw = LoadPoseTable(kSeriesD, kDialect);
  const PoseDataset imported = ReadPoseCsv(out);
  EXPECT_EQ(imported.ids, raw.ids);
  EXPECT_EQ(imported.q, raw.q);
  EXPECT_EQ(imported.measured, raw.measured);
  ASSERT_TRUE(imported.orientation && imported.position_std && imported.orientation_std);
  // ReadPoseCsv normalises quaternions again: equal to rounding.
  EXPECT_TRUE(imported.orientation->isApprox(*raw.orientation, 1e-15));
  EXPECT_EQ(*imported.position_std, *raw.position_std);
  EXPECT_EQ(*imported.orientation_std, *raw.orientation_std);
  EXPECT_EQ(imported.extra_names, std::vector<std::string>{"temperature"});
  EXPECT_EQ(imported.extra, raw.extra);
  const std::string header = Slurp(out).substr(0, Slurp(out).find('\n'));
  EXPECT_EQ(header,
            "id,q1,q2,q3,q4,q5,q6,meas_x,meas_y,meas_z,meas_qw,meas_qx,meas_qy,meas_qz,"
            "meas_std_x,meas_std_y,meas_std_z,meas_std_rx,meas_std_ry,meas_std_rz,temperature");
  EXPECT_EQ(Files(), std::vector<std::string>{"series_d.csv"});  // no temporary file left
}

TEST_F(ImportCommandTest, SeriesAWithTheSameDialectHasNoStandardDeviations) {
  const std::string out = (dir_ / "series_a.csv").string();
  ASSERT_EQ(Run({"import", "--dialect", kDialect, "--in", kSeriesA, "--out", out}), 0)
      << err_.str();
  EXPECT_NE(out_.str().find("imported 11911 rows, 6 joints; kept orientation, temperature;"),
            std::string::npos)
      << out_.str();
  const PoseDataset imported = ReadPoseCsv(out);
  EXPECT_EQ(imported.NumPoses(), 11911);
  EXPECT_FALSE(imported.position_std.has_value());
}

TEST_F(ImportCommandTest, AnExistingOutputIsReplacedOnlyWithForce) {
  const std::string out = Write("poses.csv", "earlier");
  const std::vector<std::string> args = {"import", "--dialect", kDialect, "--in", kSeriesD,
                                         "--out", out};
  EXPECT_EQ(Run(args), 2);
  EXPECT_NE(err_.str().find("--force"), std::string::npos) << err_.str();
  EXPECT_EQ(Slurp(out), "earlier");
  std::vector<std::string> forced = args;
  forced.push_back("--force");
  EXPECT_EQ(Run(forced), 0) << err_.str();
  EXPECT_EQ(ReadPoseCsv(out).NumPoses(), 632);
  // Never over the input, nor over a directory, forced or not.
  const std::string raw = Write("raw.csv", "j;x;y;z\n0;1;2;3\n");
  const std::string dialect =
      Write("d.yaml", "delimiter: \";\"\njoints: {columns: [j]}\nposition: {columns: [x, y, z]}\n");
  EXPECT_EQ(Run({"import", "--dialect", dialect, "--in", raw, "--out", raw, "--force"}), 2);
  EXPECT_NE(err_.str().find("is the input file"), std::string::npos) << err_.str();
  EXPECT_EQ(Slurp(raw), "j;x;y;z\n0;1;2;3\n");
  fs::create_directories(dir_ / "sub");
  EXPECT_EQ(Run({"import", "--dialect", dialect, "--in", raw, "--out", (dir_ / "sub").string(),
                 "--force"}),
            2);
  EXPECT_NE(err_.str().find("directory"), std::string::npos) << err_.str();
}

TEST_F(ImportCommandTest, BadDialectOrDataNamesFileLineAndKeyAndWritesNothing) {
  const std::string out = (dir_ / "poses.csv").string();
  const std::string good = "joints: {columns: [j1, j2]}\nposition: {columns: [x, y, z]}\n";
  const std::string bad_key = Write("bad_key.yaml", good + "length_unit: m\n");
  const std::string raw = Write("raw.csv", "j1,j2,x,y,z\n0,0,1,2,3\n0,0,1,2a,3\n");
  EXPECT_EQ(Run({"import", "--dialect", bad_key, "--in", raw, "--out", out}), 2);
  EXPECT_NE(err_.str().find(bad_key + ":3: field 'length_unit': unknown key"), std::string::npos)
      << err_.str();
  const std::string bad_unit =
      Write("bad_unit.yaml", good + "orientation:\n  columns: [a, b, c]\n"
                                    "  convention: intrinsic_xyz\n  unit: gon\n");
  EXPECT_EQ(Run({"import", "--dialect", bad_unit, "--in", raw, "--out", out}), 2);
  EXPECT_NE(err_.str().find(bad_unit + ":6: field 'orientation.unit'"), std::string::npos)
      << err_.str();
  const std::string dialect = Write("d.yaml", good);
  EXPECT_EQ(Run({"import", "--dialect", dialect, "--in", raw, "--out", out}), 2);
  EXPECT_NE(err_.str().find(raw + ":3: field 'y': not a number: '2a'"), std::string::npos)
      << err_.str();
  const std::string missing = Write("missing.csv", "j1,x,y,z\n0,1,2,3\n");
  EXPECT_EQ(Run({"import", "--dialect", dialect, "--in", missing, "--out", out}), 2);
  EXPECT_NE(err_.str().find(missing + ":1: field 'j2': missing column"), std::string::npos)
      << err_.str();
  EXPECT_EQ(
      Run({"import", "--dialect", dialect, "--in", (dir_ / "none.csv").string(), "--out", out}), 2);
  EXPECT_EQ(Run({"import", "--dialect", (dir_ / "none.yaml").string(), "--in", raw, "--out", out}),
            2);
  EXPECT_EQ(Run({"import", "--in", raw, "--out", out}), 2);
  EXPECT_NE(err_.str().find("--dialect"), std::string::npos) << err_.str();
  const std::string good_csv = Write("good.csv", "j1,j2,x,y,z\n0,0,1,2,3\n");
  EXPECT_EQ(Run({"import", "--dialect", dialect, "--in", good_csv, "--out",
                 (dir_ / "no_such_dir" / "poses.csv").string()}),
            2);
  EXPECT_NE(err_.str().find("cannot create the output file"), std::string::npos) << err_.str();
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(Files(), (std::vector<std::string>{"bad_key.yaml", "bad_unit.yaml", "d.yaml",
                                               "good.csv", "missing.csv", "raw.csv"}));
}

TEST_F(ImportCommandTest, HelpListsTheFlagsAndTheCommand) {
  EXPECT_EQ(Run({"import", "--help"}), 0);
  for (const char* flag : {"--dialect FILE", "--in FILE", "--out FILE", "--force"}) {
    EXPECT_NE(out_.str().find(flag), std::string::npos) << flag << "\n" << out_.str();
  }
  EXPECT_EQ(Run({"--help"}), 0);
  EXPECT_NE(out_.str().find("  import "), std::string::npos) << out_.str();
}

TEST_F(ImportCommandTest, TheBinaryExitsWithTwoOnBadInputAndZeroOnSuccess) {
  const std::string binary = IDCAL_BINARY;
  const std::string out = (dir_ / "poses.csv").string();
  const std::string log = (dir_ / "stderr.txt").string();
  const std::string bad = Write("bad.yaml",
                                "joints: {columns: [a]}\nposition: {columns: [x, y, z]}\n"
                                "decimal: \",\"\ndelimiter: \",\"\n");
  const auto run = [&](const std::string& dialect) {
    const std::string command = binary + " import --dialect " + dialect + " --in " + kSeriesD +
                                " --out " + out + " >/dev/null 2>" + log;
    return WEXITSTATUS(std::system(command.c_str()));
  };
  EXPECT_EQ(run(bad), 2);
  EXPECT_NE(Slurp(log).find(bad + ":3: field 'decimal'"), std::string::npos) << Slurp(log);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run(kDialect), 0) << Slurp(log);
  EXPECT_EQ(ReadPoseCsv(out).NumPoses(), 632);
}

}  // namespace
}  // namespace idcal
