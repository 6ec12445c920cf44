// `idcal run`: loads and checks everything, then evaluates every model and learner of the
// experiment over the same splits and writes the run directory.
#include "idcal/report/html_report.h"
#include "idcal/experiment/runner.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "experiment_results.h"
#include "study.h"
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

const EnumNames<Variant>& VariantNames() {
  static const EnumNames<Variant> names = {{Variant::kNone, "none"},
                                           {Variant::kIdde, "idde"},
                                           {Variant::kTuned, "tuned"},
                                           {Variant::kLeaky, "leaky"}};
  return names;
}

const std::string& VariantName(Variant variant) { return EnumToName(VariantNames(), variant); }

std::vector<const VariantResult*> EntryResults(const ExperimentResults& results) {
  std::vector<const VariantResult*> out;
  for (const VariantResult& v : results.variants) {
    if (v.variant == Variant::kLeaky) continue;
    const auto same = std::find_if(out.begin(), out.end(), [&](const VariantResult* o) {
      return o->model == v.model && o->learner == v.learner;
    });
    if (same == out.end()) {
      out.push_back(&v);
    } else if (static_cast<int>(v.variant) > static_cast<int>((*same)->variant)) {
      *same = &v;  // kNone < kIdde < kTuned
    }
  }
  return out;
}

const VariantResult* FindVariant(const ExperimentResults& results, const std::string& model,
                                 const std::string& learner, Variant variant) {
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
using internal::TransferEntry;
using internal::VariantResult;

std::string FreshRunDirectory(const std::string& experiment) {
  const std::string base = "results/" + experiment + "/" + UtcCompactTimestamp();
  std::string path = base;
  for (int n = 2; std::filesystem::exists(path); ++n) path = base + "-" + std::to_string(n);
  return path;
}

using internal::StudyInputs;

StudyInputs LoadInputs(const ExperimentConfig& config) {
  StudyInputs in;
  ExperimentTables tables = LoadExperimentTables(config);
  in.data = std::move(tables.train);
  in.transfer_target = std::move(tables.transfer_target);
  in.warnings = tables.warnings;
  in.num_train = in.data.NumPoses();
  if (tables.test) {
    in.data = PoseDataset::Concatenate(in.data, *tables.test, /*ids_per_source=*/true);
    in.splits = {HoldoutSplit(in.num_train, in.data.NumPoses() - in.num_train)};
    in.protocol_kind = "holdout";
  } else if (config.learning_curve.train_sizes.empty() && config.transfer.target.empty()) {
    // (a learning curve makes its own splits; a transfer study uses none)
    try {
      in.splits = MakeSplits(config.split, in.data.NumPoses(), 0, &in.data);
    } catch (const InputError& e) {
      const bool random = config.split.kind == SplitKind::kRepeatedRandom;
      const std::string key =
          random ? (config.split.train_size > 0 ? "split.train_size" : "split.train_fraction")
          : config.split.kind == SplitKind::kLeaveOneOut ||
                  config.split.kind == SplitKind::kLeaveSessionOut
              ? "split.kind"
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
void CheckPipelines(const ExperimentConfig& config, const StudyInputs& in) {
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
      check(s.compensated, v.model + " " + v.learner + " " + internal::VariantName(v.variant) +
                               " compensated error of split " + std::to_string(s.index));
    }
  }
}

}  // namespace

RunReport RunExperiment(const RunOptions& options) {
  const Stopwatch whole;
  const std::string start = UtcTimestamp();
  // 1. Everything that can be wrong with the input, before anything is written.
  const ExperimentConfig config = LoadExperimentConfig(options.config_path, options.overrides);
  const StudyInputs in = LoadInputs(config);
  CheckPipelines(config, in);
  // Each study's checks on the data, and its splits.
  std::vector<std::unique_ptr<internal::Study>> studies = internal::StudiesOf(config);
  for (const std::unique_ptr<internal::Study>& study : studies) study->Prepare(config, in);
  const std::string run_path =
      options.out_dir.empty() ? FreshRunDirectory(config.experiment) : options.out_dir;
  RunDirectory run = RunDirectory::Create(run_path, options.force);
  const StageTime loaded = whole.Elapsed();

  try {
    run.WriteFile("config.resolved.yaml", ResolvedConfigYaml(config));
    ExperimentResults results;
    results.config = config;
    results.protocol_kind = in.protocol_kind;
    internal::StudyContext context;
    context.config = &config;
    context.inputs = &in;
    context.protocol.num_threads = config.threads;
    context.protocol.progress = options.progress;
    context.protocol.seed = config.seed;
    context.progress = options.progress;
    results.stages.push_back({"load and check", {loaded.wall_seconds, loaded.cpu_seconds}});
    // 2. The primary study (splits, a learning curve or a transfer), then the ablation grid.
    for (const std::unique_ptr<internal::Study>& study : studies) {
      const Stopwatch stage;
      study->Run(&context, &results);
      results.stages.push_back({internal::StudyKindName(study->kind()), stage.Elapsed()});
    }
    results.seconds = whole.Elapsed().wall_seconds;
    // Never a non-finite result: the partial directory is moved aside as failed.
    CheckFiniteResults(results);
    // 4. Outputs; metrics.json and provenance last.
    RunReport report;
    const Stopwatch writing;
    for (const std::unique_ptr<internal::Study>& study : studies) {
      const std::string summary = study->Write(results, &run);
      if (!summary.empty()) report.summary = summary;
    }
    if (results.config.outputs.figures) internal::WriteFigures(results, &run);
    results.stages.push_back({"tables and figures", writing.Elapsed()});
    report.warnings.insert(report.warnings.end(), in.warnings.begin(), in.warnings.end());
    for (const ModelResult& m : results.models) {
      for (const std::string& w : m.warnings) report.warnings.push_back(m.model + ": " + w);
    }
    for (const TransferEntry& e : results.transfer) {
      if (&e == &results.transfer.front() || e.model != (&e - 1)->model) {
        char buffer[320];
        std::snprintf(buffer, sizeof(buffer),
                      "%s: %.0f %% of the target's poses lie outside the source poses' joint "
                      "ranges and %.0f %% far from every source pose: the transfer extrapolates "
                      "the source calibration",
                      e.model.c_str(), 100.0 * e.result.target_outside_share,
                      100.0 * e.result.target_far_share);
        if (std::max(e.result.target_outside_share, e.result.target_far_share) > 0.5) {
          report.warnings.push_back(buffer);
        }
        for (const std::string& w : e.result.warnings) {
          report.warnings.push_back(e.model + " (fitted on the source): " + w);
        }
      }
      for (const TransferPoint& p : e.result.points) {
        if (p.failed.empty()) continue;
        std::string draws;
        for (size_t k = 0; k < p.failed.size() && k < 10; ++k) {
          draws += (draws.empty() ? "" : ", ") + std::to_string(p.failed[k]);
        }
        if (p.failed.size() > 10) draws += " and " + std::to_string(p.failed.size() - 10) + " more";
        report.warnings.push_back(
            e.model + " + " + e.learner + ": k = " + std::to_string(p.poses) + ": " +
            std::to_string(p.failed.size()) + " of " + std::to_string(p.geometric.size()) +
            " re-registrations not determined by their poses where they are used (a predicted "
            "std-dev above 0.5 mm at a test pose) or not finite: draws " + draws +
            " (metrics.json transfer.points.failed_draws, predicted_std_mm_per_draw)");
      }
    }
    {
      char buffer[160];
      for (const ModelResult& m : results.models) {
        std::snprintf(buffer, sizeof(buffer),
                      "geometry %s %.3g s (splits, CPU %.3g s) + %.3g s (all rows, CPU %.3g s)",
                      m.model.c_str(), m.split_fit_seconds, m.split_fit_cpu_seconds,
                      m.full_fit_seconds, m.full_fit_cpu_seconds);
        report.timings += (report.timings.empty() ? "" : "; ") + std::string(buffer);
      }
      for (const VariantResult& v : results.variants) {
        std::snprintf(buffer, sizeof(buffer), "%s %s %.3g s (CPU %.3g s)",
                      results.Label(v).c_str(), internal::VariantName(v.variant).c_str(),
                      v.result.seconds, v.result.cpu_seconds);
        report.timings += (report.timings.empty() ? "" : "; ") + std::string(buffer);
      }
    }
    internal::WriteResultFiles(results, &run);
    run.WriteFile("provenance.json",
                  MakeProvenance(options.config_path, options.overrides, options.command_line,
                                 config.seed, start, UtcTimestamp())
                          .Dump() +
                      "\n");
    if (config.outputs.report) WriteStagedReport(&run);  // last: it reads every file above
    run.Commit();
    report.run_dir = run_path;
    report.seconds = whole.Elapsed().wall_seconds;
    return report;
  } catch (const InputError&) {
    // Bad input writes nothing, wherever it is found: no DIR.failed-* for an input error.
    run.Abandon();
    throw;
  } catch (const IoError&) {
    // Neither does a failed write (a full disk): nothing half-written is kept.
    run.Abandon();
    throw;
  } catch (const std::exception& e) {
    const std::string failed = run.CommitAsFailed(std::string("internal failure: ") + e.what());
    throw std::runtime_error(std::string(e.what()) +
                             (failed.empty() ? "" : " (partial output in " + failed + ")"));
  }
}

}  // namespace idcal
