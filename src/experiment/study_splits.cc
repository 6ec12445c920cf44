// The splits study: every model and learner of the experiment over the split protocol (random
// repeats, k-fold, leave-one-out or the hold-out of data.test); and what the other studies share
// of it (SplitPipeline, EvaluateSplits, CheckDiffusionSamples).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "idcal/core/statistics.h"
#include "idcal/core/error.h"
#include "idcal/core/error_stats.h"
#include "study.h"

namespace idcal {
namespace internal {
namespace {

// The per-split statistics of a model: the uncompensated robot, the model's nominal parameters
// and the calibrated model on each split's test rows (in the split's base frame).
void AddHeldOut(const StudyInputs& in, const std::vector<GeometricFit>& geometries, ModelResult* r) {
  for (size_t s = 0; s < in.splits.size(); ++s) {
    const PoseDataset test = in.data.Subset(in.splits[s].test);
    const GeometricFit& stage = geometries[s];
    const Eigen::MatrixXd measured = stage.InBase(test).measured;
    r->nominal.push_back(PositionErrorStats(stage.NominalPositions(test), measured));
    const KinematicModel& own = *stage.model();
    r->model_nominal.push_back(
        PositionErrorStats(own.Positions(own.NominalParameters(), test.q), measured));
    r->held_out.push_back(PositionErrorStats(stage.Positions(test), measured));
    r->iterations.push_back(stage.calibration() ? stage.calibration()->iterations : 0);
    r->rejected.push_back(static_cast<int>(stage.rejected().size()));
    r->test_ids.push_back(test.ids);
    if (stage.selection() != nullptr) {
      r->selections.push_back(std::make_shared<const TermSelectionResult>(*stage.selection()));
    }
    if (stage.map() != nullptr) {
      r->maps.push_back(std::make_shared<const JointMapResult>(*stage.map()));
    }
    if (!stage.summary().support.Empty()) {
      r->test_outside.push_back(stage.summary().support.OutsideShare(test.q, kSupportMargin));
      r->test_far.push_back(stage.summary().support.FarShare(test.q));
    }
  }
}

// The warnings of the split fits not already in r->warnings, each once, saying in how many splits.
void AddSplitWarnings(const std::vector<GeometricFit>& geometries, ModelResult* r) {
  std::vector<std::pair<std::string, int>> seen;
  for (const GeometricFit& stage : geometries) {
    for (const std::string& w : stage.warnings()) {
      if (std::find(r->warnings.begin(), r->warnings.end(), w) != r->warnings.end()) continue;
      auto it = std::find_if(seen.begin(), seen.end(), [&](const auto& e) { return e.first == w; });
      if (it == seen.end()) {
        seen.emplace_back(w, 1);
      } else {
        ++it->second;
      }
    }
  }
  for (const auto& [w, count] : seen) {
    r->warnings.push_back(w + " (in " + std::to_string(count) + " of " +
                          std::to_string(geometries.size()) + " splits)");
  }
}

ModelResult EvaluateModel(const ExperimentConfig& config, int m, const StudyInputs& in,
                          const std::vector<GeometricFit>& geometries, bool full_fit) {
  ModelResult r;
  r.model = config.models[m];
  if (!full_fit) {
    // Held-out statistics only (a learning-curve point).
    r.num_parameters = geometries.front().model()->NumParameters();
    AddHeldOut(in, geometries, &r);
    AddSplitWarnings(geometries, &r);
    return r;
  }
  std::vector<int> train_rows(in.num_train);
  for (int i = 0; i < in.num_train; ++i) train_rows[i] = i;
  const PoseDataset train = in.data.Subset(train_rows);
  // Every training row, with the parameters' standard deviations.
  const GeometricFit full = GeometricFit::Fit(config.Pipeline(m, -1).Geometry(), train);
  const KinematicModel& model = *full.model();
  r.num_parameters = model.NumParameters();
  const Eigen::MatrixXd train_measured = full.InBase(train).measured;
  r.nominal_all =
      PositionErrorStats(model.Positions(model.NominalParameters(), train.q), train_measured);
  if (full.calibration() != nullptr) {
    r.full = *full.calibration();
  } else {
    r.full.parameters = full.parameters();
    r.full.usable = r.full.converged = true;
    r.full.message = "nominal kinematics (not calibrated)";
  }
  r.in_sample = PositionErrorStats(full.Positions(train), train_measured);
  r.identifiability = ToJson(model, r.full.identifiability);
  if (full.registration() != nullptr) r.registration = full.registration()->ToJson();
  r.warnings = full.warnings();
  r.outliers = full.outliers();
  if (full.calibration() != nullptr) {
    // The summary `idcal calibrate` writes, of the fit on every training row (with the held-out
    // poses of data.test as its test part).
    std::unique_ptr<PoseDataset> test;
    if (in.protocol_kind == "holdout") {
      test = std::make_unique<PoseDataset>(in.data.Subset(in.splits.front().test));
    }
    const ResidualSpectrum spectrum = full.Spectrum(train);
    r.fit_summary = full.ToJson(train, test.get(), spectrum);
    // The geometry's spectrum: before the map when there is one.
    r.spectrum = full.map() != nullptr ? full.map()->spectrum : spectrum;
    if (full.map() != nullptr) r.full_map = std::make_shared<const JointMapResult>(*full.map());
  }
  if (!r.outliers.empty()) {
    r.warnings.push_back(std::to_string(r.outliers.size()) + " outlier pose(s) on all training "
                         "poses: " + OutliersText(r.outliers));
  }
  r.support = full.summary().support;
  r.reach = full.summary().reach;
  AddHeldOut(in, geometries, &r);
  AddSplitWarnings(geometries, &r);
  if (!r.test_outside.empty()) {
    const double share = Summarize(r.test_outside).mean;
    if (share > 0.5) {
      char buffer[256];
      std::snprintf(buffer, sizeof(buffer),
                    "%.0f %% of the test poses lie outside the training poses' joint ranges (by "
                    "more than %.2g rad): the held-out errors measure extrapolation",
                    100.0 * share, kSupportMargin);
      r.warnings.push_back(buffer);
    }
    const double far = Summarize(r.test_far).mean;
    if (far > 0.5) {
      char buffer[256];
      std::snprintf(buffer, sizeof(buffer),
                    "%.0f %% of the test poses are far from every training pose (nearest more "
                    "than %.3g x the training poses' typical spacing in joint space): the held-out "
                    "errors measure extrapolation",
                    100.0 * far, kFarRatio);
      r.warnings.push_back(buffer);
    }
  }
  if (full.selection() != nullptr) {
    // The non-nested counterpart: the choice made on every training row, fixed, on each split.
    r.full_selection = std::make_shared<const TermSelectionResult>(*full.selection());
    ExperimentConfig fixed = config;
    fixed.calibration.terms = full.selection()->terms;
    fixed.calibration.calibrator.prior.weight = full.selection()->prior_weight;
    fixed.calibration.selection = TermSelectionOptions();
    const std::vector<GeometricFit> chosen =
        FitSplitGeometries(in.data, in.splits, SplitPipeline(fixed, m, -1), config.threads);
    for (size_t s = 0; s < in.splits.size(); ++s) {
      const PoseDataset test = in.data.Subset(in.splits[s].test);
      r.non_nested_held_out.push_back(
          PositionErrorStats(chosen[s].Positions(test), chosen[s].InBase(test).measured));
    }
  }
  return r;
}

// The learner variants of one model: without diffusion, with ID-DE, tuned, and the leaky
// ablation when asked.
void EvaluateLearners(const ExperimentConfig& config, int m, const StudyInputs& in,
                      const ProtocolOptions& protocol, ExperimentResults* results) {
  // The leaky ablation's geometries (each split's training and test rows) are the same for every
  // learner of the model: fitted once (they were fitted again for each learner).
  std::vector<GeometricFit> leaky_geometries;
  for (size_t l = 0; l < config.learners.size(); ++l) {
    const PipelineConfig p = SplitPipeline(config, m, static_cast<int>(l));
    const std::string& model = config.models[m];
    PipelineConfig none = p;
    none.diffusion.enabled = false;
    results->variants.push_back(
        {model, p.learner.Label(), Variant::kNone, false, RunProtocol(in.data, in.splits, none, protocol)});
    if (p.diffusion.enabled) {
      results->variants.push_back(
          {model, p.learner.Label(), Variant::kIdde, true, RunProtocol(in.data, in.splits, p, protocol)});
    }
    if (config.TunesLearner(p.learner)) {
      ProtocolOptions tuned = protocol;
      tuned.tuning = config.tuning;
      tuned.tuning.num_threads = 1;
      results->variants.push_back({model, p.learner.Label(), Variant::kTuned, p.diffusion.enabled,
                                   RunProtocol(in.data, in.splits, p, tuned)});
    }
    if (config.outputs.leaky_ablation && p.diffusion.enabled) {
      ProtocolOptions leaky = protocol;
      leaky.leaky = true;
      leaky.geometries = nullptr;
      if (leaky_geometries.empty()) {
        leaky_geometries = FitLeakyGeometries(in.data, in.splits, p, config.threads);
      }
      leaky.leaky_geometries = &leaky_geometries;
      results->variants.push_back(
          {model, p.learner.Label(), Variant::kLeaky, true, RunProtocol(in.data, in.splits, p, leaky)});
    }
  }
}

class SplitsStudy final : public Study {
 public:
  StudyKind kind() const override { return StudyKind::kSplits; }
  // split.* and data.test are checked with the config (config_loader.cc): every study reads them.
  void Validate(const ExperimentConfig&) const override {}
  void Prepare(const ExperimentConfig& config, const StudyInputs& inputs) override {
    CheckDiffusionSamples(config, {&inputs.splits});
  }
  void Run(StudyContext* context, ExperimentResults* results) override {
    results->num_splits = static_cast<int>(context->inputs->splits.size());
    EvaluateSplits(*context->config, *context->inputs, /*full_fit=*/true, context->protocol,
                   results, &context->first_geometries);
  }
  std::string Write(const ExperimentResults& results, RunDirectory* run) const override {
    return WriteSplitsTables(results, run);
  }
};

}  // namespace

// The pipelines of the splits: calibrations without covariance (no standard deviation is
// reported per split).
PipelineConfig SplitPipeline(const ExperimentConfig& config, int model, int learner) {
  PipelineConfig p = config.Pipeline(model, learner);
  p.calibration.calibrator.compute_covariance = false;
  return p;
}

void EvaluateSplits(const ExperimentConfig& config, const StudyInputs& inputs, bool full_fit,
                    ProtocolOptions protocol, ExperimentResults* out,
                    std::vector<GeometricFit>* first_geometries) {
  for (size_t m = 0; m < config.models.size(); ++m) {
    const int model = static_cast<int>(m);
    const Stopwatch started;
    const std::vector<GeometricFit> geometries = FitSplitGeometries(
        inputs.data, inputs.splits, SplitPipeline(config, model, -1), config.threads);
    const StageTime split_fits = started.Elapsed();
    if (config.residuals == ResidualSource::kCalibration) {
      out->models.push_back(EvaluateModel(config, model, inputs, geometries, full_fit));
      const StageTime total = started.Elapsed();
      ModelResult& m = out->models.back();
      m.split_fit_seconds = split_fits.wall_seconds;
      m.split_fit_cpu_seconds = split_fits.cpu_seconds;
      m.full_fit_seconds = total.wall_seconds - split_fits.wall_seconds;
      m.full_fit_cpu_seconds = total.cpu_seconds - split_fits.cpu_seconds;
    }
    protocol.geometries = &geometries;
    EvaluateLearners(config, model, inputs, protocol, out);
    if (m == 0) *first_geometries = geometries;
  }
}

void CheckDiffusionSamples(const ExperimentConfig& config,
                           const std::vector<const std::vector<TrainTestSplit>*>& split_sets) {
  if (!config.diffusion.enabled || config.diffusion.options.samples <= 0) return;
  size_t smallest = 0;
  for (const std::vector<TrainTestSplit>* splits : split_sets) {
    for (const TrainTestSplit& split : *splits) {
      smallest = smallest == 0 ? split.train.size() : std::min(smallest, split.train.size());
    }
  }
  if (config.tuning.method != TuningMethod::kNone) {
    smallest = smallest * (config.tuning.inner_folds - 1) / config.tuning.inner_folds;
  }
  const long long candidates = 2LL * static_cast<long long>(smallest) *
                               static_cast<long long>(config.diffusion.options.mu.size());
  if (smallest > 0 && config.diffusion.options.samples > candidates) {
    config.Fail("diffusion.samples",
                std::to_string(config.diffusion.options.samples) + " virtual samples exceed the " +
                    std::to_string(candidates) + " candidates of the smallest training part (" +
                    std::to_string(smallest) + " poses, " +
                    std::to_string(config.diffusion.options.mu.size()) +
                    " membership values): lower it, use -1 (all) or add membership values");
  }
}

std::unique_ptr<Study> MakeSplitsStudy() { return std::make_unique<SplitsStudy>(); }

}  // namespace internal
}  // namespace idcal
