#include "idcal/pipeline/learner_stage.h"

#include <gtest/gtest.h>

#include "idcal/core/error.h"
#include "idcal/kinematics/error_terms.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/robot_geometry.h"
#include "idcal/kinematics/synthetic_robot.h"
#include "idcal/data/split.h"
#include "idcal/evaluation/protocol.h"
#include "idcal/pipeline/fitted_pipeline.h"
#include "pipeline_fixtures.h"

namespace idcal {
namespace {

PoseDataset Ur10Data() { return testing_util::Ur10Poses(); }

PipelineConfig FastConfig() {
  PipelineConfig config = testing_util::FastPipelineConfig();
  config.seed = 3;
  return config;
}

struct Part {
  Eigen::MatrixXd X, Y;
};

Part Training(const PipelineConfig& config, const PoseDataset& train) {
  const GeometricFit geometry = GeometricFit::Fit(config.Geometry(), train);
  return {LearnerStage::Features(config, train), geometry.Residuals(train)};
}

// The set ID-DE makes of (X, Y) with the configuration's options and seed.
EnhancedSet OwnSet(const PipelineConfig& config, const Part& part) {
  DiffusionOptions options = config.diffusion.options;
  options.seed = config.seed;
  return EnhanceTrainingSet(part.X, part.Y, options);
}

TEST(LearnerStage, TrainsOnTheRealRowsThenTheVirtualRowsOfItsSet) {
  const PoseDataset data = Ur10Data();
  const PipelineConfig config = FastConfig();
  const Part part = Training(config, data.Subset(RandomSplits(data.NumPoses(), 42, 1, 5)[0].train));
  const LearnerStage own = LearnerStage::Fit(config, part.X, part.Y);
  EXPECT_EQ(own.training_rows(), 42 + 30);
  // Passing the set the stage would make itself is the same fit, bit for bit.
  const EnhancedSet set = OwnSet(config, part);
  const LearnerStage passed = LearnerStage::Fit(config, part.X, part.Y, &set);
  EXPECT_EQ(passed.training_rows(), own.training_rows());
  EXPECT_EQ(passed.Predict(part.X), own.Predict(part.X));
  // The same as training the learner by hand on the enhanced rows with their weights.
  std::unique_ptr<Regressor> by_hand = LearnerStage::MakeLearner(config);
  by_hand->Train(set.X, set.Y, set.weights);
  EXPECT_EQ(by_hand->Predict(part.X), own.Predict(part.X));
  // Another set changes the fit; a set is ignored without ID-DE.
  PipelineConfig other_seed = config;
  other_seed.seed = 4;
  const EnhancedSet other = OwnSet(other_seed, part);
  EXPECT_NE(LearnerStage::Fit(config, part.X, part.Y, &other).Predict(part.X), own.Predict(part.X));
  PipelineConfig plain = config;
  plain.diffusion.enabled = false;
  const LearnerStage without = LearnerStage::Fit(plain, part.X, part.Y, &other);
  EXPECT_EQ(without.training_rows(), 42);
  std::unique_ptr<Regressor> unweighted = LearnerStage::MakeLearner(plain);
  unweighted->Train(part.X, part.Y);
  EXPECT_EQ(without.Predict(part.X), unweighted->Predict(part.X));
}

TEST(LearnerStage, WeightsOnlyWhenConfiguredAndSupported) {
  const PoseDataset data = Ur10Data();
  PipelineConfig config = FastConfig();
  config.diffusion.options.weights = false;
  const Part part = Training(config, data.Subset(RandomSplits(data.NumPoses(), 42, 1, 5)[0].train));
  const EnhancedSet set = OwnSet(config, part);
  std::unique_ptr<Regressor> by_hand = LearnerStage::MakeLearner(config);
  by_hand->Train(set.X, set.Y);
  EXPECT_EQ(LearnerStage::Fit(config, part.X, part.Y).Predict(part.X), by_hand->Predict(part.X));
}

TEST(LearnerStage, RefusesTooFewPosesAndMismatchedAxes) {
  const PipelineConfig config = FastConfig();
  const Eigen::MatrixXd X = Eigen::MatrixXd::Zero(1, 6), Y = Eigen::MatrixXd::Zero(1, 3);
  EXPECT_THROW(LearnerStage::Fit(config, X, Y), InputError);
  PipelineConfig per_axis = config;
  per_axis.axis_params = {config.learner.params, config.learner.params};
  EXPECT_THROW(LearnerStage::MakeLearner(per_axis, 3), InputError);
}

// The leaky ablation is the leak-free pipeline with two things swapped: the geometric fit made
// on every pose, and the ID-DE set made from every pose. Its split predictions are a
// FittedPipeline's with those two, bit for bit.
TEST(LearnerStage, LeakyAndCleanPathsDifferOnlyInGeometryAndSet) {
  const PoseDataset data = Ur10Data();
  const PipelineConfig config = FastConfig();
  const std::vector<TrainTestSplit> splits = {RandomSplits(data.NumPoses(), 42, 1, 7)[0]};
  const PoseDataset train = data.Subset(splits[0].train), test = data.Subset(splits[0].test);
  ProtocolOptions options;
  options.num_threads = 1;
  options.leaky = true;
  const ProtocolResult leaky = RunProtocol(data, splits, config, options);
  const GeometricFit everything = GeometricFit::Fit(config.Geometry(), data);
  DiffusionOptions diffusion = config.diffusion.options;
  diffusion.seed = config.seed;
  const EnhancedSet all_rows = EnhanceTrainingSet(LearnerStage::Features(config, data),
                                                  everything.Residuals(data), diffusion);
  const FittedPipeline by_hand =
      FittedPipeline::FitWithGeometry(config, train, everything, &all_rows);
  EXPECT_EQ(leaky.splits[0].prediction.compensated, by_hand.Predict(test).compensated);
  EXPECT_EQ(leaky.splits[0].training_rows, 42 + all_rows.NumRows() - all_rows.num_real);
  // And the clean path is the same call with the training part's own geometry and no set.
  options.leaky = false;
  const ProtocolResult clean = RunProtocol(data, splits, config, options);
  const FittedPipeline own = FittedPipeline::FitWithGeometry(
      config, train, GeometricFit::Fit(config.Geometry(), train), nullptr);
  EXPECT_EQ(clean.splits[0].prediction.compensated, own.Predict(test).compensated);
  EXPECT_NE(clean.splits[0].prediction.compensated, leaky.splits[0].prediction.compensated);
}

// stacking: auto keeps a learner whose inner CV beats the geometry alone (a smooth error the
// geometry cannot express: a twice-per-revolution error of joint 2) and drops one that fits
// noise (an exact geometry): the pipeline is then the geometry, its residual exactly 0, and the
// fitted configuration records keep or drop.
TEST(Stacking, AutoKeepsALearnerThatHelpsAndDropsOneThatFitsNoise) {
  const RobotGeometry robot = RobotPreset("ur10e");
  ErrorTermSpec gear;
  gear.kind = "harmonics";
  gear.joints = {2};
  gear.orders = {2};
  const auto make = [&](bool with_gear) {
    std::vector<std::unique_ptr<JointErrorTerm>> terms;
    if (with_gear) terms.push_back(CreateErrorTerm(gear, robot));
    return WithErrorTerms(CreateKinematicModel("mcpc", robot), std::move(terms));
  };
  PipelineConfig config;
  config.calibration.model = "mcpc";
  config.calibration.robot = "ur10e";
  config.calibration.calibrator.compute_covariance = false;
  config.diffusion.enabled = false;
  config.learner.name = "gbdt";
  config.learner.params = {{"n_estimators", 60LL}};
  config.learner.stacking = StackingMode::kAuto;
  const Eigen::MatrixXd q = RandomJointAngles(150, 6, -3.0, 3.0, 7);
  for (bool with_gear : {true, false}) {
    const auto truth = make(with_gear);
    Eigen::VectorXd params = truth->NominalParameters();
    if (with_gear) params.tail(2) << 2e-3, -1.5e-3;
    const PoseDataset data = MeasureSyntheticPoses(*truth, params, q, 0.02, 11);
    const FittedPipeline fitted = FittedPipeline::Fit(config, data);
    ASSERT_TRUE(fitted.stacking().evaluated);
    EXPECT_EQ(fitted.stacking().kept, with_gear)
        << fitted.stacking().cv_learner_mm << " vs " << fitted.stacking().cv_geometry_mm;
    EXPECT_EQ(fitted.config().learner.stacking,
              with_gear ? StackingMode::kKeep : StackingMode::kDrop);
    EXPECT_EQ(fitted.learner_stage().dropped(), !with_gear);
    const PipelinePrediction p = fitted.Predict(data);
    if (with_gear) {
      EXPECT_GT(p.residual.cwiseAbs().maxCoeff(), 0.1);
      EXPECT_LT(fitted.stacking().cv_learner_mm, 0.95 * fitted.stacking().cv_geometry_mm);
    } else {
      EXPECT_EQ(p.residual, Eigen::MatrixXd::Zero(data.NumPoses(), 3));
      EXPECT_EQ(p.compensated, p.geometric);
    }
    // The recorded decision is what the configuration fits again (a bundle): no second CV.
    const FittedPipeline again = FittedPipeline::Fit(fitted.config(), data);
    EXPECT_FALSE(again.stacking().evaluated);
    EXPECT_EQ(again.Predict(data).compensated, p.compensated);
  }
  // drop: the geometry alone, whatever the data.
  config.learner.stacking = StackingMode::kDrop;
  const PoseDataset data = MeasureSyntheticPoses(*make(false), make(false)->NominalParameters(), q, 0.02, 11);
  EXPECT_TRUE(FittedPipeline::Fit(config, data).learner_stage().dropped());
}

// learner.fade_rad: inside the training poses' joint ranges the residual is the learner's; a
// joint beyond its range by a share of fade_rad scales it down by that share; beyond fade_rad it
// is 0, and the compensated position is the geometry's.
TEST(Fade, TheResidualFadesToZeroOutsideTheTrainingRanges) {
  const PoseDataset data = Ur10Data();
  PipelineConfig config = FastConfig();
  config.diffusion.enabled = false;
  PipelineConfig faded = config;
  faded.learner.fade_rad = 0.2;
  const FittedPipeline plain = FittedPipeline::Fit(config, data);
  const FittedPipeline fading = FittedPipeline::Fit(faded, data);
  EXPECT_EQ(fading.Predict(data).residual, plain.Predict(data).residual);  // all inside
  const JointSupport& s = fading.support();
  PoseDataset beyond = data.Subset({0, 1, 2});
  beyond.q(0, 1) = s.max[1] + 0.05;  // a quarter of the way: factor 0.75
  beyond.q(1, 2) = s.min[2] - 0.3;   // beyond fade_rad: 0
  beyond.q(2, 0) = s.max[0] + 0.1;   // two joints, half each: 0.25
  beyond.q(2, 3) = s.max[3] + 0.1;
  const Eigen::MatrixXd raw = plain.Predict(beyond).residual;
  const PipelinePrediction p = fading.Predict(beyond);
  EXPECT_LT((p.residual.row(0) - 0.75 * raw.row(0)).norm(), 1e-12);
  EXPECT_EQ(p.residual.row(1).norm(), 0.0);
  EXPECT_EQ(p.compensated.row(1), p.geometric.row(1));
  EXPECT_LT((p.residual.row(2) - 0.25 * raw.row(2)).norm(), 1e-12);
  EXPECT_GT(raw.row(1).norm(), 0.0);
}

}  // namespace
}  // namespace idcal
