#include "idcal/evaluation/protocol.h"

#include <cmath>

#include <gtest/gtest.h>

#include "idcal/core/error.h"
#include "idcal/data/csv_reader.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/synthetic_robot.h"

namespace idcal {
namespace {

PoseDataset Ur10Data() {
  return ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
}

PipelineConfig FastConfig() {
  PipelineConfig config;
  config.calibration.model = "mdh";
  config.calibration.calibrator.compute_covariance = false;
  config.learner.name = "gbdt";
  config.learner.params = {{"n_estimators", 20LL}};
  config.diffusion.options.samples = 30;
  return config;
}

ValueLists Grid(const std::vector<std::pair<std::string, std::vector<ParamValue>>>& axes) {
  ValueLists grid;
  for (const auto& axis : axes) {
    std::vector<ConfigNode> values;
    for (const ParamValue& v : axis.second) values.push_back(ConfigNode::FromParam(v));
    grid.emplace_back(axis.first, values);
  }
  return grid;
}

TEST(Protocol, TestMeasurementsNeverReachTheFit) {
  const PoseDataset data = Ur10Data();
  const std::vector<TrainTestSplit> splits = RandomSplits(data.NumPoses(), 42, 3, 1);
  PoseDataset corrupted = data;
  // Corrupt the measurements of split 0's test poses: the leak-free predictions of those poses
  // must not move; the leaky ablation's must.
  for (int row : splits[0].test) corrupted.measured.row(row).array() += 50.0;
  const std::vector<TrainTestSplit> first = {splits[0]};
  ProtocolOptions options;
  options.num_threads = 1;
  const ProtocolResult clean = RunProtocol(data, first, FastConfig(), options);
  const ProtocolResult dirty = RunProtocol(corrupted, first, FastConfig(), options);
  EXPECT_EQ(clean.splits[0].prediction.compensated, dirty.splits[0].prediction.compensated);
  EXPECT_EQ(clean.splits[0].prediction.residual, dirty.splits[0].prediction.residual);
  options.leaky = true;
  const ProtocolResult leaky_clean = RunProtocol(data, first, FastConfig(), options);
  const ProtocolResult leaky_dirty = RunProtocol(corrupted, first, FastConfig(), options);
  EXPECT_TRUE(leaky_clean.leaky);
  EXPECT_NE(leaky_clean.splits[0].prediction.residual, leaky_dirty.splits[0].prediction.residual);
}

TEST(Protocol, ResultsDoNotDependOnTheThreadCount) {
  const PoseDataset data = Ur10Data();
  const std::vector<TrainTestSplit> splits = RandomSplits(data.NumPoses(), 42, 4, 2);
  ProtocolOptions one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  const ProtocolResult a = RunProtocol(data, splits, FastConfig(), one);
  const ProtocolResult b = RunProtocol(data, splits, FastConfig(), two);
  ASSERT_EQ(a.splits.size(), 4u);
  for (size_t s = 0; s < 4; ++s) {
    EXPECT_EQ(a.splits[s].prediction.compensated, b.splits[s].prediction.compensated);
    EXPECT_EQ(a.splits[s].test_ids, b.splits[s].test_ids);
    EXPECT_EQ(a.splits[s].training_rows, 42 + 30);
  }
  const JsonValue summary = SummarizeProtocol(a);
  EXPECT_EQ(summary.Find("splits")->AsInteger(), 4);
  EXPECT_NE(summary.Find("metrics")->Find("compensated_mean_mm"), nullptr);
  const PairedComparison same = CompareProtocols(a, b, "compensated_mean_mm");
  EXPECT_EQ(same.ties, 4);
}

TEST(Protocol, CompensationBeatsGeometryOnASmoothSyntheticResidual) {
  // A synthetic robot whose measurements carry a smooth joint-dependent error the geometric model
  // cannot represent: the learner must take most of it away on held-out poses.
  const auto model = CreateKinematicModel("mcpc", Ur10Geometry());
  SyntheticRobotOptions options;
  options.seed = 5;
  options.noise_mm = 0.01;
  options.joint_min = -2.0;
  options.joint_max = 2.0;
  SyntheticRobot robot = MakeSyntheticRobot(*model, options, 120);
  for (int i = 0; i < robot.data.NumPoses(); ++i) {
    const double q2 = robot.data.q(i, 1), q3 = robot.data.q(i, 2);
    robot.data.measured(i, 2) += 0.8 * std::sin(2.0 * q2) + 0.4 * std::cos(q3);
  }
  PipelineConfig config = FastConfig();
  config.learner.params = {{"n_estimators", 150LL}};
  config.diffusion.enabled = false;
  ProtocolOptions protocol;
  const ProtocolResult result =
      RunProtocol(robot.data, RandomSplits(robot.data.NumPoses(), 90, 3, 4), config, protocol);
  for (const SplitOutcome& s : result.splits) {
    EXPECT_LT(s.compensated.mean_mm, 0.6 * s.geometric.mean_mm);
    EXPECT_GT(s.residual.r2(2), 0.5);  // the z axis carries the injected error
  }
}

TEST(Protocol, PaperModeUsesTheResidualColumns) {
  const PoseDataset data = Ur10Data();
  PipelineConfig config = FastConfig();
  config.residuals = ResidualSource::kColumns;
  ProtocolOptions options;
  const std::vector<TrainTestSplit> splits = RandomSplits(data.NumPoses(), 42, 1, 3);
  const ProtocolResult result = RunProtocol(data, splits, config, options);
  const PoseDataset test = data.Subset(splits[0].test);
  EXPECT_EQ(result.splits[0].prediction.geometric, *test.calibrated);
  PoseDataset bare = data;
  bare.residual.reset();
  EXPECT_THROW(RunProtocol(bare, splits, config, options), InputError);
}

TEST(Tuning, KeysAreThePipelinesConfigKeys) {
  const PipelineConfig tuned = FastConfig().With(
      {{"learner.max_depth", 2LL}, {"diffusion.mu", 0.97}, {"diffusion.samples", 40LL},
       {"diffusion.membership", std::string("triangular")}, {"calibration.loss", std::string("huber:2")}});
  EXPECT_EQ(std::get<long long>(*tuned.learner.params.Find("max_depth")), 2);
  EXPECT_EQ(tuned.learner.params.Find("n_estimators") != nullptr, true);  // others kept
  EXPECT_EQ(tuned.diffusion.options.mu, std::vector<double>{0.97});
  EXPECT_EQ(tuned.diffusion.options.samples, 40);
  EXPECT_EQ(tuned.diffusion.options.membership, "triangular");
  EXPECT_EQ(tuned.calibration.calibrator.loss.kind, LossKind::kHuber);
  EXPECT_FALSE(tuned.SameGeometry(FastConfig()));
  EXPECT_TRUE(FastConfig().With({{"learner.max_depth", 2LL}}).SameGeometry(FastConfig()));
  // Unknown keys and values their declaration rejects are errors naming the key.
  const auto expect_error = [](const ParamMap& setting, const std::string& fragment) {
    try {
      FastConfig().With(setting);
      ADD_FAILURE() << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error({{"max_depth", 2LL}}, "unknown key 'max_depth'");
  expect_error({{"diffusion.samples", 40.5}}, "expected an integer");
  expect_error({{"diffusion.mu", 1.5}}, "(0, 1)");
  expect_error({{"learner.max_depth", -2LL}}, "max_depth");
  expect_error({{"learner.nonsense", 1LL}}, "unknown parameter(s) nonsense");
}

TEST(Tuning, GridPicksOnInnerFoldsJointlyAndPerAxis) {
  const PoseDataset data = Ur10Data();
  const PoseDataset train = data.Subset(RandomSplits(data.NumPoses(), 42, 1, 9)[0].train);
  TuningOptions tuning;
  tuning.method = TuningMethod::kGrid;
  tuning.inner_folds = 3;
  tuning.grid = Grid({{"learner.max_depth", {1LL, 3LL}}, {"learner.learning_rate", {0.05, 0.2}}});
  const TunedPipeline joint = TunePipeline(FastConfig(), tuning, train, 1);
  ASSERT_TRUE(joint.summary.HasBest());
  EXPECT_EQ(joint.summary.evaluations.size(), 4u);
  EXPECT_TRUE(joint.config.learner.params.Has("max_depth"));
  // Deterministic for a seed.
  const TunedPipeline again = TunePipeline(FastConfig(), tuning, train, 1);
  EXPECT_EQ(again.summary.best_score, joint.summary.best_score);
  tuning.per_axis = true;
  const TunedPipeline per_axis = TunePipeline(FastConfig(), tuning, train, 1);
  ASSERT_EQ(per_axis.axis_best.size(), 3u);
  ASSERT_EQ(per_axis.config.axis_params.size(), 3u);
  EXPECT_TRUE(per_axis.config.axis_params[0].Has("learning_rate"));
  // The per-axis configuration trains and predicts.
  const FittedPipeline fitted = FittedPipeline::Fit(per_axis.config, train);
  EXPECT_TRUE(fitted.Predict(data.Subset({0, 1})).compensated.allFinite());
}

TEST(Tuning, NloptSearchesDiffusionAndLearnerJointly) {
  const PoseDataset data = Ur10Data();
  const PoseDataset train = data.Subset(RandomSplits(data.NumPoses(), 42, 1, 9)[0].train);
  TuningOptions tuning;
  tuning.method = TuningMethod::kNlopt;
  tuning.inner_folds = 3;
  tuning.space = {{"learner.learning_rate", SearchDimension::Kind::kContinuous, 0.02, 0.3, true, {}},
                  {"diffusion.samples", SearchDimension::Kind::kInteger, 0, 84, false, {}},
                  {"diffusion.membership", SearchDimension::Kind::kChoice, 0, 0, false,
                   {"normal", "triangular"}}};
  tuning.nlopt.algorithm = "GN_DIRECT_L";
  tuning.nlopt.max_evaluations = 12;
  const TunedPipeline tuned = TunePipeline(FastConfig(), tuning, train, 2);
  ASSERT_TRUE(tuned.summary.HasBest());
  EXPECT_LE(tuned.summary.evaluations.size(), 12u);
  EXPECT_TRUE(tuned.config.learner.params.Has("learning_rate"));
  // A geometry key in the space re-calibrates the inner folds for each point.
  tuning.space = {{"calibration.loss", SearchDimension::Kind::kChoice, 0, 0, false,
                   {"none", "huber:1"}}};
  tuning.nlopt.max_evaluations = 4;
  const TunedPipeline loss = TunePipeline(FastConfig(), tuning, train, 2);
  ASSERT_TRUE(loss.summary.HasBest());
  for (const TuningEvaluation& e : loss.summary.evaluations) EXPECT_TRUE(e.ok) << e.error;
}

TEST(Protocol, TunedProtocolRecordsTheChoicePerSplit) {
  const PoseDataset data = Ur10Data();
  ProtocolOptions options;
  options.tuning.method = TuningMethod::kGrid;
  options.tuning.inner_folds = 3;
  options.tuning.grid = Grid({{"learner.max_depth", {1LL, 2LL}}});
  const ProtocolResult result =
      RunProtocol(data, RandomSplits(data.NumPoses(), 42, 2, 5), FastConfig(), options);
  for (const SplitOutcome& s : result.splits) EXPECT_TRUE(s.tuned.Has("learner.max_depth"));
  options.leaky = true;
  EXPECT_THROW(RunProtocol(data, RandomSplits(data.NumPoses(), 42, 2, 5), FastConfig(), options),
               InputError);
}

}  // namespace
}  // namespace idcal

namespace idcal {
namespace {

TEST(Protocol, PrecomputedGeometriesGiveTheSameResults) {
  const PoseDataset data = Ur10Data();
  const std::vector<TrainTestSplit> splits = RandomSplits(data.NumPoses(), 42, 3, 8);
  ProtocolOptions plain;
  const ProtocolResult a = RunProtocol(data, splits, FastConfig(), plain);
  const std::vector<GeometricFit> geometries = FitSplitGeometries(data, splits, FastConfig(), 2);
  ProtocolOptions cached = plain;
  cached.geometries = &geometries;
  const ProtocolResult b = RunProtocol(data, splits, FastConfig(), cached);
  for (size_t s = 0; s < splits.size(); ++s) {
    EXPECT_EQ(a.splits[s].prediction.compensated, b.splits[s].prediction.compensated);
  }
  const std::vector<GeometricFit> wrong(2);
  cached.geometries = &wrong;
  EXPECT_THROW(RunProtocol(data, splits, FastConfig(), cached), std::invalid_argument);
}

}  // namespace
}  // namespace idcal
