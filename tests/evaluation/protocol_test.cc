#include "idcal/evaluation/protocol.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idcal/core/config_node.h"
#include "idcal/core/error.h"
#include "idcal/data/csv_reader.h"
#include "idcal/data/split.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/synthetic_robot.h"
#include "pipeline_fixtures.h"
#include "idcal/pipeline/learner_stage.h"

namespace idcal {
namespace {

PoseDataset Ur10Data() { return testing_util::Ur10Poses(); }

PipelineConfig FastConfig() { return testing_util::FastPipelineConfig(); }

ValueLists Grid(const std::vector<std::pair<std::string, std::vector<ParamValue>>>& axes) {
  ValueLists grid;
  for (const auto& axis : axes) {
    std::vector<ConfigNode> values;
    for (const ParamValue& v : axis.second) values.push_back(ConfigNode::FromParam(v));
    grid.emplace_back(axis.first, values);
  }
  return grid;
}

// The inner-CV mean squared error per residual axis of `config` on `train`, recomputed here from
// the stages (what TunePipeline's objective must be): the folds KFoldSplits(n, folds, shuffled,
// seed); per fold the geometric stage fitted on the fold's training rows, the learner on their
// features and residuals, the MSE of its prediction of the held-out rows' residuals; the mean over
// the folds.
Eigen::VectorXd ReferenceInnerCvMse(const PipelineConfig& config, const PoseDataset& train,
                                    int folds, uint64_t seed) {
  const std::vector<TrainTestSplit> splits = KFoldSplits(train.NumPoses(), folds, true, seed);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(3);
  for (const TrainTestSplit& split : splits) {
    const PoseDataset fit = train.Subset(split.train), held_out = train.Subset(split.test);
    const GeometricFit geometry = GeometricFit::Fit(config.Geometry(), fit);
    const LearnerStage learner =
        LearnerStage::Fit(config, LearnerStage::Features(config, fit), geometry.Residuals(fit));
    const Eigen::MatrixXd error =
        geometry.Residuals(held_out) - learner.Predict(LearnerStage::Features(config, held_out));
    sum += error.array().square().colwise().mean().matrix().transpose();
  }
  return sum / static_cast<double>(splits.size());
}

void ExpectRelativelyNear(double actual, double expected, double tolerance,
                          const std::string& what) {
  EXPECT_LE(std::abs(actual - expected), tolerance * std::abs(expected))
      << what << ": " << actual << " against " << expected << " recomputed";
}

// The index of the least of `scores` among the successful evaluations (-1: none).
int ArgMin(const std::vector<double>& scores, const std::vector<TuningEvaluation>& evaluations) {
  int best = -1;
  for (size_t i = 0; i < scores.size(); ++i) {
    if (evaluations[i].ok && (best < 0 || scores[i] < scores[best])) best = static_cast<int>(i);
  }
  return best;
}

std::string Text(const ParamMap& params) {
  std::string out;
  for (const auto& item : params.values()) {
    out += (out.empty() ? "" : ", ") + item.first + "=" + ParamValueToString(item.second);
  }
  return "{" + out + "}";
}

// The whole effective configuration, for comparing two of them.
std::string Text(const PipelineConfig& config) { return ToJsonText(config.ToTree()); }

// The tuned configuration is the base with the best evaluation's setting applied, and
// that evaluation is the one of least score: best_index, best_params and best_score agree.
void ExpectTheBestPointIsApplied(const TunedPipeline& tuned, const PipelineConfig& base,
                                 const std::vector<double>& scores) {
  const std::vector<TuningEvaluation>& evaluations = tuned.summary.evaluations;
  const int best = ArgMin(scores, evaluations);
  ASSERT_GE(best, 0);
  double worst = scores[best];
  for (size_t i = 0; i < scores.size(); ++i) {
    if (evaluations[i].ok) worst = std::max(worst, scores[i]);
  }
  // Distinct scores: applying any other point than the best would be seen.
  EXPECT_GT(worst, scores[best] * (1 + 1e-6)) << "the search space does not discriminate";
  ASSERT_GE(tuned.summary.best_index, 0);
  ASSERT_LT(tuned.summary.best_index, static_cast<int>(evaluations.size()));
  const TuningEvaluation& chosen = evaluations[tuned.summary.best_index];
  EXPECT_TRUE(chosen.ok);
  EXPECT_EQ(scores[tuned.summary.best_index], scores[best])
      << "chose " << Text(chosen.params) << ", the least score is "
      << Text(evaluations[best].params);
  EXPECT_EQ(tuned.summary.best_score, evaluations[best].score);
  EXPECT_TRUE(tuned.summary.best_params == chosen.params)
      << "best_params " << Text(tuned.summary.best_params) << ", best_index's "
      << Text(chosen.params);
  EXPECT_TRUE(Text(tuned.config) == Text(base.With(evaluations[best].params)))
      << "the tuned configuration is not the base with " << Text(evaluations[best].params)
      << " (score " << scores[best] << ", the least) applied; tuned config:\n"
      << Text(tuned.config);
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

// Issue 33: the leaky ablation diffuses the split's training and test rows, not every row of a
// larger pool (a 1,387/1,386 split of Series A's 11,911 poses made its trees learn on 9,138 poses
// in neither part: more data, not the leak, and 10 times the cost). Precomputed leaky geometries
// give the same results.
TEST(Protocol, TheLeakyAblationUsesTheSplitsRowsOnly) {
  const PoseDataset data = Ur10Data();
  TrainTestSplit split;
  for (int i = 0; i < 20; ++i) split.train.push_back(2 * i);
  for (int i = 0; i < 10; ++i) split.test.push_back(2 * i + 1);
  const std::vector<TrainTestSplit> splits = {split};
  PipelineConfig config = FastConfig();
  config.diffusion.enabled = true;
  config.diffusion.options.samples = -1;
  config.diffusion.options.mu = {0.99};
  ProtocolOptions options;
  options.num_threads = 1;
  options.leaky = true;
  const ProtocolResult leaky = RunProtocol(data, splits, config, options);
  EXPECT_EQ(leaky.splits[0].training_rows, 20 + 2 * 30);  // the 20 real rows, 2 g of each of 30
  // Changing a pose outside both parts changes nothing.
  PoseDataset other = data;
  other.measured.row(59).array() += 50.0;
  const ProtocolResult same = RunProtocol(other, splits, config, options);
  EXPECT_EQ(leaky.splits[0].prediction.compensated, same.splits[0].prediction.compensated);
  const std::vector<GeometricFit> geometries = FitLeakyGeometries(data, splits, config, 1);
  options.leaky_geometries = &geometries;
  EXPECT_EQ(RunProtocol(data, splits, config, options).splits[0].prediction.compensated,
            leaky.splits[0].prediction.compensated);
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
  const std::vector<ParamMap> points = tuning.Grid().Points();
  ASSERT_EQ(points.size(), 4u);
  const TunedPipeline joint = TunePipeline(FastConfig(), tuning, train, 1);
  ASSERT_TRUE(joint.summary.HasBest());
  ASSERT_EQ(joint.summary.evaluations.size(), 4u);
  // Every grid point scored once, by its inner-CV MSE averaged over the axes.
  std::vector<double> scores;
  for (const TuningEvaluation& e : joint.summary.evaluations) {
    ASSERT_TRUE(e.ok) << e.error;
    EXPECT_EQ(std::count(points.begin(), points.end(), e.params), 1) << Text(e.params);
    scores.push_back(ReferenceInnerCvMse(FastConfig().With(e.params), train, 3, 1).mean());
    ExpectRelativelyNear(e.score, scores.back(), 1e-9, "score of " + Text(e.params));
  }
  ExpectTheBestPointIsApplied(joint, FastConfig(), scores);
  const ParamMap& best =
      joint.summary.evaluations[ArgMin(scores, joint.summary.evaluations)].params;
  for (const char* key : {"max_depth", "learning_rate"}) {
    ASSERT_TRUE(joint.config.learner.params.Has(key)) << key;
    EXPECT_TRUE(*joint.config.learner.params.Find(key) == *best.Find(std::string("learner.") + key))
        << key << " = " << ParamValueToString(*joint.config.learner.params.Find(key))
        << ", the best point has " << Text(best);
  }
  EXPECT_TRUE(*joint.config.learner.params.Find("n_estimators") == ParamValue(20LL));  // kept
  // Deterministic for a seed.
  const TunedPipeline again = TunePipeline(FastConfig(), tuning, train, 1);
  EXPECT_EQ(again.summary.best_score, joint.summary.best_score);

  // Per axis: one CV run per point, each axis takes the point of least inner-CV MSE on that axis.
  tuning.per_axis = true;
  const TunedPipeline per_axis = TunePipeline(FastConfig(), tuning, train, 1);
  ASSERT_EQ(per_axis.summary.evaluations.size(), 4u);
  ASSERT_EQ(per_axis.axis_best.size(), 3u);
  ASSERT_EQ(per_axis.config.axis_params.size(), 3u);
  std::vector<Eigen::VectorXd> axis_mse;
  std::vector<double> mean_mse;
  for (const TuningEvaluation& e : per_axis.summary.evaluations) {
    ASSERT_TRUE(e.ok) << e.error;
    axis_mse.push_back(ReferenceInnerCvMse(FastConfig().With(e.params), train, 3, 1));
    mean_mse.push_back(axis_mse.back().mean());
    ExpectRelativelyNear(e.score, mean_mse.back(), 1e-9,
                         "per-axis run, score of " + Text(e.params));
  }
  // The joint log of the same grid: its best is the joint best.
  EXPECT_TRUE(per_axis.summary.best_params == joint.summary.best_params)
      << Text(per_axis.summary.best_params) << " against " << Text(joint.summary.best_params);
  EXPECT_EQ(per_axis.summary.best_score, mean_mse[ArgMin(mean_mse, per_axis.summary.evaluations)]);
  for (int k = 0; k < 3; ++k) {
    std::vector<double> on_axis;
    for (const Eigen::VectorXd& mse : axis_mse) on_axis.push_back(mse(k));
    const int best_k = ArgMin(on_axis, per_axis.summary.evaluations);
    ASSERT_GE(best_k, 0);
    EXPECT_GT(*std::max_element(on_axis.begin(), on_axis.end()), on_axis[best_k] * (1 + 1e-6))
        << "axis " << k << " does not discriminate";
    const ParamMap& expected = per_axis.summary.evaluations[best_k].params;
    EXPECT_TRUE(per_axis.axis_best[k] == expected)
        << "axis " << k << " chose " << Text(per_axis.axis_best[k]) << ", least MSE "
        << on_axis[best_k] << " at " << Text(expected);
    // The axis's learner: the base parameters with the chosen point's (prefix stripped).
    ParamMap merged = FastConfig().learner.params;
    for (const auto& item : expected.values()) {
      merged.Set(item.first.substr(std::string("learner.").size()), item.second);
    }
    EXPECT_TRUE(per_axis.config.axis_params[k] == merged)
        << "axis " << k << ": " << Text(per_axis.config.axis_params[k]) << " against "
        << Text(merged);
  }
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
  // Each evaluation's score is the inner-CV MSE of its setting; the least one is applied.
  std::vector<double> scores;
  int ok = 0;
  for (const TuningEvaluation& e : tuned.summary.evaluations) {
    scores.push_back(e.ok ? ReferenceInnerCvMse(FastConfig().With(e.params), train, 3, 2).mean()
                          : std::numeric_limits<double>::infinity());
    if (!e.ok) continue;
    ++ok;
    ExpectRelativelyNear(e.score, scores.back(), 1e-9, "score of " + Text(e.params));
  }
  ASSERT_GE(ok, 2);
  ExpectTheBestPointIsApplied(tuned, FastConfig(), scores);
  const ParamMap& best =
      tuned.summary.evaluations[ArgMin(scores, tuned.summary.evaluations)].params;
  ASSERT_TRUE(tuned.config.learner.params.Has("learning_rate"));
  EXPECT_EQ(std::get<double>(*tuned.config.learner.params.Find("learning_rate")),
            std::get<double>(*best.Find("learner.learning_rate")));
  EXPECT_EQ(tuned.config.diffusion.options.samples,
            std::get<long long>(*best.Find("diffusion.samples")));
  EXPECT_EQ(tuned.config.diffusion.options.membership,
            std::get<std::string>(*best.Find("diffusion.membership")));
  // A geometry key in the space re-calibrates the inner folds for each point.
  tuning.space = {{"calibration.loss", SearchDimension::Kind::kChoice, 0, 0, false,
                   {"none", "huber:1"}}};
  tuning.nlopt.max_evaluations = 4;
  const TunedPipeline loss = TunePipeline(FastConfig(), tuning, train, 2);
  ASSERT_TRUE(loss.summary.HasBest());
  std::vector<double> loss_scores;
  for (const TuningEvaluation& e : loss.summary.evaluations) {
    ASSERT_TRUE(e.ok) << e.error;
    loss_scores.push_back(ReferenceInnerCvMse(FastConfig().With(e.params), train, 3, 2).mean());
    ExpectRelativelyNear(e.score, loss_scores.back(), 1e-9, "score of " + Text(e.params));
  }
  ExpectTheBestPointIsApplied(loss, FastConfig(), loss_scores);
  const ParamMap& best_loss =
      loss.summary.evaluations[ArgMin(loss_scores, loss.summary.evaluations)].params;
  EXPECT_EQ(loss.config.calibration.calibrator.loss.kind,
            FastConfig().With(best_loss).calibration.calibrator.loss.kind);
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
