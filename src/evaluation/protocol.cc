#include "idcal/core/stopwatch.h"
#include "idcal/evaluation/protocol.h"

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "idcal/core/error.h"
#include "idcal/core/parallel.h"
#include "idcal/pipeline/learner_stage.h"
#include "idcal/regression/regressor_factory.h"
#include "idcal/tuning/grid_search.h"

namespace idcal {
namespace {

// Inner-CV data of one training part: per fold, the features and the residual targets from a
// geometric stage fitted on that fold's training rows only.
struct InnerFold {
  Eigen::MatrixXd X_train, Y_train, X_val, Y_val;
};

struct InnerSplit {
  PoseDataset train, validation;
};

std::vector<InnerSplit> MakeInnerSplits(const PoseDataset& train, int folds, CvRule rule,
                                        uint64_t seed) {
  std::vector<InnerSplit> out;
  for (const TrainTestSplit& split : CvFolds(train, folds, rule, seed, "tuning.cv")) {
    out.push_back({train.Subset(split.train), train.Subset(split.test)});
  }
  return out;
}

std::vector<InnerFold> MakeInnerFolds(const PipelineConfig& config,
                                      const std::vector<InnerSplit>& splits) {
  std::vector<InnerFold> out;
  for (const InnerSplit& split : splits) {
    const GeometricFit geometry = GeometricFit::Fit(config.Geometry(), split.train);
    out.push_back({LearnerStage::Features(config, split.train), geometry.Residuals(split.train),
                   LearnerStage::Features(config, split.validation),
                   geometry.Residuals(split.validation)});
  }
  return out;
}

// The inner folds of the settings a tuner tried that change the geometric stage (or the
// features), made once per distinct geometry: a grid over calibration.map.enabled x 24 learner
// settings fits 2 x 5 fold geometries, not 48 x 5.
class InnerFoldCache {
 public:
  explicit InnerFoldCache(const std::vector<InnerSplit>& splits) : splits_(splits) {}

  std::shared_ptr<const std::vector<InnerFold>> Get(const PipelineConfig& config) {
    PipelineConfig key_config = config;  // what the folds depend on
    key_config.learner = LearnerSpec();
    key_config.learner.features = config.learner.features;
    key_config.diffusion = DiffusionStage();
    key_config.axis_params.clear();
    const std::string key = ToJsonText(key_config.ToTree(), 0);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto it = folds_.find(key);
      if (it != folds_.end()) return it->second;
    }
    auto made = std::make_shared<const std::vector<InnerFold>>(MakeInnerFolds(config, splits_));
    std::lock_guard<std::mutex> lock(mutex_);
    return folds_.emplace(key, made).first->second;  // (a concurrent maker's copy is the same)
  }

 private:
  const std::vector<InnerSplit>& splits_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const std::vector<InnerFold>>> folds_;
};

// Inner-CV mean squared error per axis of `config` (the setting already applied); the folds are
// those of the base configuration, or (when the setting changes the geometric stage or the
// features) the cache's.
Eigen::VectorXd CrossValidatedMse(const PipelineConfig& base, const PipelineConfig& config,
                                  InnerFoldCache* cache, const std::vector<InnerFold>& base_folds) {
  std::shared_ptr<const std::vector<InnerFold>> own;
  const bool same = base.SameGeometry(config) && base.learner.features == config.learner.features;
  if (!same) own = cache->Get(config);
  const std::vector<InnerFold>& folds = same ? base_folds : *own;
  Eigen::VectorXd mse = Eigen::VectorXd::Zero(folds.front().Y_train.cols());
  for (const InnerFold& fold : folds) {
    const LearnerStage learner = LearnerStage::Fit(config, fold.X_train, fold.Y_train);
    const Eigen::MatrixXd error = fold.Y_val - learner.Predict(fold.X_val);
    mse += error.array().square().colwise().mean().matrix().transpose();
  }
  return mse / static_cast<double>(folds.size());
}

const std::string kLearnerPrefix = "learner.";

ParamMap StripLearnerPrefix(const ParamMap& params) {
  ParamMap out;
  for (const auto& item : params.values()) {
    if (item.first.rfind(kLearnerPrefix, 0) != 0) {
      throw InputError("tuning: per-axis tuning takes learner keys only, got '" + item.first + "'");
    }
    out.Set(item.first.substr(kLearnerPrefix.size()), item.second);
  }
  return out;
}

}  // namespace

const EnumNames<TuningMethod>& TuningMethodNames() {
  static const EnumNames<TuningMethod> names = {
      {TuningMethod::kNone, "none"}, {TuningMethod::kGrid, "grid"}, {TuningMethod::kNlopt, "nlopt"}};
  return names;
}

void TuningOptions::DeclareFields(FieldVisitor* v) {
  VisitEnum(v, Field("method", "tuning method"), TuningMethodNames(), &method);
  v->Visit(Field("per_axis", "grid only: each residual axis picks its own learner setting "
                             "(learner keys only)"),
           &per_axis);
  v->Visit(Field("inner_folds", "folds of the inner cross-validation").Range(2, 50), &inner_folds);
  VisitEnum(v, Field("cv", "how the inner folds are drawn: random, region (one region of joint "
                           "space held out per fold) or session (one fold per data.session)"),
            CvRuleNames(), &cv);
  v->Visit(Field("learners", "learners to tune, by label or learner name (empty = every "
                             "configured learner)")
               .Nullable(),
           &learners);
  v->Visit(Field("grid", "grid search: {tuned key: [values]}; a tuned key is a key of the "
                         "pipeline (learner.<parameter>, diffusion.mu, diffusion.samples, "
                         "diffusion.membership, calibration.loss, ...); every combination is "
                         "scored"),
           &grid);
  VisitSectionList(v, Field("space", "NLopt search space: a list of dimensions (keys below)"),
                   &space, std::function<std::string(const SearchDimension&)>(
                               [](const SearchDimension& d) { return d.Check(); }));
  nlopt.DeclareFields(v);
}

ParamGrid TuningOptions::Grid() const {
  ParamGrid out;
  for (const auto& axis : grid) {
    std::vector<ParamValue> values;
    for (const ConfigNode& node : axis.second) {
      ParamValue value;
      std::string error;
      if (!node.ToParam(&value, &error)) {
        throw InputError("tuning.grid." + axis.first + ": " + error);
      }
      values.push_back(value);
    }
    out.Add(axis.first, values);
  }
  return out;
}

TunedPipeline TunePipeline(const PipelineConfig& config, const TuningOptions& tuning,
                           const PoseDataset& train, uint64_t seed) {
  TunedPipeline out;
  out.config = config;
  if (tuning.method == TuningMethod::kNone) return out;
  const std::vector<InnerSplit> splits = MakeInnerSplits(train, tuning.inner_folds, tuning.cv, seed);
  const std::vector<InnerFold> folds = MakeInnerFolds(config, splits);
  InnerFoldCache cache(splits);
  const auto objective = [&](const ParamMap& p) {
    return CrossValidatedMse(config, config.With(p), &cache, folds).mean();
  };
  if (tuning.method == TuningMethod::kNlopt) {
    if (tuning.per_axis) throw InputError("tuning: per-axis tuning needs method grid");
    NloptTunerOptions nlopt = tuning.nlopt;
    nlopt.seed = seed;
    out.summary = NloptTune(tuning.Space(), objective, nlopt);
  } else if (!tuning.per_axis) {
    GridSearchOptions grid_options;
    grid_options.num_threads = tuning.num_threads;
    out.summary = GridSearch(tuning.Grid(), objective, grid_options);
  } else {
    // One CV run per point gives every axis's error; each axis then picks its own best.
    const std::vector<ParamMap> points = tuning.Grid().Points();
    if (points.empty()) throw InputError("tuning: the grid is empty");
    std::vector<Eigen::VectorXd> per_axis(points.size());
    std::vector<TuningEvaluation> evaluations(points.size());
    ParallelFor(static_cast<int>(points.size()), tuning.num_threads, [&](int i) {
      evaluations[i] = EvaluatePoint(
          points[i],
          [&](const ParamMap& p) {
            per_axis[i] = CrossValidatedMse(config, config.With(p), &cache, folds);
            return per_axis[i].mean();
          },
          "grid");
    });
    out.summary.method = "grid (per axis)";
    out.summary.evaluations = evaluations;
    const int axes = static_cast<int>(folds.front().Y_train.cols());
    for (int k = 0; k < axes; ++k) {
      int best = -1;
      for (size_t i = 0; i < points.size(); ++i) {
        if (evaluations[i].ok && (best < 0 || per_axis[i](k) < per_axis[best](k))) {
          best = static_cast<int>(i);
        }
      }
      if (best < 0) throw std::runtime_error("per-axis tuning: every grid point failed");
      out.axis_best.push_back(points[best]);
    }
    for (size_t i = 0; i < evaluations.size(); ++i) {
      if (evaluations[i].ok &&
          (out.summary.best_index < 0 || evaluations[i].score < out.summary.best_score)) {
        out.summary.best_index = static_cast<int>(i);
        out.summary.best_score = evaluations[i].score;
        out.summary.best_params = points[i];
      }
    }
    for (const ParamMap& best : out.axis_best) {
      ParamMap merged = config.learner.params;
      const ParamMap stripped = StripLearnerPrefix(best);
      for (const auto& item : stripped.values()) merged.Set(item.first, item.second);
      out.config.axis_params.push_back(merged);
    }
    return out;
  }
  if (!out.summary.HasBest()) {
    throw std::runtime_error("tuning: every evaluated setting failed (" + out.summary.message + ")");
  }
  out.config = config.With(out.summary.best_params);
  return out;
}

namespace {

// Every per-split metric: its name and where a split keeps it (one table for MetricNames and
// Values).
struct MetricEntry {
  const char* name;
  double (*value)(const SplitOutcome& s);
};

const std::vector<MetricEntry>& Metrics() {
  static const std::vector<MetricEntry> metrics = {
      {"compensated_mean_mm", [](const SplitOutcome& s) { return s.compensated.mean_mm; }},
      {"compensated_max_mm", [](const SplitOutcome& s) { return s.compensated.max_mm; }},
      {"compensated_rms_mm", [](const SplitOutcome& s) { return s.compensated.rms_mm; }},
      {"geometric_mean_mm", [](const SplitOutcome& s) { return s.geometric.mean_mm; }},
      {"geometric_max_mm", [](const SplitOutcome& s) { return s.geometric.max_mm; }},
      {"nominal_mean_mm", [](const SplitOutcome& s) { return s.nominal.mean_mm; }},
      {"nominal_max_mm", [](const SplitOutcome& s) { return s.nominal.max_mm; }},
      {"residual_mae", [](const SplitOutcome& s) { return s.residual.mean_mae; }},
      {"residual_mse", [](const SplitOutcome& s) { return s.residual.mean_mse; }},
      {"residual_r2", [](const SplitOutcome& s) { return s.residual.mean_r2; }},
  };
  return metrics;
}

}  // namespace

std::vector<std::string> MetricNames() {
  std::vector<std::string> out;
  for (const MetricEntry& m : Metrics()) out.push_back(m.name);
  return out;
}

std::vector<double> ProtocolResult::Values(const std::string& metric) const {
  for (const MetricEntry& m : Metrics()) {
    if (metric != m.name) continue;
    std::vector<double> out;
    for (const SplitOutcome& s : splits) out.push_back(m.value(s));
    return out;
  }
  throw std::invalid_argument("unknown metric '" + metric + "'");
}

std::vector<GeometricFit> FitSplitGeometries(const PoseDataset& data,
                                               const std::vector<TrainTestSplit>& splits,
                                               const PipelineConfig& config, int num_threads) {
  std::vector<GeometricFit> out(splits.size());
  ParallelFor(static_cast<int>(splits.size()), num_threads, [&](int s) {
    out[s] = GeometricFit::Fit(config.Geometry(), data.Subset(splits[s].train));
  });
  return out;
}

std::vector<int> LeakyRows(const TrainTestSplit& split) {
  std::vector<int> rows = split.train;
  rows.insert(rows.end(), split.test.begin(), split.test.end());
  std::sort(rows.begin(), rows.end());
  return rows;
}

std::vector<GeometricFit> FitLeakyGeometries(const PoseDataset& data,
                                             const std::vector<TrainTestSplit>& splits,
                                             const PipelineConfig& config, int num_threads) {
  std::vector<TrainTestSplit> both(splits.size());
  for (size_t s = 0; s < splits.size(); ++s) both[s].train = LeakyRows(splits[s]);
  return FitSplitGeometries(data, both, config, num_threads);
}

ProtocolResult RunProtocol(const PoseDataset& data, const std::vector<TrainTestSplit>& splits,
                           const PipelineConfig& config, const ProtocolOptions& options) {
  const Stopwatch stopwatch;
  config.Validate();
  if (options.geometries != nullptr && options.geometries->size() != splits.size()) {
    throw std::invalid_argument("RunProtocol: " + std::to_string(options.geometries->size()) +
                                " precomputed geometries for " + std::to_string(splits.size()) +
                                " splits");
  }
  if (options.leaky && options.tuning.method != TuningMethod::kNone) {
    throw InputError("the leaky ablation does not combine with tuning");
  }
  ProtocolResult result;
  result.leaky = options.leaky;
  result.tuning_method = EnumToName(TuningMethodNames(), options.tuning.method);
  result.splits.resize(splits.size());

  if (options.leaky_geometries != nullptr && options.leaky_geometries->size() != splits.size()) {
    throw std::invalid_argument("RunProtocol: leaky geometries for " +
                                std::to_string(options.leaky_geometries->size()) + " of " +
                                std::to_string(splits.size()) + " splits");
  }

  Progress progress(std::string(options.leaky ? "leaky " : "") + "splits (" + config.learner.name + ")",
                    static_cast<int>(splits.size()), options.progress);
  ParallelFor(static_cast<int>(splits.size()), options.num_threads, [&](int s) {
    const TrainTestSplit& split = splits[s];
    const PoseDataset train = data.Subset(split.train);
    const PoseDataset test = data.Subset(split.test);
    SplitOutcome& out = result.splits[s];
    out.index = s;
    out.test_ids = test.ids;
    // The leak-free pipeline (tuned on the training part when configured), or the leaky
    // ablation: the same pipeline with the geometric fit and the ID-DE set made on every row.
    PipelineConfig split_config = config;
    if (!options.leaky && options.tuning.method != TuningMethod::kNone) {
      const TunedPipeline tuned =
          TunePipeline(config, options.tuning, train, options.seed * 1000003ULL + s);
      split_config = tuned.config;
      out.tuned = tuned.summary.best_params;
      out.tuning = tuned.summary;
    }
    // Leaky ablation: geometry and ID-DE on the split's training and test rows together.
    GeometricFit leaky_geometry;
    EnhancedSet leaky_set;
    if (options.leaky) {
      const PoseDataset both = data.Subset(LeakyRows(split));
      leaky_geometry = options.leaky_geometries != nullptr
                           ? (*options.leaky_geometries)[s]
                           : GeometricFit::Fit(config.Geometry(), both);
      if (config.diffusion.enabled) {
        DiffusionOptions diffusion = config.diffusion.options;
        diffusion.seed = config.seed;
        leaky_set = EnhanceTrainingSet(LearnerStage::Features(config, both),
                                       leaky_geometry.Residuals(both), diffusion);
      }
    }
    const FittedPipeline fitted =
        options.leaky ? FittedPipeline::FitWithGeometry(
                            config, train, leaky_geometry,
                            config.diffusion.enabled ? &leaky_set : nullptr)
        : options.geometries != nullptr
            ? FittedPipeline::FitWithGeometry(split_config, train, (*options.geometries)[s])
            : FittedPipeline::Fit(split_config, train);
    out.prediction = fitted.Predict(test);
    out.training_rows = fitted.training_rows();
    out.stacking = fitted.stacking();
    const Eigen::MatrixXd target = fitted.geometry().Residuals(test);
    out.measured = fitted.geometry().InBase(test).measured;
    out.nominal_positions = fitted.geometry().NominalPositions(test);
    // Every comparison in the base frame of the split's registration (distances do not depend on
    // the frame).
    out.nominal = PositionErrorStats(out.nominal_positions, out.measured);
    out.geometric = PositionErrorStats(out.prediction.geometric, out.measured);
    out.compensated = PositionErrorStats(out.prediction.compensated, out.measured);
    out.residual = EvaluateRegression(target, out.prediction.residual);
    progress.Tick();
  });
  progress.Finish();
  const StageTime elapsed = stopwatch.Elapsed();
  result.seconds = elapsed.wall_seconds;
  result.cpu_seconds = elapsed.cpu_seconds;
  return result;
}

JsonValue SummarizeProtocol(const ProtocolResult& result) {
  JsonValue out = JsonValue::Object();
  out.Set("leaky", result.leaky);
  out.Set("tuning", result.tuning_method);
  out.Set("splits", static_cast<int>(result.splits.size()));
  JsonValue metrics = JsonValue::Object();
  for (const std::string& name : MetricNames()) {
    const std::vector<double> values = result.Values(name);
    const MeanStd summary = Summarize(values);
    JsonValue m = ToJson(summary);
    m.Set("median", Median(values));
    metrics.Set(name, m);
  }
  out.Set("metrics", metrics);
  out.Set("seconds", result.seconds);
  return out;
}

PairedComparison CompareProtocols(const ProtocolResult& a, const ProtocolResult& b,
                                  const std::string& metric) {
  if (a.splits.size() != b.splits.size()) {
    throw std::invalid_argument("CompareProtocols: different numbers of splits");
  }
  for (size_t s = 0; s < a.splits.size(); ++s) {
    if (a.splits[s].test_ids != b.splits[s].test_ids) {
      throw std::invalid_argument("CompareProtocols: split " + std::to_string(s) +
                                  " tests different poses");
    }
  }
  std::vector<double> va = a.Values(metric), vb = b.Values(metric);
  if (metric == "residual_r2") {
    for (double& v : va) v = -v;
    for (double& v : vb) v = -v;
  }
  return ComparePaired(va, vb);
}

JsonValue ToJson(const PairedComparison& c) {
  JsonValue out = JsonValue::Object();
  out.Set("n", c.n);
  out.Set("mean_difference", c.mean_difference);
  out.Set("median_difference", c.median_difference);
  out.Set("wins_a", c.wins_a);
  out.Set("wins_b", c.wins_b);
  out.Set("ties", c.ties);
  out.Set("wilcoxon_statistic", c.wilcoxon.statistic);
  out.Set("wilcoxon_p", c.wilcoxon.p_value);
  out.Set("wilcoxon_exact", c.wilcoxon.exact);
  return out;
}

}  // namespace idcal
