// The learning-curve study: the splits study repeated at each training-set size of
// learning_curve.train_sizes on one fixed test set (or a test set drawn per repeat with
// resample_test), the training poses chosen at random or by a pose-selection rule from the pool.
#include <algorithm>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "idcal/calibration/campaign_selection.h"
#include "idcal/calibration/geometric_fit.h"
#include "idcal/calibration/pose_selection.h"
#include "idcal/core/error.h"
#include "idcal/core/random.h"
#include "idcal/data/split.h"
#include "study.h"

namespace idcal {
namespace internal {
namespace {

// The rows of data not in `test` (the pool), in order.
std::vector<int> PoolOf(int num_poses, const std::vector<int>& test) {
  std::vector<int> pool;
  for (int i = 0, t = 0; i < num_poses; ++i) {
    if (t < static_cast<int>(test.size()) && test[t] == i) {
      ++t;
    } else {
      pool.push_back(i);
    }
  }
  return pool;
}

// `count` of the rows `remaining` chosen by `rule` (not random) for the model at `params`, the
// rows `measured` already measured and `pool` the workspace; `residual_std` the pipeline rule's
// residual std-dev. Returns rows of data.
std::vector<int> ChooseRows(const ExperimentConfig& config, const PoseDataset& data,
                            const std::string& rule, const KinematicModel& model,
                            const Eigen::VectorXd& params, const std::vector<int>& remaining,
                            const std::vector<int>& measured, const std::vector<int>& pool,
                            int count, double residual_std) {
  const Eigen::MatrixXd candidates = data.q(remaining, Eigen::all);
  const Eigen::MatrixXd kept = measured.empty() ? Eigen::MatrixXd(0, data.NumJoints())
                                                : Eigen::MatrixXd(data.q(measured, Eigen::all));
  std::vector<int> chosen;
  if (rule == "pipeline") {
    PipelineSelectionOptions options;
    options.count = count;
    options.noise_mm = config.learning_curve.noise_mm;
    options.residual_std_mm = residual_std;
    options.length_scale = config.learning_curve.length_scale;
    chosen = SelectPosesForPipeline(model, params, candidates, kept, data.q(pool, Eigen::all),
                                    options)
                 .chosen;
  } else {
    PoseSelectionOptions options;
    NameToEnum(PoseCriterionNames(), rule, &options.criterion);
    options.count = count;
    chosen = SelectPoses(model, params, candidates, kept, options).chosen;
  }
  std::vector<int> rows;
  for (int c : chosen) rows.push_back(remaining[c]);
  return rows;
}

// A campaign (learning_curve.campaign) from one split: its training rows (train_sizes[0], drawn
// at random) are measured first; each later size adds its difference from the rows not yet
// measured, by `rule` with the geometry fitted on the rows measured so far (random: drawn with
// `seed`). The training rows of every size, sorted.
std::vector<std::vector<int>> CampaignTrainingSets(const ExperimentConfig& config,
                                                   const PoseDataset& data, const std::string& rule,
                                                   const TrainTestSplit& first, uint64_t seed) {
  const std::vector<int>& sizes = config.learning_curve.train_sizes;
  const std::vector<int> pool = PoolOf(data.NumPoses(), first.test);
  std::vector<int> measured = first.train;
  std::vector<std::vector<int>> sets = {measured};
  std::sort(sets.back().begin(), sets.back().end());
  Rng rng(seed);
  const PipelineConfig pipeline = SplitPipeline(config, 0, -1);
  for (size_t k = 1; k < sizes.size(); ++k) {
    const int add = sizes[k] - sizes[k - 1];
    std::vector<int> remaining;
    std::set_difference(pool.begin(), pool.end(), sets.back().begin(), sets.back().end(),
                        std::back_inserter(remaining));
    std::vector<int> rows;
    if (rule == "random") {
      const std::vector<int> order = rng.Permutation(static_cast<int>(remaining.size()));
      for (int i = 0; i < add; ++i) rows.push_back(remaining[order[i]]);
    } else {
      const PoseDataset so_far = data.Subset(measured);
      const GeometricFit fit = GeometricFit::Fit(pipeline.Geometry(), so_far);
      GeometryOptions nominal = pipeline.calibration;
      if (nominal.IsNominal()) nominal.model = "dh";
      const std::unique_ptr<KinematicModel> fallback =
          fit.model() == nullptr ? nominal.CreateModel() : nullptr;
      const KinematicModel& model = fit.model() != nullptr ? *fit.model() : *fallback;
      const Eigen::VectorXd params =
          fit.model() != nullptr ? fit.parameters() : model.NominalParameters();
      rows = ChooseRows(config, data, rule, model, params, remaining, measured, pool, add,
                        ResidualStdBeyondNoise(fit, so_far, config.learning_curve.noise_mm));
    }
    measured.insert(measured.end(), rows.begin(), rows.end());
    sets.push_back(measured);
    std::sort(sets.back().begin(), sets.back().end());
  }
  return sets;
}

// A learning curve's rule other than random: each split's training poses become the
// split.train_size poses the criterion picks from its pool (every pose not tested on), by their
// joint angles alone, for the first model at its nominal parameters.
void ChooseTrainingPoses(const ExperimentConfig& config, const PoseDataset& data,
                         const std::string& rule, std::vector<TrainTestSplit>* splits) {
  GeometryOptions geometry = config.Pipeline(0, -1).calibration;
  if (geometry.IsNominal()) geometry.model = "dh";
  const std::unique_ptr<KinematicModel> model = geometry.CreateModel();
  std::map<std::vector<int>, std::vector<int>> chosen_for_pool;  // deterministic: pools repeat
  for (TrainTestSplit& split : *splits) {
    const std::vector<int> pool = PoolOf(data.NumPoses(), split.test);
    auto it = chosen_for_pool.find(pool);
    if (it == chosen_for_pool.end()) {
      std::vector<int> train =
          ChooseRows(config, data, rule, *model, model->NominalParameters(), pool, {}, pool,
                     static_cast<int>(split.train.size()), config.learning_curve.residual_std_mm);
      std::sort(train.begin(), train.end());
      it = chosen_for_pool.emplace(pool, train).first;
    }
    split.train = it->second;
  }
}

class LearningCurveStudy final : public Study {
 public:
  StudyKind kind() const override { return StudyKind::kLearningCurve; }

  void Validate(const ExperimentConfig& config) const override {
    const char* key = "learning_curve.train_sizes";
    const bool fixed_file = !config.data.test.empty();
    if (!fixed_file &&
        (config.split.kind != SplitKind::kRepeatedRandom || config.split.test_size <= 0)) {
      config.Fail(key, "a learning curve needs one fixed test set: data.test (a file), or "
                       "split.kind repeated_random with split.test_size > 0");
    }
    if (fixed_file && config.learning_curve.resample_test) {
      config.Fail("learning_curve.resample_test", "the test set is data.test: nothing to resample");
    }
    if (!config.ablation.axes.empty()) config.Fail(key, "a learning curve does not combine with an ablation");
    if (config.learning_curve.campaign) {
      const std::vector<int>& sizes = config.learning_curve.train_sizes;
      for (size_t k = 1; k < sizes.size(); ++k) {
        if (sizes[k] <= sizes[k - 1]) {
          config.Fail(key, "a campaign's sizes must increase (each round adds poses to the "
                           "measured ones)");
        }
      }
    }
  }

  // The splits of each training-set size, checked now.
  void Prepare(const ExperimentConfig& config, const StudyInputs& in) override {
    points_.clear();
    if (config.learning_curve.campaign) {
      PrepareCampaign(config, in);
      return;
    }
    for (const std::string& rule : config.learning_curve.selection) {
      for (int size : config.learning_curve.train_sizes) {
        Point point{config, in, rule};
        point.config.split.train_size = size;
        point.inputs.splits = SplitsOfSize(config, in, size);
        if (rule != "random") ChooseTrainingPoses(config, in.data, rule, &point.inputs.splits);
        points_.push_back(std::move(point));
      }
    }
    CheckPoints(config, in);
  }

  // A campaign per rule and repeat from the first size's random splits (the same start for
  // every rule), each later size by the rule with what the earlier rounds measured.
  void PrepareCampaign(const ExperimentConfig& config, const StudyInputs& in) {
    const std::vector<int>& sizes = config.learning_curve.train_sizes;
    const std::vector<TrainTestSplit> first = SplitsOfSize(config, in, sizes[0]);
    if (sizes.back() > in.data.NumPoses() - static_cast<int>(first[0].test.size())) {
      config.Fail("learning_curve.train_sizes",
                  "the last size is larger than the pool (" + config.data.train + " has " +
                      std::to_string(in.data.NumPoses()) + " poses)");
    }
    for (const std::string& rule : config.learning_curve.selection) {
      std::vector<std::vector<std::vector<int>>> sets;  // [split][size]
      for (size_t s = 0; s < first.size(); ++s) {
        try {
          sets.push_back(CampaignTrainingSets(config, in.data, rule, first[s],
                                              config.seed * 1000003ULL + s));
        } catch (const InputError& e) {
          config.Fail("learning_curve.train_sizes", "campaign " + rule + ", repeat " +
                                                        std::to_string(s) + ": " + e.what());
        }
      }
      for (size_t k = 0; k < sizes.size(); ++k) {
        Point point{config, in, rule};
        point.config.split.train_size = sizes[k];
        point.inputs.splits = first;
        for (size_t s = 0; s < sets.size(); ++s) point.inputs.splits[s].train = sets[s][k];
        points_.push_back(std::move(point));
      }
    }
    CheckPoints(config, in);
  }

  // The splits of one training-set size: from data.train with the whole of data.test tested,
  // or random splits of data.train with split.test_size test poses (drawn per repeat with
  // resample_test). A size the data cannot give fails at learning_curve.train_sizes.
  static std::vector<TrainTestSplit> SplitsOfSize(const ExperimentConfig& config,
                                                  const StudyInputs& in, int size) {
    std::vector<TrainTestSplit> splits;
    try {
      if (!config.data.test.empty()) {
        splits = RandomSplits(in.num_train, size, config.split.repeats, config.seed);
        for (TrainTestSplit& split : splits) {
          split.test.clear();
          for (int i = in.num_train; i < in.data.NumPoses(); ++i) split.test.push_back(i);
        }
      } else if (config.learning_curve.resample_test) {
        splits = ResampledTestSplits(in.data.NumPoses(), size, config.split.test_size,
                                     config.split.repeats, config.seed);
      } else {
        SplitOptions options = config.split;
        options.train_size = size;
        splits = MakeSplits(options, in.data.NumPoses());
      }
    } catch (const std::exception& e) {
      config.Fail("learning_curve.train_sizes",
                  std::string(e.what()) + " (" + config.data.train + " has " +
                      std::to_string(in.data.NumPoses()) + " poses)");
    }
    return splits;
  }

  void CheckPoints(const ExperimentConfig& config, const StudyInputs& in) {
    std::vector<const std::vector<TrainTestSplit>*> split_sets = {&in.splits};
    for (const Point& point : points_) split_sets.push_back(&point.inputs.splits);
    CheckDiffusionSamples(config, split_sets);
  }

  // Each point as the splits study; the last size gives the main tables.
  void Run(StudyContext* context, ExperimentResults* results) override {
    results->num_splits = static_cast<int>(points_.back().inputs.splits.size());
    for (size_t p = 0; p < points_.size(); ++p) {
      const bool last = p + 1 == points_.size();
      if (context->progress != nullptr) {
        *context->progress << "learning curve: " << points_[p].config.split.train_size
                           << " training poses, " << points_[p].selection << " (" << p + 1 << "/"
                           << points_.size() << ")\n";
      }
      ExperimentResults point;
      EvaluateSplits(points_[p].config, points_[p].inputs, last, context->protocol, &point,
                     &context->first_geometries);
      results->learning_curve.push_back({points_[p].config.split.train_size,
                                         points_[p].selection, point.models, point.variants});
      if (last) {
        results->models = point.models;
        results->variants = point.variants;
      }
    }
  }

  std::string Write(const ExperimentResults& results, RunDirectory* run) const override {
    WriteSplitsTables(results, run);
    return WriteLearningCurveTables(results, run);
  }

 private:
  struct Point {
    ExperimentConfig config;
    StudyInputs inputs;
    std::string selection;
  };
  std::vector<Point> points_;
};

}  // namespace

std::unique_ptr<Study> MakeLearningCurveStudy() { return std::make_unique<LearningCurveStudy>(); }

}  // namespace internal
}  // namespace idcal
