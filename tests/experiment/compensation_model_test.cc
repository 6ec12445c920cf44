#include "idcal/experiment/compensation_model.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "idcal/core/error.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/csv_reader.h"
#include "idcal/experiment/config_loader.h"

namespace idcal {
namespace {

namespace fs = std::filesystem;

class BundleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("idcal_bundle_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    data_ = ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
    std::vector<int> train(42);
    for (int i = 0; i < 42; ++i) train[i] = i;
    std::vector<int> test;
    for (int i = 42; i < 60; ++i) test.push_back(i);
    train_ = data_.Subset(train);
    test_ = data_.Subset(test);
  }
  void TearDown() override { fs::remove_all(dir_); }

  CompensationModel FitModel(const std::string& learner = "{name: gbdt, n_estimators: 50}") {
    const ExperimentConfig config = ParseExperimentConfig(
        "calibration: {model: mcpc}\ndiffusion: {samples: 30}\nlearners: [" + learner + "]\n",
        "inline.yaml");
    return CompensationModel::Fit(config, train_);
  }
  std::string SaveModel(const CompensationModel& model) {
    const std::string path = (dir_ / "model").string();
    RunDirectory run = RunDirectory::Create(path, false);
    model.Save(&run);
    run.Commit();
    return path;
  }
  static void Replace(const fs::path& file, const std::string& from, const std::string& to) {
    std::ifstream in(file);
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(file) << text;
  }

  fs::path dir_;
  PoseDataset data_, train_, test_;
};

TEST_F(BundleTest, SaveLoadPredictIsBitForBit) {
  for (const char* learner : {"{name: gbdt, n_estimators: 50}", "{name: svr}", "{name: gpr, n_restarts: 0}"}) {
    const CompensationModel model = FitModel(learner);
    const std::string path = SaveModel(model);
    const CompensationModel loaded = CompensationModel::Load(path);
    EXPECT_EQ(loaded.PredictCompensated(data_.q), model.PredictCompensated(data_.q)) << learner;
    const CompensationPrediction p = loaded.Predict(data_.q.row(3).transpose());
    EXPECT_EQ(p.compensated, p.calibrated + p.residual);
    EXPECT_EQ(p.has_stddev, std::string(learner).find("gpr") != std::string::npos);
    fs::remove_all(path);
  }
}

TEST_F(BundleTest, CorruptedOrTruncatedBundlesAreClearErrors) {
  const CompensationModel model = FitModel();
  const std::string path = SaveModel(model);
  const fs::path copy = dir_ / "copy";
  const auto fresh = [&] {
    fs::remove_all(copy);
    fs::copy(path, copy);
  };
  const auto expect_error = [&](const std::string& fragment) {
    try {
      CompensationModel::Load(copy.string());
      FAIL() << "expected an error containing " << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  fresh();
  Replace(copy / "bundle.yaml", "version: 1", "version: 7");
  expect_error("bundle version 7");
  fresh();
  Replace(copy / "bundle.yaml", "name: base_ty", "name: base_yy");
  expect_error("base_yy");
  fresh();
  {  // drop the last line of the training set
    std::ifstream in(copy / "training_set.csv");
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    text.erase(text.rfind('\n', text.size() - 2) + 1);
    std::ofstream(copy / "training_set.csv") << text;
  }
  expect_error("truncated");
  fresh();
  Replace(copy / "bundle.yaml", "learner:\n  name: gbdt", "learner:\n  name: gbdt\n  bogus: 1");
  CompensationModel::Load(copy.string());  // unknown extra keys in the learner map are ignored
  fresh();
  fs::remove(copy / "check.csv");
  expect_error("check.csv");
  fresh();
  {  // a changed identified parameter changes the predictions: the check catches it
    std::ifstream in(copy / "bundle.yaml");
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    const std::string key = "name: tool_x, value: ";
    const size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << text.substr(0, 800);
    const size_t end = text.find('}', at);
    text.replace(at + key.size(), end - at - key.size(), "0.5");
    std::ofstream(copy / "bundle.yaml") << text;
  }
  expect_error("re-fitted model predicts");
  EXPECT_THROW(CompensationModel::Load((dir_ / "nonexistent").string()), InputError);
}

TEST_F(BundleTest, CompensateReachesHeldOutMeasuredPositions) {
  const CompensationModel model = FitModel();
  int ok = 0;
  for (int i = 0; i < test_.NumPoses(); ++i) {
    const Eigen::Vector3d target = test_.measured.row(i).transpose();
    const Eigen::VectorXd commanded = test_.q.row(i).transpose();
    const CompensationResult r = model.Compensate(target, commanded);
    if (r.status != "ok") continue;
    ++ok;
    EXPECT_LE(r.error_mm, 1e-3);
    EXPECT_LE((model.Predict(r.q).compensated - target).norm(), 1e-3);
    // The correction is small: the robot lands within a few mm of the measured point already.
    const double dq = (r.q - commanded).cwiseAbs().maxCoeff();
    EXPECT_GT(dq, 0.0);
    EXPECT_LT(dq, 0.05);
    EXPECT_TRUE(r.nominal_target.allFinite());
  }
  EXPECT_GE(ok, 15) << "most held-out targets must be reached";
  const CompensationResult far = model.Compensate(Eigen::Vector3d(5000, 0, 0), test_.q.row(0).transpose());
  EXPECT_NE(far.status, "ok");
  EXPECT_EQ(model.SeedFor(model.Predict(train_.q.row(5).transpose()).calibrated), train_.q.row(5).transpose());
}

}  // namespace
}  // namespace idcal
