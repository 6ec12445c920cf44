// The evaluation study of issue 4 on the shipped UR10 poses:
//  A. every learner over the same R random splits: no diffusion, leak-free ID-DE, and the leaky
//     ablation (ID-DE before the split), with paired statistics ID-DE vs none;
//  B. tuned pipelines (inner 5-fold grid over learner and diffusion settings, on each training
//     part only) for GBDT and for the learner with the best leak-free ID-DE result;
//  C. the cost of a paper-sized grid: 162 GBDT settings x 5 folds x 3 axes on all poses, with 1
//     and 2 threads, and NLopt with the same evaluation budget, with the CV score each reaches.
// Writes summary.md, metrics.json and per_split.csv into a new directory (atomically).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include "idcal/cli/flags.h"
#include "idcal/core/error.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/csv_reader.h"
#include "idcal/evaluation/protocol.h"
#include "idcal/regression/regressor_factory.h"
#include "idcal/tuning/grid_search.h"

namespace idcal {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string F(double v, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof(b), "%.*f", digits, v);
  return b;
}

std::string MeanStd(const ProtocolResult& r, const std::string& metric, int digits = 3) {
  const idcal::MeanStd s = Summarize(r.Values(metric));
  return F(s.mean, digits) + " ± " + F(s.std, digits);
}

// A small grid per learner for the tuned pipelines; every grid also decides whether to add the
// 65 ID-DE samples (diffusion.samples 0 = real samples only).
ParamGrid TuningGrid(const std::string& learner) {
  ParamGrid grid;
  if (learner == "gbdt") {
    grid.Add("learner.n_estimators", {50LL, 100LL, 200LL}).Add("learner.learning_rate", {0.05, 0.1})
        .Add("learner.max_depth", {2LL, 3LL});
  } else if (learner == "xgboost") {
    grid.Add("learner.max_depth", {2LL, 4LL, 6LL}).Add("learner.learning_rate", {0.1, 0.3});
  } else if (learner == "random_forest") {
    grid.Add("learner.max_depth", {0LL, 4LL}).Add("learner.min_samples_leaf", {1LL, 3LL});
  } else if (learner == "svr") {
    grid.Add("learner.C", {0.3, 1.0, 3.0}).Add("learner.epsilon", {0.03, 0.1});
  } else if (learner == "gpr") {
    grid.Add("learner.kernel", {std::string("rbf"), std::string("matern52")});
  } else if (learner == "mlp") {
    grid.Add("learner.hidden1", {16LL, 32LL}).Add("learner.alpha", {1e-4, 1e-2});
  } else if (learner == "sgd") {
    grid.Add("learner.alpha", {1e-4, 1e-2});
  } else {
    grid.Add("learner.alpha_1", {1e-6, 1e-3});
  }
  grid.Add("diffusion.samples", {0LL, 65LL});
  return grid;
}

// The paper-sized GBDT grid: 3 x 3 x 3 x 2 x 3 = 162 settings (the paper does not list its grid).
ParamGrid PaperGrid() {
  ParamGrid grid;
  grid.Add("learner.n_estimators", {50LL, 100LL, 200LL})
      .Add("learner.learning_rate", {0.01, 0.1, 0.2})
      .Add("learner.max_depth", {2LL, 3LL, 5LL})
      .Add("learner.min_samples_split", {2LL, 4LL})
      .Add("learner.subsample", {0.6, 0.8, 1.0});
  return grid;
}

int Run(const std::vector<std::string>& args) {
  cli::FlagSet flags("protocol_study", "Leak-free evaluation and tuning study (issue 4).");
  flags.Add({"data", "FILE", "pose CSV", "data/ur10/ur10_laser_tracker.csv"})
      .Add({"splits", "R", "random splits", "30"})
      .Add({"train-size", "N", "training poses per split", "42"})
      .Add({"seed", "S", "seed of the splits", "0"})
      .Add({"threads", "T", "threads (0 = all cores)", "0"})
      .Add({"skip-grid-timing", "", "skip part C", ""})
      .Add({"out", "DIR", "new output directory", "", true})
      .Add({"force", "", "replace DIR", ""});
  flags.Parse(args);
  if (flags.HelpRequested()) {
    std::cout << flags.Help();
    return 0;
  }
  const PoseDataset data = ReadPoseCsv(flags.Get("data"));
  const int threads = flags.GetInt("threads");
  RunDirectory run = RunDirectory::Create(flags.Get("out"), flags.GetSwitch("force"));
  const std::vector<TrainTestSplit> splits = RandomSplits(
      data.NumPoses(), flags.GetInt("train-size"), flags.GetInt("splits"), flags.GetUnsigned("seed"));

  PipelineConfig base;
  base.geometric_model = "mcpc";
  base.calibrator.compute_covariance = false;
  base.diffusion.mu = {0.99};
  base.diffusion.samples = 65;
  ProtocolOptions options;
  options.num_threads = threads;
  options.progress = &std::cerr;

  std::ostringstream md, csv;
  JsonValue metrics = JsonValue::Object();
  csv << "learner,pipeline,split,compensated_mean_mm,compensated_max_mm,residual_mae,residual_mse,"
         "residual_r2,geometric_mean_mm\n";
  const auto add_csv = [&csv](const std::string& learner, const std::string& pipeline,
                              const ProtocolResult& r) {
    for (const SplitOutcome& s : r.splits) {
      csv << learner << "," << pipeline << "," << s.index << "," << s.compensated.mean_mm << ","
          << s.compensated.max_mm << "," << s.residual.mean_mae << "," << s.residual.mean_mse
          << "," << s.residual.mean_r2 << "," << s.geometric.mean_mm << "\n";
    }
  };

  // Part A.
  md << "# Protocol study on " << data.source << " (" << data.NumPoses() << " poses, "
     << splits.size() << " random " << flags.Get("train-size") << "/"
     << data.NumPoses() - flags.GetInt("train-size") << " splits, seed " << flags.Get("seed")
     << ")\n\nGeometry: MCPC calibrated on each training part. ID-DE: normal membership, MTD skew, "
        "mu = 0.99, 65 virtual samples, weights on. Learners with default parameters.\n\n";
  md << "## A. No diffusion vs leak-free ID-DE vs the leaky ablation\n\n";
  md << "| learner | pipeline | residual MAE [mm] | residual MSE [mm²] | residual R² | compensated "
        "mean [mm] | compensated max [mm] |\n|---|---|---|---|---|---|---|\n";
  JsonValue part_a = JsonValue::Object();
  std::map<std::string, ProtocolResult> idde_results, none_results;
  std::string best_learner;
  double best_error = 1e300;
  std::ostringstream paired;
  paired << "\nPaired, ID-DE against none over the same splits (a = ID-DE; lower is better; "
            "Wilcoxon signed-rank, two-sided; R² enters as -R² so that lower is better there too):\n\n| learner | metric | mean difference | ID-DE wins "
            "| none wins | p |\n|---|---|---|---|---|---|\n";
  for (const std::string& learner : RegressorNames()) {
    PipelineConfig config = base;
    config.learner = learner;
    PipelineConfig none = config;
    none.diffusion_enabled = false;
    const ProtocolResult r_none = RunProtocol(data, splits, none, options);
    const ProtocolResult r_idde = RunProtocol(data, splits, config, options);
    ProtocolOptions leaky = options;
    leaky.leaky = true;
    const ProtocolResult r_leaky = RunProtocol(data, splits, config, leaky);
    JsonValue entry = JsonValue::Object();
    entry.Set("none", SummarizeProtocol(r_none));
    entry.Set("idde", SummarizeProtocol(r_idde));
    entry.Set("leaky_idde", SummarizeProtocol(r_leaky));
    JsonValue comparisons = JsonValue::Object();
    for (const std::string& metric : {std::string("residual_mse"), std::string("residual_r2"),
                                      std::string("compensated_mean_mm")}) {
      const PairedComparison c = CompareProtocols(r_idde, r_none, metric);
      comparisons.Set(metric, ToJson(c));
      const std::string label = metric == "residual_r2" ? "-R² (residual)" : metric;
      paired << "| " << learner << " | " << label << " | " << F(c.mean_difference, 4) << " | "
             << c.wins_a << " | " << c.wins_b << " | " << F(c.wilcoxon.p_value, 4) << " |\n";
    }
    entry.Set("idde_vs_none", comparisons);
    part_a.Set(learner, entry);
    for (const auto& [name, r] : {std::pair<std::string, const ProtocolResult*>{"none", &r_none},
                                  {"ID-DE", &r_idde}, {"LEAKY ID-DE", &r_leaky}}) {
      md << "| " << learner << " | " << name << " | " << MeanStd(*r, "residual_mae") << " | "
         << MeanStd(*r, "residual_mse") << " | " << MeanStd(*r, "residual_r2") << " | "
         << MeanStd(*r, "compensated_mean_mm") << " | " << MeanStd(*r, "compensated_max_mm")
         << " |\n";
    }
    add_csv(learner, "none", r_none);
    add_csv(learner, "idde", r_idde);
    add_csv(learner, "leaky_idde", r_leaky);
    const double error = Summarize(r_idde.Values("compensated_mean_mm")).mean;
    if (error < best_error) {
      best_error = error;
      best_learner = learner;
    }
    idde_results.emplace(learner, r_idde);
    none_results.emplace(learner, r_none);
  }
  const ProtocolResult& any = idde_results.begin()->second;
  md << "\nGeometric calibration alone (MCPC): compensated = geometric, mean "
     << MeanStd(any, "geometric_mean_mm") << " mm; nominal " << MeanStd(any, "nominal_mean_mm")
     << " mm.\n" << paired.str();
  metrics.Set("learners", part_a);

  // Part B.
  md << "\n## B. Tuned (inner 5-fold grid on each training part; learner settings and "
        "diffusion.samples in {0, 65})\n\n| learner | pipeline | residual MSE | residual R² | "
        "compensated mean [mm] | paired vs ID-DE default (mean diff, wins/losses, p) |\n"
        "|---|---|---|---|---|---|\n";
  JsonValue part_b = JsonValue::Object();
  std::vector<std::string> tuned_learners = {"gbdt"};
  if (best_learner != "gbdt") tuned_learners.push_back(best_learner);
  for (const std::string& learner : tuned_learners) {
    PipelineConfig config = base;
    config.learner = learner;
    ProtocolOptions tuned_options = options;
    tuned_options.tuning.method = "grid";
    tuned_options.tuning.inner_folds = 5;
    tuned_options.tuning.grid = TuningGrid(learner);
    const auto t0 = Clock::now();
    const ProtocolResult r_tuned = RunProtocol(data, splits, config, tuned_options);
    const double seconds = Since(t0);
    const PairedComparison c =
        CompareProtocols(r_tuned, idde_results.at(learner), "compensated_mean_mm");
    const PairedComparison c_none =
        CompareProtocols(r_tuned, none_results.at(learner), "compensated_mean_mm");
    md << "| " << learner << " | tuned | " << MeanStd(r_tuned, "residual_mse") << " | "
       << MeanStd(r_tuned, "residual_r2") << " | " << MeanStd(r_tuned, "compensated_mean_mm")
       << " | " << F(c.mean_difference, 4) << ", " << c.wins_a << "/" << c.wins_b << ", p "
       << F(c.wilcoxon.p_value, 4) << " |\n";
    std::map<std::string, int> choices;
    for (const SplitOutcome& s : r_tuned.splits) {
      std::string key;
      for (const auto& item : s.tuned.values()) {
        key += (key.empty() ? "" : ", ") + item.first + "=" + ParamValueToString(item.second);
      }
      ++choices[key];
    }
    JsonValue entry = JsonValue::Object();
    entry.Set("tuned", SummarizeProtocol(r_tuned));
    entry.Set("tuned_vs_idde", ToJson(c));
    entry.Set("tuned_vs_none", ToJson(c_none));
    entry.Set("seconds", seconds);
    JsonValue choice_json = JsonValue::Object();
    for (const auto& [k, n] : choices) choice_json.Set(k, n);
    entry.Set("choices", choice_json);
    part_b.Set(learner, entry);
    add_csv(learner, "tuned", r_tuned);
    md << "\n" << learner << " tuned vs none: mean difference " << F(c_none.mean_difference, 4)
       << " mm, wins " << c_none.wins_a << "/" << c_none.wins_b << ", p "
       << F(c_none.wilcoxon.p_value, 4) << "; " << F(seconds, 1) << " s for "
       << splits.size() << " splits. Settings chosen:\n";
    for (const auto& [k, n] : choices) md << "- " << n << "× " << k << "\n";
    md << "\n";
  }
  metrics.Set("tuned", part_b);

  // Part C.
  if (!flags.GetSwitch("skip-grid-timing")) {
    md << "\n## C. Cost of a paper-sized grid (162 GBDT settings × 5 folds × 3 axes, all "
       << data.NumPoses() << " poses, residual columns, no diffusion)\n\n"
       << "| search | threads | evaluations | seconds | best CV MSE (mean over axes) |\n"
          "|---|---|---|---|---|\n";
    PipelineConfig config = base;
    config.residuals = ResidualSource::kColumns;
    config.diffusion_enabled = false;
    JsonValue part_c = JsonValue::Array();
    for (int t : {1, 2}) {
      TuningConfig tuning;
      tuning.method = "grid";
      tuning.grid = PaperGrid();
      tuning.num_threads = t;
      const auto t0 = Clock::now();
      const TunedPipeline tuned = TunePipeline(config, tuning, data, 0);
      const double seconds = Since(t0);
      md << "| grid | " << t << " | " << tuned.summary.evaluations.size() << " | " << F(seconds, 2)
         << " | " << F(tuned.summary.best_score, 5) << " |\n";
      JsonValue e = JsonValue::Object();
      e.Set("search", "grid");
      e.Set("threads", t);
      e.Set("seconds", seconds);
      e.Set("best_score", tuned.summary.best_score);
      e.Set("best", ToJson(tuned.summary.best_params));
      part_c.Push(e);
    }
    TuningConfig tuning;
    tuning.method = "nlopt";
    tuning.space = SearchSpace(
        {{"learner.n_estimators", SearchDimension::Kind::kInteger, 50, 200, false, {}},
         {"learner.learning_rate", SearchDimension::Kind::kContinuous, 0.01, 0.2, true, {}},
         {"learner.max_depth", SearchDimension::Kind::kInteger, 2, 5, false, {}},
         {"learner.min_samples_split", SearchDimension::Kind::kInteger, 2, 4, false, {}},
         {"learner.subsample", SearchDimension::Kind::kContinuous, 0.6, 1.0, false, {}}});
    tuning.nlopt.algorithm = "GN_DIRECT_L";
    tuning.nlopt.max_evaluations = 122;
    tuning.nlopt.local_algorithm = "LN_BOBYQA";
    tuning.nlopt.local_evaluations = 40;
    const auto t0 = Clock::now();
    const TunedPipeline tuned = TunePipeline(config, tuning, data, 0);
    const double seconds = Since(t0);
    md << "| NLopt GN_DIRECT_L (122) + LN_BOBYQA (40) | 1 | " << tuned.summary.evaluations.size()
       << " | " << F(seconds, 2) << " | " << F(tuned.summary.best_score, 5) << " |\n";
    md << "\nscikit-learn's GridSearchCV over 162 GBDT settings took 55 s single-threaded "
          "(fixtures README).\n";
    JsonValue e = JsonValue::Object();
    e.Set("search", tuned.summary.method);
    e.Set("threads", 1);
    e.Set("seconds", seconds);
    e.Set("best_score", tuned.summary.best_score);
    e.Set("best", ToJson(tuned.summary.best_params));
    part_c.Push(e);
    metrics.Set("grid_timing", part_c);
  }

  run.WriteFile("summary.md", md.str());
  run.WriteFile("metrics.json", metrics.Dump() + "\n");
  run.WriteFile("per_split.csv", csv.str());
  run.Commit();
  std::cout << md.str() << "\nwrote " << run.final_path() << "\n";
  return 0;
}

}  // namespace
}  // namespace idcal

int main(int argc, char** argv) {
  try {
    return idcal::Run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const idcal::InputError& e) {
    std::cerr << "protocol_study: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "protocol_study: internal error: " << e.what() << "\n";
    return 1;
  }
}
