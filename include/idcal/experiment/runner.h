// `idcal run`: executes an experiment config end to end and writes a new run directory:
//   config.resolved.yaml  every key with its effective value
//   calibration           per kinematic model: rank, condition number, in-sample and held-out
//                         errors (metrics.json; tables/calibration.*)
//   provenance.json       git commit, seed, versions of idcal and its libraries, host, times,
//                         command line
//   metrics.json          protocol, nominal / geometric errors, one entry per learner and
//                         variant (none | idde | tuned | leaky) with residual and compensated test
//                         metrics (mean over splits, with "std"), and the ablation grid
//                         and paired comparisons (ID-DE vs none, tuned vs ID-DE / none: mean
//                         difference, splits won, Wilcoxon p)
//   per_split.csv         every metric of every variant on every split
//   tuning_log.json       every evaluation of every split's inner tuning (tuned runs)
//   calibrations/M.json   per calibrated model M, its fit on every training row as `idcal
//                         calibrate` reports it (GeometricFit::ToJson; data.test as its test part)
//   predictions.csv       id, split, learner, variant, predicted residual, compensated and
//                         measured position of every test pose
//   tables/               Markdown, CSV and LaTeX tables;  figures/  PNG figures (gnuplot)
// The directory appears complete or not at all; on an internal failure the partial output is
// moved to "<dir>.failed-..." with FAILED.txt.
#ifndef IDCAL_EXPERIMENT_RUNNER_H_
#define IDCAL_EXPERIMENT_RUNNER_H_

#include <ostream>
#include <string>
#include <vector>

#include "idcal/experiment/experiment_config.h"

namespace idcal {

struct RunOptions {
  std::string config_path;
  std::vector<ConfigOverride> overrides;  // --set key=value
  // Empty: results/<experiment>/<UTC time>[-n] under the current directory (a fresh name).
  std::string out_dir;
  bool force = false;                 // replace a non-empty out_dir
  std::ostream* progress = nullptr;   // progress lines (stderr in the CLI)
  std::string command_line;           // recorded in provenance.json
};

struct RunReport {
  std::string run_dir;
  double seconds = 0;
  std::string summary;  // the main table as Markdown, for the terminal
  std::vector<std::string> warnings;  // of the fits on all training rows (also in metrics.json)
  // "geometry mcpc 3.8 s (splits) + 5.8 s (all rows); map+xgboost none 0.9 s; ..." (metrics.json
  // timings has them all).
  std::string timings;
};

// Throws InputError for a bad config or data (before anything is written) and rethrows internal
// failures after moving the partial directory aside.
RunReport RunExperiment(const RunOptions& options);

}  // namespace idcal

#endif  // IDCAL_EXPERIMENT_RUNNER_H_
