// An experiment as plain structs (no YAML types): what `idcal run CONFIG.yaml` executes.
// The YAML keys, their defaults, bounds and descriptions are declared once in
// src/experiment/config_schema.cc; LoadExperimentConfig (config_loader.h) fills these structs.
#ifndef IDCAL_EXPERIMENT_EXPERIMENT_CONFIG_H_
#define IDCAL_EXPERIMENT_EXPERIMENT_CONFIG_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "idcal/core/params.h"
#include "idcal/data/split.h"

namespace idcal {

// A dotted key path and a YAML value, e.g. {"diffusion.mu", "[0.98]"}: a --set override, or one
// value of an ablation axis.
using ConfigOverride = std::pair<std::string, std::string>;

struct LearnerEntry {
  std::string name;  // factory name (RegressorNames())
  ParamMap params;   // every other key of the entry, typed from the YAML scalar
  int line = 0;      // 1-based line of the entry in the config file (for messages)
};

// One dimension of an NLopt search (tuning.space).
struct SpaceEntry {
  std::string key;   // learner.<name> or diffusion.<name>
  std::string kind;  // "continuous" | "integer" | "choice"
  double lower = 0, upper = 1;
  bool log = false;
  std::vector<std::string> choices;
};

struct ExperimentConfig {
  std::string source;  // the config file
  std::string experiment = "ur10_paper";
  uint64_t seed = 0;
  int threads = 0;  // 0 = all cores

  struct Data {
    std::string train = "data/ur10/ur10_laser_tracker.csv";
    std::string test;  // empty (YAML null) = use `split`; else the hold-out protocol
  } data;

  SplitOptions split;  // split.seed is set from `seed`

  struct Calibration {
    std::string model = "mcpc";  // dh | mdh | poe | cpc | mcpc | none
    std::string robot = "ur10";
    std::string loss = "none";   // ParseLossSpec syntax
  } calibration;

  std::string residual_source = "calibration";  // calibration | columns

  struct Diffusion {
    bool enabled = true;
    std::string membership = "normal";
    std::string skew = "mtd";
    std::vector<double> mu = {0.99};
    int samples = 65;  // -1 = all candidates
    bool weights = true;
    bool printed_eq7 = false;
    double plateau_fraction = 0.5;
  } diffusion;

  std::vector<LearnerEntry> learners;

  struct Tuning {
    std::string method = "none";  // none | grid | nlopt
    bool per_axis = false;
    int inner_folds = 5;
    std::vector<std::string> learners;  // names to tune; empty = every configured learner
    // grid: key -> values (YAML text of each value, typed like learner params)
    std::vector<std::pair<std::string, std::vector<ParamValue>>> grid;
    // nlopt
    std::vector<SpaceEntry> space;
    std::string algorithm = "GN_DIRECT_L";
    int max_evaluations = 100;
    std::string local_algorithm;  // "" = none
    int local_evaluations = 0;
  } tuning;

  // A grid of overrides: every combination of the axes' values is run (for ablation.learner).
  struct Ablation {
    std::vector<std::pair<std::string, std::vector<std::string>>> axes;  // path -> YAML values
    std::string learner = "gbdt";
  } ablation;

  struct Outputs {
    bool leaky_ablation = false;  // also run the named leaky ablation (diffusion before split)
    bool figures = true;          // PNG figures via gnuplot
  } outputs;
};

}  // namespace idcal

#endif  // IDCAL_EXPERIMENT_EXPERIMENT_CONFIG_H_
