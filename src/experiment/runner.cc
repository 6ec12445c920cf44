// `idcal run`: loads and checks everything, then evaluates every model and learner of the
// experiment over the same splits and writes the run directory.
#include "idcal/experiment/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "experiment_results.h"
#include "idcal/calibration/pose_selection.h"
#include "idcal/core/error.h"
#include "idcal/core/parallel.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/csv_reader.h"
#include "idcal/data/dialect.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/experiment/data_loading.h"
#include "idcal/experiment/provenance.h"
#include "idcal/evaluation/transfer.h"

namespace idcal {
namespace internal {

std::string ExperimentResults::Label(const VariantResult& v) const {
  return MultipleModels() ? v.model + " " + v.learner : v.learner;
}

std::string SelectionKey(const std::string& terms, double prior_weight) {
  return terms + " | prior " + ParamValueToString(ParamValue(prior_weight));
}

std::vector<SelectionChoice> SelectionChoices(const ModelResult& m) {
  std::map<std::string, SelectionChoice> by_key;
  for (const auto& sel : m.selections) {
    const std::string terms = TermsLabel(sel->terms);
    SelectionChoice& choice = by_key[SelectionKey(terms, sel->prior_weight)];
    choice.terms = terms;
    choice.prior_weight = sel->prior_weight;
    ++choice.count;
  }
  std::vector<SelectionChoice> out;
  for (const auto& entry : by_key) out.push_back(entry.second);
  return out;
}

std::vector<double> SelectionInnerCv(const ModelResult& m) {
  std::vector<double> out;
  for (const auto& sel : m.selections) out.push_back(sel->cv_mean_mm);
  return out;
}

const VariantResult* FindVariant(const ExperimentResults& results, const std::string& model,
                                 const std::string& learner, const std::string& variant) {
  for (const VariantResult& v : results.variants) {
    if (v.model == model && v.learner == learner && v.variant == variant) return &v;
  }
  return nullptr;
}

// metrics.json, per_split.csv, predictions.csv, tuning_log.json (metrics_writer.cc).
void WriteResultFiles(const ExperimentResults& results, RunDirectory* run);

}  // namespace internal

namespace {

using internal::AblationResult;
using internal::ExperimentResults;
using internal::ModelResult;
using internal::VariantResult;

std::string FreshRunDirectory(const std::string& experiment) {
  const std::string base = "results/" + experiment + "/" + UtcCompactTimestamp();
  std::string path = base;
  for (int n = 2; std::filesystem::exists(path); ++n) path = base + "-" + std::to_string(n);
  return path;
}

// The data and its splits; data-dependent problems are reported at the config key behind them.
struct Inputs {
  PoseDataset data;        // data.train, followed by data.test for the hold-out protocol
  int num_train = 0;       // rows of data.train
  std::vector<TrainTestSplit> splits;
  std::string protocol_kind;
  std::optional<PoseDataset> transfer_target;
};

Inputs LoadInputs(const ExperimentConfig& config) {
  Inputs in;
  ExperimentTables tables = LoadExperimentTables(config);
  in.data = std::move(tables.train);
  in.transfer_target = std::move(tables.transfer_target);
  in.num_train = in.data.NumPoses();
  if (tables.test) {
    in.data = PoseDataset::Concatenate(in.data, *tables.test);
    in.splits = {HoldoutSplit(in.num_train, in.data.NumPoses() - in.num_train)};
    in.protocol_kind = "holdout";
  } else if (config.learning_curve.train_sizes.empty() && config.transfer.target.empty()) {
    // (a learning curve makes its own splits; a transfer study uses none)
    try {
      in.splits = MakeSplits(config.split, in.data.NumPoses());
    } catch (const InputError& e) {
      const bool random = config.split.kind == SplitKind::kRepeatedRandom;
      const std::string key =
          random ? (config.split.train_size > 0 ? "split.train_size" : "split.train_fraction")
          : config.split.kind == SplitKind::kLeaveOneOut ? "split.kind"
                                                          : "split.folds";
      config.Fail(config.locations.count(key) ? key : "split.kind",
                  e.message() + " (" + config.data.train + " has " +
                      std::to_string(in.data.NumPoses()) + " poses)");
    }
  }
  if (config.data.test.empty()) in.protocol_kind = EnumToName(SplitKindNames(), config.split.kind);
  if (!config.transfer.target.empty()) in.protocol_kind = "transfer";
  return in;
}

// Everything a pipeline needs from the data and the configuration, checked before writing.
void CheckPipelines(const ExperimentConfig& config, const Inputs& in) {
  for (size_t m = 0; m < config.models.size(); ++m) {
    const PipelineConfig p = config.Pipeline(static_cast<int>(m), config.learners.empty() ? -1 : 0);
    try {
      p.Validate();
    } catch (const InputError& e) {
      config.Fail("calibration.model", e.message());
    }
    if (config.residuals == ResidualSource::kColumns) {
      if (!in.data.residual || !in.data.calibrated) {
        throw InputError(config.data.train, 1, "residual_x",
                         "residuals.source: columns needs the residual_* and calibrated_* columns");
      }
      continue;
    }
    const int joints = p.calibration.CreateModel()->NumJoints();
    if (in.data.NumJoints() != joints) {
      throw InputError(config.data.train, 1, "q" + std::to_string(in.data.NumJoints()),
                       "data have " + std::to_string(in.data.NumJoints()) + " joints, robot '" +
                           config.calibration.robot + "' has " + std::to_string(joints));
    }
  }
  // The registration and the nominal-error check on every training row, before anything is
  // written.
  std::vector<int> train_rows(in.num_train);
  for (int i = 0; i < in.num_train; ++i) train_rows[i] = i;
  GeometricFit::CheckData(config.Pipeline(0, -1).Geometry(), in.data.Subset(train_rows));
  for (size_t l = 0; l < config.learners.size(); ++l) {
    try {
      LearnerStage::Features(config.Pipeline(0, static_cast<int>(l)), in.data.Subset({0}));
    } catch (const InputError& e) {
      config.Fail("learners[" + std::to_string(l) + "]", e.message());
    }
  }
}

// The pipelines of the splits: calibrations without covariance (no standard deviation is
// reported per split).
PipelineConfig SplitPipeline(const ExperimentConfig& config, int model, int learner) {
  PipelineConfig p = config.Pipeline(model, learner);
  p.calibration.calibrator.compute_covariance = false;
  return p;
}

// The per-split statistics of a model: the uncompensated robot, the model's nominal parameters
// and the calibrated model on each split's test rows (in the split's base frame).
void AddHeldOut(const Inputs& in, const std::vector<GeometricFit>& geometries, ModelResult* r) {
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

ModelResult EvaluateModel(const ExperimentConfig& config, int m, const Inputs& in,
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
  if (!r.outliers.empty()) {
    r.warnings.push_back(std::to_string(r.outliers.size()) + " outlier pose(s) on all training "
                         "poses: " + OutliersText(r.outliers));
  }
  AddHeldOut(in, geometries, &r);
  AddSplitWarnings(geometries, &r);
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
void EvaluateLearners(const ExperimentConfig& config, int m, const Inputs& in,
                      const ProtocolOptions& protocol, ExperimentResults* results) {
  for (size_t l = 0; l < config.learners.size(); ++l) {
    const PipelineConfig p = SplitPipeline(config, m, static_cast<int>(l));
    const std::string& model = config.models[m];
    PipelineConfig none = p;
    none.diffusion.enabled = false;
    results->variants.push_back(
        {model, p.learner.name, "none", false, RunProtocol(in.data, in.splits, none, protocol)});
    if (p.diffusion.enabled) {
      results->variants.push_back(
          {model, p.learner.name, "idde", true, RunProtocol(in.data, in.splits, p, protocol)});
    }
    if (config.TunesLearner(p.learner.name)) {
      ProtocolOptions tuned = protocol;
      tuned.tuning = config.tuning;
      tuned.tuning.num_threads = 1;
      results->variants.push_back({model, p.learner.name, "tuned", p.diffusion.enabled,
                                   RunProtocol(in.data, in.splits, p, tuned)});
    }
    if (config.outputs.leaky_ablation && p.diffusion.enabled) {
      ProtocolOptions leaky = protocol;
      leaky.leaky = true;
      leaky.geometries = nullptr;
      results->variants.push_back(
          {model, p.learner.name, "leaky", true, RunProtocol(in.data, in.splits, p, leaky)});
    }
  }
}

// Ablation axes that change stage 1 need their own geometry.
bool CellKeepsGeometry(const ExperimentConfig& config, const ExperimentConfig& cell) {
  return config.Pipeline(0, -1).SameGeometry(cell.Pipeline(0, -1)) &&
         config.data.train == cell.data.train && config.data.test == cell.data.test &&
         config.seed == cell.seed &&
         ToJsonText(config.tree.Find("split") ? *config.tree.Find("split") : ConfigNode(), 0) ==
             ToJsonText(cell.tree.Find("split") ? *cell.tree.Find("split") : ConfigNode(), 0);
}

void EvaluateAblation(const ExperimentConfig& config, const Inputs& in,
                      const ProtocolOptions& protocol, ExperimentResults* results) {
  results->ablation_learner = config.ablation.learner;
  LearnerSpec learner;
  learner.name = config.ablation.learner;
  for (const LearnerSpec& entry : config.learners) {
    if (entry.name == config.ablation.learner) learner = entry;
  }
  PipelineConfig baseline = SplitPipeline(config, 0, -1);
  baseline.learner = learner;
  baseline.diffusion.enabled = false;
  ProtocolOptions tuned = protocol;
  if (config.ablation.tuned) {
    tuned.tuning = config.tuning;
    tuned.tuning.num_threads = 1;
  }
  results->ablation_baseline = RunProtocol(in.data, in.splits, baseline, protocol);
  for (const AblationCell& cell : AblationCells(config)) {
    PipelineConfig p = SplitPipeline(cell.config, 0, -1);
    p.learner = learner;
    for (const LearnerSpec& entry : cell.config.learners) {
      if (entry.name == config.ablation.learner) p.learner = entry;  // an axis may change it
    }
    ProtocolOptions cell_protocol = tuned;
    if (!CellKeepsGeometry(config, cell.config)) cell_protocol.geometries = nullptr;
    results->ablation.push_back({cell.settings, RunProtocol(in.data, in.splits, p, cell_protocol)});
  }
}

// Throws std::runtime_error naming the first reported error statistic that is not finite.
void CheckFiniteResults(const ExperimentResults& results) {
  const auto check = [](const ErrorStats& e, const std::string& what) {
    if (!std::isfinite(e.mean_mm) || !std::isfinite(e.max_mm) || !std::isfinite(e.rms_mm)) {
      throw std::runtime_error("non-finite result: " + what + " (mean " +
                               std::to_string(e.mean_mm) + " mm); no results written");
    }
  };
  for (const ModelResult& m : results.models) {
    if (m.full.usable) check(m.in_sample, m.model + " in-sample error");
    for (size_t s = 0; s < m.held_out.size(); ++s) {
      check(m.held_out[s], m.model + " held-out error of split " + std::to_string(s));
    }
  }
  for (const VariantResult& v : results.variants) {
    for (const SplitOutcome& s : v.result.splits) {
      check(s.compensated, v.model + " " + v.learner + " " + v.variant +
                               " compensated error of split " + std::to_string(s.index));
    }
  }
}

// A learning curve's rule other than random: each split's training poses become the
// split.train_size poses the criterion picks from its pool (every pose not tested on), by their
// joint angles alone, for the first model at its nominal parameters.
void ChooseTrainingPoses(const ExperimentConfig& config, const PoseDataset& data,
                         const std::string& rule, std::vector<TrainTestSplit>* splits) {
  PoseSelectionOptions options;
  NameToEnum(PoseCriterionNames(), rule, &options.criterion);
  GeometryOptions geometry = config.Pipeline(0, -1).calibration;
  if (geometry.IsNominal()) geometry.model = "dh";
  const std::unique_ptr<KinematicModel> model = geometry.CreateModel();
  std::map<std::vector<int>, std::vector<int>> chosen_for_pool;  // deterministic: pools repeat
  for (TrainTestSplit& split : *splits) {
    std::vector<int> pool;
    for (int i = 0, t = 0; i < data.NumPoses(); ++i) {
      if (t < static_cast<int>(split.test.size()) && split.test[t] == i) {
        ++t;
      } else {
        pool.push_back(i);
      }
    }
    auto it = chosen_for_pool.find(pool);
    if (it == chosen_for_pool.end()) {
      options.count = static_cast<int>(split.train.size());
      const PoseSelectionResult result = SelectPoses(
          *model, model->NominalParameters(), data.q(pool, Eigen::all), Eigen::MatrixXd(), options);
      std::vector<int> train;
      for (int c : result.chosen) train.push_back(pool[c]);
      std::sort(train.begin(), train.end());
      it = chosen_for_pool.emplace(pool, train).first;
    }
    split.train = it->second;
  }
}

}  // namespace

RunReport RunExperiment(const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string start = UtcTimestamp();
  // 1. Everything that can be wrong with the input, before anything is written.
  const ExperimentConfig config = LoadExperimentConfig(options.config_path, options.overrides);
  const Inputs in = LoadInputs(config);
  CheckPipelines(config, in);
  // A learning curve's points: the splits of each training-set size, checked now.
  struct CurvePoint {
    ExperimentConfig config;
    Inputs inputs;
    std::string selection;
  };
  std::vector<CurvePoint> curve;
  for (const std::string& rule : config.learning_curve.selection) {
    for (int size : config.learning_curve.train_sizes) {
      CurvePoint point{config, in, rule};
      point.config.split.train_size = size;
      try {
        point.inputs.splits =
            config.learning_curve.resample_test
                ? ResampledTestSplits(in.data.NumPoses(), size, config.split.test_size,
                                      config.split.repeats, config.seed)
                : MakeSplits(point.config.split, in.data.NumPoses());
      } catch (const std::exception& e) {
        config.Fail("learning_curve.train_sizes", std::string(e.what()) + " (" + config.data.train +
                                                      " has " + std::to_string(in.data.NumPoses()) +
                                                      " poses)");
      }
      if (rule != "random") ChooseTrainingPoses(config, in.data, rule, &point.inputs.splits);
      curve.push_back(std::move(point));
    }
  }
  // ID-DE draws diffusion.samples of 2 m g candidates: enough for the smallest training part?
  if (config.diffusion.enabled && config.diffusion.options.samples > 0) {
    size_t smallest = in.splits.empty() ? 0 : in.splits.front().train.size();
    for (const TrainTestSplit& split : in.splits) smallest = std::min(smallest, split.train.size());
    for (const CurvePoint& point : curve) {
      for (const TrainTestSplit& split : point.inputs.splits) {
        smallest = smallest == 0 ? split.train.size() : std::min(smallest, split.train.size());
      }
    }
    if (config.tuning.method != TuningMethod::kNone) {
      smallest = smallest * (config.tuning.inner_folds - 1) / config.tuning.inner_folds;
    }
    const long long candidates =
        2LL * static_cast<long long>(smallest) * static_cast<long long>(config.diffusion.options.mu.size());
    if (smallest > 0 && config.diffusion.options.samples > candidates) {
      config.Fail("diffusion.samples",
                  std::to_string(config.diffusion.options.samples) + " virtual samples exceed the " +
                      std::to_string(candidates) + " candidates of the smallest training part (" +
                      std::to_string(smallest) + " poses, " +
                      std::to_string(config.diffusion.options.mu.size()) +
                      " membership values): lower it, use -1 (all) or add membership values");
    }
  }
  const std::string run_path =
      options.out_dir.empty() ? FreshRunDirectory(config.experiment) : options.out_dir;
  RunDirectory run = RunDirectory::Create(run_path, options.force);

  try {
    run.WriteFile("config.resolved.yaml", ResolvedConfigYaml(config));
    ExperimentResults results;
    results.config = config;
    results.protocol_kind = in.protocol_kind;
    results.num_splits = static_cast<int>(curve.empty() ? in.splits.size()
                                                        : curve.back().inputs.splits.size());
    ProtocolOptions protocol;
    protocol.num_threads = config.threads;
    protocol.progress = options.progress;
    protocol.seed = config.seed;
    std::vector<GeometricFit> first_geometries;
    // 2. Per model: stage 1 once per split, shared by every learner and variant; for a learning
    // curve, once per training-set size (the last size gives the main tables).
    const auto evaluate = [&](const ExperimentConfig& cell, const Inputs& cell_in, bool full_fit,
                              ExperimentResults* out) {
      for (size_t m = 0; m < cell.models.size(); ++m) {
        const int model = static_cast<int>(m);
        const std::vector<GeometricFit> geometries = FitSplitGeometries(
            cell_in.data, cell_in.splits, SplitPipeline(cell, model, -1), cell.threads);
        if (cell.residuals == ResidualSource::kCalibration) {
          out->models.push_back(EvaluateModel(cell, model, cell_in, geometries, full_fit));
        }
        protocol.geometries = &geometries;
        EvaluateLearners(cell, model, cell_in, protocol, out);
        if (m == 0) first_geometries = geometries;
      }
    };
    if (in.transfer_target) {
      TransferOptions transfer;
      transfer.poses = config.transfer.poses;
      transfer.repeats = config.transfer.repeats;
      transfer.seed = config.seed;
      transfer.num_threads = config.threads;
      for (size_t m = 0; m < config.models.size(); ++m) {
        for (size_t l = 0; l < config.learners.size(); ++l) {
          const PipelineConfig p = config.Pipeline(static_cast<int>(m), static_cast<int>(l));
          if (options.progress != nullptr) {
            *options.progress << "transfer: " << p.calibration.model << " + " << p.learner.name
                              << "\n";
          }
          results.transfer.push_back({config.models[m], p.learner.name,
                                      EvaluateTransfer(p, in.data, *in.transfer_target, transfer)});
        }
      }
    } else if (curve.empty()) {
      evaluate(config, in, /*full_fit=*/true, &results);
    } else {
      for (size_t p = 0; p < curve.size(); ++p) {
        const bool last = p + 1 == curve.size();
        if (options.progress != nullptr) {
          *options.progress << "learning curve: " << curve[p].config.split.train_size
                            << " training poses, " << curve[p].selection << " (" << p + 1 << "/"
                            << curve.size() << ")\n";
        }
        ExperimentResults point;
        evaluate(curve[p].config, curve[p].inputs, last, &point);
        results.learning_curve.push_back(
            {curve[p].config.split.train_size, curve[p].selection, point.models, point.variants});
        if (last) {
          results.models = point.models;
          results.variants = point.variants;
        }
      }
    }
    // 3. The ablation grid, for one learner on the first model.
    if (!config.ablation.axes.empty()) {
      protocol.geometries = &first_geometries;
      EvaluateAblation(config, in, protocol, &results);
    }
    results.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Never a non-finite result: the partial directory is moved aside as failed.
    CheckFiniteResults(results);
    // 4. Outputs; metrics.json and provenance last.
    RunReport report;
    report.summary = internal::WriteTablesAndFigures(results, &run);
    for (const ModelResult& m : results.models) {
      for (const std::string& w : m.warnings) report.warnings.push_back(m.model + ": " + w);
    }
    internal::WriteResultFiles(results, &run);
    run.WriteFile("provenance.json",
                  MakeProvenance(options.config_path, options.overrides, options.command_line,
                                 config.seed, start, UtcTimestamp())
                          .Dump() +
                      "\n");
    run.Commit();
    report.run_dir = run_path;
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return report;
  } catch (const InputError& e) {
    run.CommitAsFailed(std::string("input error: ") + e.what());
    throw;
  } catch (const std::exception& e) {
    const std::string failed = run.CommitAsFailed(std::string("internal failure: ") + e.what());
    throw std::runtime_error(std::string(e.what()) +
                             (failed.empty() ? "" : " (partial output in " + failed + ")"));
  }
}

}  // namespace idcal
