#include "idcal/pipeline/learner_stage.h"

#include <gtest/gtest.h>

#include "idcal/core/error.h"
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

}  // namespace
}  // namespace idcal
