// idcal fit / predict / compensate / export end to end.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "idcal/cli/commands.h"

namespace idcal {
namespace {

namespace fs = std::filesystem;

class ModelCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("idcal_model_cmd_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "config.yaml")
        << "data: {train: " << IDCAL_SOURCE_DIR << "/data/ur10/ur10_laser_tracker.csv}\n"
        << "calibration: {model: mdh}\ndiffusion: {samples: 20}\n"
        << "learners: [{name: gbdt, n_estimators: 30}]\n";
    model_ = (dir_ / "model").string();
    ASSERT_EQ(Run({"fit", (dir_ / "config.yaml").string(), "--out", model_}), 0) << err_.str();
  }
  void TearDown() override { fs::remove_all(dir_); }
  int Run(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    return cli::Main(args, out_, err_);
  }
  static std::string Slurp(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream b;
    b << in.rdbuf();
    return b.str();
  }
  // Writes t.csv with the predicted position of pose 7 of p.csv (a predict output), then
  // compensates it from the joints of q.csv with `model`; returns the compensate CSV.
  std::string CompensatePredicted(const std::string& model) {
    const std::string p = Slurp(dir_ / "p.csv");
    std::stringstream row(p.substr(p.find("\n7,") + 1));
    std::vector<std::string> cells;
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    std::ofstream(dir_ / "t.csv") << "id,x,y,z\n7," << cells[7] << "," << cells[8] << "," << cells[9]
                                  << "\n";
    EXPECT_EQ(Run({"compensate", "--model", model, "--targets", (dir_ / "t.csv").string(),
                   "--seed-joints", (dir_ / "q.csv").string(), "--out", (dir_ / "c.csv").string(),
                   "--force"}),
              0)
        << err_.str();
    return Slurp(dir_ / "c.csv");
  }

  fs::path dir_;
  std::string model_;
  std::ostringstream out_, err_;
};

TEST_F(ModelCommands, FitWritesABundle) {
  for (const char* f : {"bundle.json", "training_poses.csv", "check.csv", "config.resolved.yaml",
                        "calibration.yaml", "provenance.json"}) {
    EXPECT_TRUE(fs::exists(fs::path(model_) / f)) << f;
  }
  EXPECT_EQ(Run({"fit", (dir_ / "config.yaml").string(), "--out", model_}), 2);  // never overwrites
}

TEST_F(ModelCommands, PredictAndCompensate) {
  std::ofstream(dir_ / "q.csv") << "id,q1,q2,q3,q4,q5,q6\n"
                                << "7,-0.8627,-1.5000,1.2755,-1.4504,-0.1579,-0.8903\n";
  ASSERT_EQ(Run({"predict", "--model", model_, "--joints", (dir_ / "q.csv").string(), "--out",
                 (dir_ / "p.csv").string()}),
            0)
      << err_.str();
  const std::string p = Slurp(dir_ / "p.csv");
  EXPECT_NE(p.find("predicted_x"), std::string::npos);
  EXPECT_NE(p.find("\n7,"), std::string::npos);
  // Compensate the predicted position of that pose: the joints come back near the command.
  const std::string c = CompensatePredicted(model_);
  EXPECT_NE(c.find(",ok,"), std::string::npos) << c;
  EXPECT_EQ(Run({"predict", "--model", model_, "--joints", (dir_ / "t.csv").string(), "--out",
                 (dir_ / "x.csv").string()}),
            2);  // the targets file has no joint columns
  EXPECT_NE(err_.str().find("q1"), std::string::npos);
}

// The fixture's bundle has a GBDT residual: export refuses to drop it silently, saying what the
// exported part alone and the whole pipeline do on the training poses; --geometric-only exports,
// with the robot file's names for the robot and its joints (not the path, not joint_1..6).
TEST_F(ModelCommands, ExportFormats) {
  EXPECT_EQ(Run({"export", "--model", model_, "--format", "urdf"}), 2);
  const std::string refusal = err_.str();
  EXPECT_NE(refusal.find("cannot carry the learned residual (gbdt)"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("the exported geometric part alone has a mean error of"), std::string::npos)
      << refusal;
  EXPECT_NE(refusal.find("the whole pipeline"), std::string::npos);
  for (const char* format : {"urdf", "ur-yaml", "dh-table"}) {
    ASSERT_EQ(Run({"export", "--model", model_, "--format", format, "--geometric-only"}), 0)
        << format << err_.str();
    EXPECT_FALSE(out_.str().empty());
  }
  ASSERT_EQ(Run({"export", "--model", model_, "--format", "urdf", "--geometric-only"}), 0);
  const std::string urdf = out_.str();
  EXPECT_NE(urdf.find("<robot name=\"ur10\">"), std::string::npos) << urdf.substr(0, 400);
  EXPECT_NE(urdf.find("<joint name=\"shoulder_pan_joint\""), std::string::npos) << urdf;
  EXPECT_EQ(urdf.find("joint_1"), std::string::npos);
  // The robot's joint limits, not +-2 pi placeholders: the UR10's elbow turns +-pi (a planner
  // reading the export must not send it further).
  const size_t elbow = urdf.find("<joint name=\"elbow_joint\"");
  ASSERT_NE(elbow, std::string::npos);
  EXPECT_NE(urdf.find("<limit lower=\"-3.14159265358979", elbow), std::string::npos)
      << urdf.substr(elbow, 400);
  EXPECT_NE(Run({"export", "--model", model_, "--format", "kuka"}), 0);
  EXPECT_EQ(Run({"export", "--model", (dir_ / "missing").string(), "--format", "urdf"}), 2);
}

// `evaluate`: the bundle on measured poses (here its own training file: in-sample errors), as
// fitted and after re-registering the frame on 10 of them; the numbers of metrics.json are those
// of poses.csv; an existing output directory and a bad file are refused with exit 2.
TEST_F(ModelCommands, EvaluateComparesABundleWithMeasuredPoses) {
  const std::string data = std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv";
  const std::string out = (dir_ / "eval").string();
  ASSERT_EQ(Run({"evaluate", "--model", model_, "--poses", data, "--out", out}), 0) << err_.str();
  EXPECT_NE(out_.str().find("evaluated 60 of 60 poses"), std::string::npos) << out_.str();
  const std::string metrics = Slurp(fs::path(out) / "metrics.json");
  EXPECT_NE(metrics.find("\"evaluated\": 60"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"reregistration\": null"), std::string::npos);
  const std::string poses = Slurp(fs::path(out) / "poses.csv");
  EXPECT_EQ(std::count(poses.begin(), poses.end(), '\n'), 61);
  // The compensated mean of metrics.json is the mean of the poses' norms.
  std::stringstream rows(poses.substr(poses.find('\n') + 1));
  double sum = 0;
  int n = 0;
  for (std::string line; std::getline(rows, line); ++n) {
    std::vector<std::string> cells;
    std::stringstream cellstream(line);
    for (std::string cell; std::getline(cellstream, cell, ',');) cells.push_back(cell);
    sum += std::stod(cells.at(11));
  }
  const size_t at = metrics.find("\"mean_mm\"", metrics.find("\"compensated\""));
  ASSERT_NE(at, std::string::npos);
  EXPECT_NEAR(std::stod(metrics.substr(metrics.find(':', at) + 1)), sum / n, 1e-8);
  // Re-registered on 10 poses: 50 evaluated, the 10 marked.
  ASSERT_EQ(Run({"evaluate", "--model", model_, "--poses", data, "--register", "10", "--out",
                 (dir_ / "eval10").string()}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("evaluated 50 of 60 poses (the others re-registered the frame)"), std::string::npos)
      << out_.str();
  const std::string poses10 = Slurp(dir_ / "eval10" / "poses.csv");
  size_t marked = 0;
  for (size_t p = poses10.find(",registration,"); p != std::string::npos;
       p = poses10.find(",registration,", p + 1)) {
    ++marked;
  }
  EXPECT_EQ(marked, 10u);
  EXPECT_NE(Slurp(dir_ / "eval10" / "metrics.json").find("\"determined\""), std::string::npos);
  // Refusals: the output exists; a missing pose file; registering on every pose.
  EXPECT_EQ(Run({"evaluate", "--model", model_, "--poses", data, "--out", out}), 2);
  EXPECT_EQ(Run({"evaluate", "--model", model_, "--poses", (dir_ / "none.csv").string(), "--out",
                 (dir_ / "e2").string()}),
            2);
  EXPECT_EQ(Run({"evaluate", "--model", model_, "--poses", data, "--register", "60", "--out",
                 (dir_ / "e3").string()}),
            2);
  EXPECT_NE(err_.str().find("none is left"), std::string::npos) << err_.str();
  EXPECT_FALSE(fs::exists(dir_ / "e3"));
}

// Predictions outside the training poses' joint ranges, or (GPR) with a large predictive std-dev,
// are flagged in a column and counted, never returned silently.
TEST_F(ModelCommands, ExtrapolationIsFlagged) {
  std::ofstream(dir_ / "q.csv") << "id,q1,q2,q3,q4,q5,q6\n"
                                << "1,-0.8627,-1.5000,1.2755,-1.4504,-0.1579,-0.8903\n"
                                << "2,-0.8627,-1.5000,1.2755,-1.4504,-0.1579,3.0\n";
  ASSERT_EQ(Run({"predict", "--model", model_, "--joints", (dir_ / "q.csv").string(), "--out",
                 (dir_ / "p.csv").string()}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("(1 extrapolating)"), std::string::npos) << out_.str();
  const std::string p = Slurp(dir_ / "p.csv");
  EXPECT_NE(p.find(",extrapolation\n"), std::string::npos);
  const std::string first = p.substr(p.find("\n1,"), p.find("\n2,") - p.find("\n1,"));
  const std::string second = p.substr(p.find("\n2,"));
  EXPECT_EQ(first.back(), ',') << first;  // empty flag
  EXPECT_NE(second.find("\"q6 3 > "), std::string::npos) << second;
  // A wider margin accepts its range; it is still far from every training pose (joint space
  // distance), until the far ratio is widened too.
  ASSERT_EQ(Run({"predict", "--model", model_, "--joints", (dir_ / "q.csv").string(), "--out",
                 (dir_ / "p2.csv").string(), "--joint-margin", "5"}),
            0);
  EXPECT_NE(out_.str().find("(1 extrapolating)"), std::string::npos) << out_.str();
  EXPECT_NE(Slurp(dir_ / "p2.csv").find("nearest training pose"), std::string::npos);
  ASSERT_EQ(Run({"predict", "--model", model_, "--joints", (dir_ / "q.csv").string(), "--out",
                 (dir_ / "p3.csv").string(), "--joint-margin", "5", "--set",
                 "extrapolation.far_ratio=1000"}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("(0 extrapolating)"), std::string::npos) << out_.str();
  // GPR: a predictive std-dev above --max-std is flagged too.
  std::ofstream(dir_ / "gpr.yaml")
      << "data: {train: " << IDCAL_SOURCE_DIR << "/data/ur10/ur10_laser_tracker.csv}\n"
      << "calibration: {model: mdh}\ndiffusion: {enabled: false}\n"
      << "learners: [{name: gpr, n_restarts: 0}]\n";
  const std::string gpr = (dir_ / "gpr_model").string();
  ASSERT_EQ(Run({"fit", (dir_ / "gpr.yaml").string(), "--out", gpr}), 0) << err_.str();
  ASSERT_EQ(Run({"predict", "--model", gpr, "--joints", (dir_ / "q.csv").string(), "--out",
                 (dir_ / "g.csv").string(), "--max-std", "1e-6"}),
            0);
  EXPECT_NE(out_.str().find("(2 extrapolating)"), std::string::npos) << out_.str();
  EXPECT_NE(Slurp(dir_ / "g.csv").find("residual std"), std::string::npos);
  EXPECT_EQ(Run({"predict", "--model", gpr, "--joints", (dir_ / "q.csv").string(), "--out",
                 (dir_ / "g3.csv").string(), "--max-std", "-1"}),
            2);
  // The default limit is relative (half the training residual RMS): a huge ratio flags nothing,
  // a tiny one everything.
  ASSERT_EQ(Run({"predict", "--model", gpr, "--joints", (dir_ / "q.csv").string(), "--out",
                 (dir_ / "g4.csv").string(), "--joint-margin", "5", "--set",
                 "extrapolation.far_ratio=1000", "--set", "extrapolation.max_stddev_relative=1e6"}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("(0 extrapolating)"), std::string::npos) << out_.str();
  ASSERT_EQ(Run({"predict", "--model", gpr, "--joints", (dir_ / "q.csv").string(), "--out",
                 (dir_ / "g5.csv").string(), "--joint-margin", "5", "--set",
                 "extrapolation.far_ratio=1000", "--set", "extrapolation.max_stddev_relative=1e-9"}),
            0);
  EXPECT_NE(out_.str().find("(2 extrapolating)"), std::string::npos) << out_.str();
}

// A model with error terms: compensate works through the terms, calibration.yaml lists them with
// their units, and export refuses to drop them silently.
TEST_F(ModelCommands, ErrorTermsGoThroughCompensateAndExportSaysWhatItCannotCarry) {
  std::ofstream(dir_ / "terms.yaml")
      << "data: {train: " << IDCAL_SOURCE_DIR << "/data/ur10/ur10_laser_tracker.csv}\n"
      << "calibration: {model: mdh, terms: [{kind: compliance, joints: [2, 3]}]}\n"
      << "diffusion: {enabled: false}\nlearners: [{name: bayesian_ridge}]\n";
  const std::string model = (dir_ / "terms_model").string();
  ASSERT_EQ(Run({"fit", (dir_ / "terms.yaml").string(), "--out", model}), 0) << err_.str();
  const std::string calibration = Slurp(fs::path(model) / "calibration.yaml");
  EXPECT_NE(calibration.find("name: k2, unit: \"rad/(N m)\""), std::string::npos) << calibration;
  std::ofstream(dir_ / "q.csv") << "id,q1,q2,q3,q4,q5,q6\n"
                                << "7,-0.8627,-1.5000,1.2755,-1.4504,-0.1579,-0.8903\n";
  ASSERT_EQ(Run({"predict", "--model", model, "--joints", (dir_ / "q.csv").string(), "--out",
                 (dir_ / "p.csv").string()}),
            0)
      << err_.str();
  EXPECT_NE(CompensatePredicted(model).find(",ok,"), std::string::npos);
  EXPECT_NE(out_.str().find("largest orientation error"), std::string::npos) << out_.str();
  // Target orientations: a quaternion that is not a unit one names its line; orientations with
  // orientation free are refused.
  std::ofstream(dir_ / "tq.csv") << "id,x,y,z,qw,qx,qy,qz\n7,-669,234,914,1,1,0,0\n";
  EXPECT_EQ(Run({"compensate", "--model", model, "--targets", (dir_ / "tq.csv").string(), "--out",
                 (dir_ / "cq.csv").string()}),
            2);
  EXPECT_NE(err_.str().find("tq.csv:2: field 'qw'"), std::string::npos) << err_.str();
  std::ofstream(dir_ / "tr.csv") << "id,x,y,z,rx,ry,rz\n7,-669,234,914,0,0,0\n";
  EXPECT_EQ(Run({"compensate", "--model", model, "--targets", (dir_ / "tr.csv").string(), "--set",
                 "compensate.orientation=free", "--out", (dir_ / "cr.csv").string()}),
            2);
  EXPECT_NE(err_.str().find("compensate.orientation is free"), std::string::npos) << err_.str();
  EXPECT_EQ(Run({"export", "--model", model, "--format", "dh-table"}), 2);
  EXPECT_NE(err_.str().find("cannot carry the error terms (compliance(2,3)) and the learned "
                            "residual (bayesian_ridge)"),
            std::string::npos)
      << err_.str();
  ASSERT_EQ(Run({"export", "--model", model, "--format", "dh-table", "--geometric-only"}), 0)
      << err_.str();
  EXPECT_NE(out_.str().find("# mdh parameters of"), std::string::npos) << out_.str();
}

}  // namespace
}  // namespace idcal
