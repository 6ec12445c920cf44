#include "idcal/experiment/runner.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <sstream>

#include <ceres/version.h>
#include <libsvm/svm.h>
#include <nlopt.hpp>

#include "experiment_results.h"
#include "idcal/calibration/calibrator.h"
#include "idcal/core/error.h"
#include "idcal/core/json_writer.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/csv_reader.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/kinematics/robot_geometry.h"
#include "idcal/regression/xgboost_regressor.h"

#ifndef IDCAL_VERSION
#define IDCAL_VERSION "unknown"
#endif

namespace idcal {
namespace internal {

const VariantResult* FindVariant(const ExperimentResults& results, const std::string& learner,
                                 const std::string& variant) {
  for (const VariantResult& v : results.variants) {
    if (v.learner == learner && v.variant == variant) return &v;
  }
  return nullptr;
}

}  // namespace internal

namespace {

using internal::AblationCell;
using internal::ExperimentResults;
using internal::VariantResult;

std::string UtcNow(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[64];
  std::strftime(buffer, sizeof(buffer), format, &tm);
  return buffer;
}

// Output of a shell command's first line, or "" (used for the git commit only).
std::string FirstLineOf(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return "";
  char buffer[256] = {0};
  std::string out;
  if (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) out = buffer;
  ::pclose(pipe);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string FreshRunDirectory(const std::string& experiment) {
  const std::string base = "results/" + experiment + "/" + UtcNow("%Y%m%dT%H%M%SZ");
  std::string path = base;
  for (int n = 2; std::filesystem::exists(path); ++n) path = base + "-" + std::to_string(n);
  return path;
}

PipelineConfig BasePipeline(const ExperimentConfig& config) {
  PipelineConfig p;
  p.geometric_model = config.calibration.model;
  p.robot = config.calibration.robot;
  p.calibrator.loss = ParseLossSpec(config.calibration.loss);
  p.calibrator.compute_covariance = false;
  p.residuals = config.residual_source == "columns" ? ResidualSource::kColumns
                                                    : ResidualSource::kCalibration;
  p.diffusion_enabled = config.diffusion.enabled;
  p.diffusion.membership = config.diffusion.membership;
  p.diffusion.skew = config.diffusion.skew;
  p.diffusion.mu = config.diffusion.mu;
  p.diffusion.samples = config.diffusion.samples;
  p.diffusion.weights = config.diffusion.weights;
  p.diffusion.printed_eq7 = config.diffusion.printed_eq7;
  p.diffusion.plateau_fraction = config.diffusion.plateau_fraction;
  p.diffusion.seed = config.seed;
  return p;
}

TuningConfig MakeTuning(const ExperimentConfig& config, int threads) {
  TuningConfig t;
  t.method = config.tuning.method;
  t.per_axis = config.tuning.per_axis;
  t.inner_folds = config.tuning.inner_folds;
  t.num_threads = threads;
  for (const auto& axis : config.tuning.grid) t.grid.Add(axis.first, axis.second);
  std::vector<SearchDimension> dims;
  for (const SpaceEntry& e : config.tuning.space) {
    SearchDimension d;
    d.name = e.key;
    d.kind = e.kind == "integer"  ? SearchDimension::Kind::kInteger
             : e.kind == "choice" ? SearchDimension::Kind::kChoice
                                  : SearchDimension::Kind::kContinuous;
    d.lower = e.lower;
    d.upper = e.upper;
    d.log_scale = e.log;
    d.choices = e.choices;
    dims.push_back(d);
  }
  t.space = SearchSpace(dims);
  t.nlopt.algorithm = config.tuning.algorithm;
  t.nlopt.max_evaluations = config.tuning.max_evaluations;
  t.nlopt.local_algorithm = config.tuning.local_algorithm;
  t.nlopt.local_evaluations = config.tuning.local_evaluations;
  t.nlopt.seed = config.seed;
  return t;
}

bool TunesLearner(const ExperimentConfig& config, const std::string& name) {
  if (config.tuning.method == "none") return false;
  if (config.tuning.learners.empty()) return true;
  for (const std::string& n : config.tuning.learners) {
    if (n == name) return true;
  }
  return false;
}

// Ablation axes that change stage 1 need their own geometry.
bool AxisTouchesGeometry(const std::string& path) {
  for (const char* prefix : {"calibration", "residuals", "split", "data", "seed"}) {
    if (path.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

JsonValue MeanStdJson(const ProtocolResult& r, const std::vector<std::pair<std::string, std::string>>& keys) {
  JsonValue out = JsonValue::Object();
  for (const auto& [json_key, metric] : keys) {
    const MeanStd s = Summarize(r.Values(metric));
    out.Set(json_key, s.mean);
    out.Set(json_key + "_std", s.std);
  }
  return out;
}

JsonValue PositionJson(const ProtocolResult& r, const std::string& prefix) {
  JsonValue test = MeanStdJson(r, {{"mean_mm", prefix + "_mean_mm"},
                                   {"max_mm", prefix + "_max_mm"}});
  if (prefix == "compensated") {
    const MeanStd rms = Summarize(r.Values("compensated_rms_mm"));
    test.Set("rms_mm", rms.mean);
    test.Set("rms_mm_std", rms.std);
  } else {
    std::vector<double> rms;
    for (const SplitOutcome& s : r.splits) rms.push_back(prefix == "geometric" ? s.geometric.rms_mm : s.nominal.rms_mm);
    const MeanStd m = Summarize(rms);
    test.Set("rms_mm", m.mean);
    test.Set("rms_mm_std", m.std);
  }
  JsonValue out = JsonValue::Object();
  out.Set("test", test);
  return out;
}

JsonValue ParamsJson(const ParamMap& params) {
  JsonValue out = JsonValue::Object();
  for (const auto& item : params.values()) out.Set(item.first, ParamValueToString(item.second));
  return out;
}

JsonValue MetricsJson(const ExperimentResults& results) {
  const ExperimentConfig& config = results.config;
  JsonValue out = JsonValue::Object();
  out.Set("experiment", config.experiment);
  JsonValue protocol = JsonValue::Object();
  protocol.Set("kind", results.protocol_kind);
  protocol.Set("splits", results.num_splits);
  protocol.Set("seed", static_cast<long long>(config.seed));
  protocol.Set("leak_free", true);
  out.Set("protocol", protocol);
  const ProtocolResult& reference = results.variants.front().result;
  out.Set("nominal", PositionJson(reference, "nominal"));
  JsonValue geometric = PositionJson(reference, "geometric");
  geometric.Set("model", config.residual_source == "columns" ? std::string("columns")
                                                               : config.calibration.model);
  out.Set("geometric", geometric);
  JsonValue learners = JsonValue::Array();
  for (const VariantResult& v : results.variants) {
    JsonValue entry = JsonValue::Object();
    entry.Set("name", v.learner);
    entry.Set("variant", v.variant);
    entry.Set("diffusion", v.diffusion);
    entry.Set("tuned", v.variant == "tuned");
    entry.Set("leaky", v.variant == "leaky");
    if (v.variant == "leaky") {
      entry.Set("warning", "LEAKY ABLATION: ID-DE ran on all poses before the split; test poses "
                           "leaked into training. Not a valid accuracy estimate.");
    }
    JsonValue residual = JsonValue::Object();
    residual.Set("test", MeanStdJson(v.result, {{"mae", "residual_mae"},
                                                {"mse", "residual_mse"},
                                                {"r2", "residual_r2"}}));
    entry.Set("residual", residual);
    entry.Set("compensated", PositionJson(v.result, "compensated"));
    if (v.variant == "tuned") {
      JsonValue chosen = JsonValue::Array();
      for (const SplitOutcome& s : v.result.splits) chosen.Push(ParamsJson(s.tuned));
      entry.Set("tuned_params", chosen);
    }
    learners.Push(entry);
  }
  out.Set("learners", learners);
  // Paired comparisons over the same splits (lower is better; R^2 enters as -R^2).
  JsonValue comparisons = JsonValue::Array();
  for (const VariantResult& v : results.variants) {
    for (const char* other : {"none", "idde"}) {
      if (v.variant == other || v.variant == "leaky" || v.variant == "none") continue;
      if (std::string(other) == "idde" && v.variant != "tuned") continue;
      const VariantResult* b = internal::FindVariant(results, v.learner, other);
      if (b == nullptr) continue;
      JsonValue c = JsonValue::Object();
      c.Set("learner", v.learner);
      c.Set("a", v.variant);
      c.Set("b", other);
      for (const char* metric : {"residual_mse", "residual_r2", "compensated_mean_mm"}) {
        c.Set(metric, ToJson(CompareProtocols(v.result, b->result, metric)));
      }
      comparisons.Push(c);
    }
  }
  out.Set("paired_comparisons", comparisons);
  if (!results.ablation.empty()) {
    JsonValue ablation = JsonValue::Object();
    ablation.Set("learner", results.ablation_learner);
    ablation.Set("baseline_no_diffusion",
                 MeanStdJson(results.ablation_baseline, {{"mse", "residual_mse"},
                                                         {"r2", "residual_r2"},
                                                         {"compensated_mean_mm", "compensated_mean_mm"}}));
    JsonValue cells = JsonValue::Array();
    for (const AblationCell& cell : results.ablation) {
      JsonValue c = JsonValue::Object();
      JsonValue settings = JsonValue::Object();
      for (const ConfigOverride& o : cell.overrides) settings.Set(o.first, o.second);
      c.Set("settings", settings);
      c.Set("test", MeanStdJson(cell.result, {{"mae", "residual_mae"},
                                              {"mse", "residual_mse"},
                                              {"r2", "residual_r2"},
                                              {"compensated_mean_mm", "compensated_mean_mm"}}));
      cells.Push(c);
    }
    ablation.Set("cells", cells);
    out.Set("ablation", ablation);
  }
  out.Set("seconds", results.seconds);
  return out;
}

std::string PerSplitCsv(const ExperimentResults& results) {
  std::ostringstream csv;
  csv << "learner,variant,split";
  for (const std::string& m : MetricNames()) csv << "," << m;
  csv << "\n";
  char buffer[64];
  for (const VariantResult& v : results.variants) {
    std::vector<std::vector<double>> columns;
    for (const std::string& m : MetricNames()) columns.push_back(v.result.Values(m));
    for (size_t s = 0; s < v.result.splits.size(); ++s) {
      csv << v.learner << "," << v.variant << "," << s;
      for (const auto& column : columns) {
        std::snprintf(buffer, sizeof(buffer), ",%.10g", column[s]);
        csv << buffer;
      }
      csv << "\n";
    }
  }
  return csv.str();
}

std::string PredictionsCsv(const ExperimentResults& results) {
  std::ostringstream csv;
  csv << "id,split,learner,variant,pred_residual_x,pred_residual_y,pred_residual_z,"
         "compensated_x,compensated_y,compensated_z,measured_x,measured_y,measured_z\n";
  char buffer[512];
  for (const VariantResult& v : results.variants) {
    for (const SplitOutcome& s : v.result.splits) {
      for (size_t i = 0; i < s.test_ids.size(); ++i) {
        const auto& r = s.prediction.residual;
        const auto& c = s.prediction.compensated;
        std::snprintf(buffer, sizeof(buffer),
                      "%lld,%d,%s,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n",
                      s.test_ids[i], s.index, v.learner.c_str(), v.variant.c_str(), r(i, 0),
                      r(i, 1), r(i, 2), c(i, 0), c(i, 1), c(i, 2), s.measured(i, 0),
                      s.measured(i, 1), s.measured(i, 2));
        csv << buffer;
      }
    }
  }
  return csv.str();
}

}  // namespace

JsonValue MakeProvenance(const std::string& config_path,
                         const std::vector<ConfigOverride>& config_overrides,
                         const std::string& command_line, uint64_t seed, const std::string& start,
                         const std::string& end) {
  JsonValue out = JsonValue::Object();
  out.Set("idcal_version", IDCAL_VERSION);
  std::string commit = FirstLineOf("git rev-parse HEAD 2>/dev/null");
  if (commit.empty()) commit = "unknown (not a git checkout)";
  const std::string dirty = FirstLineOf("git status --porcelain --untracked-files=no 2>/dev/null | head -1");
  out.Set("git_commit", commit);
  out.Set("git_dirty", !dirty.empty());
  out.Set("config", config_path);
  JsonValue overrides = JsonValue::Array();
  for (const ConfigOverride& o : config_overrides) overrides.Push(o.first + "=" + o.second);
  out.Set("overrides", overrides);
  out.Set("command_line", command_line);
  out.Set("seed", static_cast<long long>(seed));
  char host[256] = {0};
  ::gethostname(host, sizeof(host) - 1);
  out.Set("host", std::string(host));
  out.Set("start_utc", start);
  out.Set("end_utc", end);
  JsonValue libs = JsonValue::Object();
  libs.Set("ceres", CERES_VERSION_STRING);
  libs.Set("eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                        "." + std::to_string(EIGEN_MINOR_VERSION));
  libs.Set("nlopt", std::to_string(nlopt::version_major()) + "." +
                        std::to_string(nlopt::version_minor()) + "." +
                        std::to_string(nlopt::version_bugfix()));
  libs.Set("xgboost", XgboostVersion());
  libs.Set("libsvm", std::to_string(libsvm_version));
  libs.Set("compiler", std::string("g++ ") + __VERSION__);
  out.Set("libraries", libs);
  return out;
}

std::string UtcTimestamp() { return UtcNow("%Y-%m-%dT%H:%M:%SZ"); }

ConfigOverride ParseSetArgument(const std::string& argument) {
  const size_t eq = argument.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set '" + argument + "': expected key=value (e.g. diffusion.mu=[0.98])");
  }
  return {argument.substr(0, eq), argument.substr(eq + 1)};
}

RunReport RunExperiment(const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string start = UtcTimestamp();
  // 1. Everything that can be wrong with the input, before anything is written.
  const ExperimentConfig config = LoadExperimentConfig(options.config_path, options.overrides);
  PoseDataset data = ReadPoseCsv(config.data.train);
  std::vector<TrainTestSplit> splits;
  std::string protocol_kind = config.split.kind;
  if (!config.data.test.empty()) {
    const PoseDataset test = ReadPoseCsv(config.data.test);
    const int num_train = data.NumPoses();
    data = PoseDataset::Concatenate(data, test);
    splits = {HoldoutSplit(num_train, test.NumPoses())};
    protocol_kind = "holdout";
  } else {
    SplitOptions split = config.split;
    split.seed = config.seed;
    splits = MakeSplits(split, data.NumPoses());
  }
  const PipelineConfig base = BasePipeline(config);
  std::vector<PipelineConfig> learner_configs;
  for (const LearnerEntry& entry : config.learners) {
    PipelineConfig p = base;
    p.learner = entry.name;
    p.learner_params = entry.params;
    try {
      p.Validate();
    } catch (const InputError& e) {
      throw InputError(config.source, entry.line, "learners", e.what());
    }
    learner_configs.push_back(p);
  }
  if (config.residual_source == "columns") {
    if (!data.residual || !data.calibrated) {
      throw InputError(config.data.train, 1, "residual_x",
                       "residuals.source: columns needs the residual_* and calibrated_* columns");
    }
  } else if (data.NumJoints() != RobotPreset(config.calibration.robot).NumJoints()) {
    throw InputError(config.data.train, 1, "q" + std::to_string(data.NumJoints()),
                     "data have " + std::to_string(data.NumJoints()) + " joints, robot '" +
                         config.calibration.robot + "' has " +
                         std::to_string(RobotPreset(config.calibration.robot).NumJoints()));
  }
  const std::string run_path = options.out_dir.empty() ? FreshRunDirectory(config.experiment)
                                                       : options.out_dir;
  RunDirectory run = RunDirectory::Create(run_path, options.force);

  try {
    run.WriteFile("config.resolved.yaml", ResolvedConfigYaml(config));
    ExperimentResults results;
    results.config = config;
    results.protocol_kind = protocol_kind;
    results.num_splits = static_cast<int>(splits.size());
    const int threads = config.threads;
    // 2. Stage 1 once per split, shared by every learner and variant.
    const std::vector<GeometricStage> geometries =
        FitSplitGeometries(data, splits, base, threads);
    ProtocolOptions protocol;
    protocol.num_threads = threads;
    protocol.progress = options.progress;
    protocol.seed = config.seed;
    protocol.geometries = &geometries;
    // 3. Learners: without diffusion, with ID-DE, tuned, and the leaky ablation when asked.
    for (const PipelineConfig& p : learner_configs) {
      PipelineConfig none = p;
      none.diffusion_enabled = false;
      results.variants.push_back({p.learner, "none", false, RunProtocol(data, splits, none, protocol)});
      if (p.diffusion_enabled) {
        results.variants.push_back({p.learner, "idde", true, RunProtocol(data, splits, p, protocol)});
      }
      if (TunesLearner(config, p.learner)) {
        ProtocolOptions tuned = protocol;
        tuned.tuning = MakeTuning(config, 1);
        results.variants.push_back({p.learner, "tuned", p.diffusion_enabled,
                                    RunProtocol(data, splits, p, tuned)});
      }
      if (config.outputs.leaky_ablation && p.diffusion_enabled) {
        ProtocolOptions leaky = protocol;
        leaky.leaky = true;
        leaky.geometries = nullptr;
        results.variants.push_back({p.learner, "leaky", true, RunProtocol(data, splits, p, leaky)});
      }
    }
    // 4. The ablation grid, for one learner.
    if (!config.ablation.axes.empty()) {
      results.ablation_learner = config.ablation.learner;
      ParamMap ablation_params;
      for (const LearnerEntry& entry : config.learners) {
        if (entry.name == config.ablation.learner) ablation_params = entry.params;
      }
      bool own_geometry = false;
      for (const auto& axis : config.ablation.axes) own_geometry |= AxisTouchesGeometry(axis.first);
      std::vector<std::vector<ConfigOverride>> combos = {{}};
      for (const auto& axis : config.ablation.axes) {
        std::vector<std::vector<ConfigOverride>> next;
        for (const auto& combo : combos) {
          for (const std::string& value : axis.second) {
            std::vector<ConfigOverride> c = combo;
            c.push_back({axis.first, value});
            next.push_back(c);
          }
        }
        combos = next;
      }
      PipelineConfig baseline = base;
      baseline.learner = config.ablation.learner;
      baseline.learner_params = ablation_params;
      baseline.diffusion_enabled = false;
      results.ablation_baseline = RunProtocol(data, splits, baseline, protocol);
      for (const auto& combo : combos) {
        std::vector<ConfigOverride> all = options.overrides;
        all.insert(all.end(), combo.begin(), combo.end());
        const ExperimentConfig cell_config = LoadExperimentConfig(options.config_path, all);
        PipelineConfig p = BasePipeline(cell_config);
        p.learner = config.ablation.learner;
        p.learner_params = ablation_params;
        ProtocolOptions cell_protocol = protocol;
        if (own_geometry) cell_protocol.geometries = nullptr;
        results.ablation.push_back({combo, RunProtocol(data, splits, p, cell_protocol)});
      }
    }
    results.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // 5. Outputs; metrics.json and provenance last.
    run.WriteFile("per_split.csv", PerSplitCsv(results));
    run.WriteFile("predictions.csv", PredictionsCsv(results));
    JsonValue tuning_log = JsonValue::Array();
    for (const VariantResult& v : results.variants) {
      if (v.variant != "tuned") continue;
      for (const SplitOutcome& s : v.result.splits) {
        JsonValue entry = ToJson(s.tuning);
        entry.Set("learner", v.learner);
        entry.Set("split", s.index);
        tuning_log.Push(entry);
      }
    }
    if (tuning_log.Size() > 0) run.WriteFile("tuning_log.json", tuning_log.Dump() + "\n");
    RunReport report;
    report.summary = internal::WriteTablesAndFigures(results, &run);
    run.WriteFile("metrics.json", MetricsJson(results).Dump() + "\n");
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
