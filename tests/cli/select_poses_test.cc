// idcal select-poses end to end: deterministic files, kept poses, exclusion boxes, limits, errors.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "idcal/data/numeric_table.h"
#include "test_support.h"

namespace idcal {
namespace {

class SelectPoses : public testing_util::CliTestBase {
 protected:
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::vector<std::string> Joints() { return {"q1", "q2", "q3", "q4", "q5", "q6"}; }
};

TEST_F(SelectPoses, GeneratedCandidatesGiveADeterministicOrderedChoiceInsideTheLimits) {
  const std::string a = Path("a.csv"), b = Path("b.csv");
  ASSERT_EQ(Run({"select-poses", "--generate", "500", "--count", "12", "--seed", "4", "--out", a}), 0)
      << err_.str();
  EXPECT_NE(out_.str().find("rank 27 of 45"), std::string::npos) << out_.str();
  ASSERT_EQ(Run({"select-poses", "--generate", "500", "--count", "12", "--seed", "4", "--out", b}), 0);
  EXPECT_EQ(Slurp(a), Slurp(b));
  const NumericColumns chosen = ReadNumericColumns(a, Joints());
  ASSERT_EQ(chosen.values.rows(), 12);
  EXPECT_LE(chosen.values.cwiseAbs().maxCoeff(), 2 * M_PI);
  const NumericColumns criterion = ReadNumericColumns(a, {"order", "criterion"});
  for (Eigen::Index k = 1; k < 12; ++k) EXPECT_GT(criterion.values(k, 1), criterion.values(k - 1, 1));
  // An existing file is not overwritten without --force.
  EXPECT_EQ(Run({"select-poses", "--generate", "500", "--count", "12", "--out", a}), 2);
  EXPECT_EQ(Run({"select-poses", "--generate", "500", "--count", "12", "--out", a, "--force"}), 0);
}

TEST_F(SelectPoses, KeptPosesAndExclusionBoxesAreHonoured) {
  const std::string keep = Write("keep.csv", "id,q1,q2,q3,q4,q5,q6\n1,0.1,-1.2,1.0,-1.5,0.3,0.2\n"
                                             "2,-0.5,-0.8,1.7,-0.9,-0.4,1.0\n");
  // Every candidate with q2 >= 0 is excluded.
  const std::string boxes = Write("boxes.csv",
                                  "q1_min,q1_max,q2_min,q2_max,q3_min,q3_max,q4_min,q4_max,q5_min,"
                                  "q5_max,q6_min,q6_max\n-7,7,0,7,-7,7,-7,7,-7,7,-7,7\n");
  ASSERT_EQ(Run({"select-poses", "--generate", "400", "--count", "10", "--keep", keep, "--exclude",
                 boxes, "--criterion", "e", "--out", Path("k.csv")}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("after 2 kept poses"), std::string::npos) << out_.str();
  const NumericColumns chosen = ReadNumericColumns(Path("k.csv"), Joints());
  ASSERT_EQ(chosen.values.rows(), 10);
  EXPECT_LT(chosen.values.col(1).maxCoeff(), 0.0);
  ASSERT_EQ(Run({"select-poses", "--generate", "400", "--count", "10", "--exclude", boxes,
                 "--criterion", "e", "--out", Path("n.csv")}),
            0);
  EXPECT_NE(Slurp(Path("k.csv")), Slurp(Path("n.csv")));
}

TEST_F(SelectPoses, BadCandidatesAndImpossibleCountsExitWithTwo) {
  const std::string short_file = Write("short.csv", "id,q1,q2\n1,0,0\n");
  const std::string bad = Write("nan.csv", "id,q1,q2,q3,q4,q5,q6\n1,0,0,x,0,0,0\n");
  const std::string two = Write("two.csv", "id,q1,q2,q3,q4,q5,q6\n1,0,0,0,0,0,0\n2,1,0,0,0,0,0\n");
  const auto expect_bad = [&](std::vector<std::string> args, const std::string& fragment) {
    args.insert(args.begin(), "select-poses");
    args.push_back("--out");
    args.push_back(Path("o.csv"));
    EXPECT_EQ(Run(args), 2) << args[1];
    EXPECT_NE(err_.str().find(fragment), std::string::npos) << err_.str();
  };
  expect_bad({"--candidates", short_file, "--count", "1"}, "q3");
  expect_bad({"--candidates", bad, "--count", "1"}, "nan.csv:2");
  expect_bad({"--candidates", two, "--count", "3"}, "3 poses asked, only 2 candidates");
  expect_bad({"--generate", "50", "--count", "0"}, "--count");
  expect_bad({"--count", "3"}, "exactly one of --candidates");
  expect_bad({"--generate", "50", "--count", "3", "--criterion", "f"}, "valid: d, e, o1");
  expect_bad({"--generate", "50", "--count", "3", "--model", "none"}, "none");
  EXPECT_FALSE(std::filesystem::exists(Path("o.csv")));
}

// Issue 30: candidates and kept poses follow the pose reader's joint rule (radians, within the
// robot's limits and +-2 pi), and generated candidates stay inside that range even when the
// robot's limits are wider.
TEST_F(SelectPoses, CandidatesKeptPosesAndGeneratedPosesFollowThePoseReadersJointRule) {
  const std::string elbow = Write("elbow.csv", "id,q1,q2,q3,q4,q5,q6\n1,0,0,0,0,0,0\n"
                                               "2,0.1,-1,3.5,0,0,0\n");
  const std::string degrees = Write("deg.csv", "id,q1,q2,q3,q4,q5,q6\n1,21.4,-80,90,0,10,0\n");
  const auto expect_bad = [&](std::vector<std::string> args, const std::vector<std::string>& parts) {
    args.insert(args.begin(), "select-poses");
    for (const char* a : {"--count", "1", "--out"}) args.push_back(a);
    args.push_back(Path("o.csv"));
    EXPECT_EQ(Run(args), 2) << args[2];
    for (const std::string& part : parts) {
      EXPECT_NE(err_.str().find(part), std::string::npos) << err_.str();
    }
  };
  expect_bad({"--candidates", elbow}, {"elbow.csv:3", "q3 = 3.5 rad is beyond the limits"});
  expect_bad({"--candidates", degrees}, {"deg.csv:2", "q1 = 21.4", "degrees"});
  expect_bad({"--generate", "50", "--keep", elbow}, {"elbow.csv:3", "q3"});
  EXPECT_FALSE(std::filesystem::exists(Path("o.csv")));

  // A +-400 degree wrist and +-1e300 limits: generated joints stay within +-2 pi.
  std::string robot = Slurp(testing_util::kSourceDir + "/robots/ur10.yaml");
  const std::string wrist = "lower: -6.283185307179586, upper: 6.283185307179586}";
  const size_t last = robot.rfind(wrist);
  ASSERT_NE(last, std::string::npos);
  robot.replace(last, wrist.size(), "lower: -6.98, upper: 6.98}");
  const size_t first = robot.find(wrist);
  robot.replace(first, wrist.size(), "lower: -1e300, upper: 1e300}");
  const std::string wide = Write("wide.yaml", robot);
  ASSERT_EQ(Run({"select-poses", "--robot", wide, "--generate", "3000", "--count", "30", "--out",
                 Path("g.csv")}),
            0)
      << err_.str();
  const NumericColumns chosen = ReadNumericColumns(Path("g.csv"), Joints());
  EXPECT_LE(chosen.values.cwiseAbs().maxCoeff(), 2 * M_PI);
}

// Issue 32: next-poses calibrates on the measured poses and chooses what to measure next.
TEST_F(SelectPoses, NextPosesChoosesFromTheCandidatesGivenTheMeasuredPoses) {
  // The first 20 shipped poses are measured; the other 40 are the candidates.
  std::ifstream in(testing_util::kUr10Data);
  std::string header, line, measured, candidates = "id,q1,q2,q3,q4,q5,q6\n";
  std::getline(in, header);
  measured = header + "\n";
  for (int i = 0; std::getline(in, line); ++i) {
    if (i < 20) {
      measured += line + "\n";
    } else {
      std::stringstream row(line);
      std::string cell, joints;
      for (int c = 0; c < 7 && std::getline(row, cell, ','); ++c) joints += (c ? "," : "") + cell;
      candidates += joints + "\n";
    }
  }
  const std::string poses = Write("measured.csv", measured), cands = Write("cands.csv", candidates);
  ASSERT_EQ(Run({"next-poses", "--poses", poses, "--candidates", cands, "--count", "8", "--out",
                 Path("next.csv")}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("measured 20 poses"), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("predicted std-dev at"), std::string::npos) << out_.str();
  const NumericColumns chosen = ReadNumericColumns(Path("next.csv"), {"id", "predicted_std_mm"});
  ASSERT_EQ(chosen.values.rows(), 8);
  for (Eigen::Index k = 0; k < 8; ++k) {
    EXPECT_GT(chosen.values(k, 0), 20);  // candidate ids are 21..60
    if (k > 0) {
      EXPECT_LE(chosen.values(k, 1), chosen.values(k - 1, 1));
    }
  }
  // Bad input: exit 2, nothing written.
  EXPECT_EQ(Run({"next-poses", "--poses", poses, "--count", "3", "--out", Path("x.csv")}), 2);
  EXPECT_EQ(Run({"next-poses", "--poses", poses, "--candidates", cands, "--count", "41", "--out",
                 Path("x.csv")}),
            2);
  EXPECT_EQ(Run({"next-poses", "--poses", poses, "--generate", "50", "--count", "3", "--set",
                 "data.train=x", "--out", Path("x.csv")}),
            2);
  EXPECT_FALSE(std::filesystem::exists(Path("x.csv")));
}

}  // namespace
}  // namespace idcal
