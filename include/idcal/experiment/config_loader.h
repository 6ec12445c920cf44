// Reading YAML experiment configurations into ExperimentConfig, and describing their keys.
//
// Every key is declared once, by the struct that holds it (ExperimentConfig::DeclareFields and
// the library structs it names); the parser's checks, DescribeConfigKeys, ConfigKeysMarkdown
// (committed as configs/README.md) and ResolvedConfigYaml all walk those declarations.
//
// Errors are InputError with the file, the 1-based line of the offending value, the dotted key
// ("split.kind", "learners[1]") and a message; a value from a --set override is reported as
// line 0 with field "--set PATH".
#ifndef IDCAL_EXPERIMENT_CONFIG_LOADER_H_
#define IDCAL_EXPERIMENT_CONFIG_LOADER_H_

#include <string>
#include <vector>

#include "idcal/experiment/experiment_config.h"

namespace idcal {

// Limits of what a config may ask for (each exceeded one is an error naming the key).
constexpr long long kMaxAblationCells = 10000;

// Reads the YAML file at `path`, applies `overrides` in order (each replaces or creates its key in
// the parsed tree before anything is checked), and validates everything: unknown keys, types,
// bounds, choices, learner parameters, the loss, the tuning setup and every ablation value.
// Relative data paths are kept as written. A directory or an empty file is not a config.
// Throws InputError.
ExperimentConfig LoadExperimentConfig(const std::string& path,
                                      const std::vector<ConfigOverride>& overrides = {});

// The same for YAML text (which may be empty: every key takes its default); `source_name` stands
// for the file in messages and config.source.
ExperimentConfig ParseExperimentConfig(const std::string& yaml_text, const std::string& source_name,
                                       const std::vector<ConfigOverride>& overrides = {});

// One cell of the ablation grid: the experiment with the given axis values applied (as
// overrides of its tree, without the ablation section).
struct AblationCell {
  std::vector<ConfigOverride> settings;  // axis path -> value (YAML flow text)
  ExperimentConfig config;
};
// Every combination of the ablation axes, last axis fastest.
std::vector<AblationCell> AblationCells(const ExperimentConfig& config);

// Whether `path` is a key that a --set override or an ablation axis can address.
bool IsOverridableKey(const std::string& path);

// "" when an ablation axis over the key `path` is applied to its cells, else why it cannot be an
// axis. A cell is evaluated on the primary study's data and splits, so only the pipeline's keys
// (calibration, residuals, diffusion, learners; tuning when `tuned`) can vary: an axis over
// data.*, split.*, seed or an output would give every cell the same result.
std::string AblationAxisRefusal(const std::string& path, bool tuned);

// What an ablation cell of `config` runs: the pipeline of its first model with the ablation
// learner (the cell's entry of that name when an axis changes it), and the tuning options
// (the cell's, used when ablation.tuned).
struct AblationCellSetup {
  PipelineConfig pipeline;
  TuningOptions tuning;
};
AblationCellSetup AblationSetup(const ExperimentConfig& config, const ExperimentConfig& cell);

// `config` with the key `path` of its tree set to `value` (named `origin` in messages) and
// without its ablation section, read and checked as a config file is (the ablation's own checks
// aside). Throws InputError.
ExperimentConfig WithKey(const ExperimentConfig& config, const std::string& path,
                         const ConfigNode& value, const std::string& origin);

// Parses "key=value" (the value is YAML). Throws InputError on a missing '='.
ConfigOverride ParseSetArgument(const std::string& argument);

// Every declared key path, in document order ("experiment", "data", "data.train", ...; list
// entries as "learners[].name", the ablation axes as "ablation.<config key>").
std::vector<std::string> ConfigKeyPaths();

// A plain-text table of every key (path, type, default, allowed values / bounds, description),
// followed by each learner's parameters (for `idcal config --describe`).
std::string DescribeConfigKeys();

// The same as a Markdown document: a title, a short introduction, one table per section and the
// learners with their parameters (configs/README.md).
std::string ConfigKeysMarkdown();

// The effective configuration with every default filled in, as YAML that ParseExperimentConfig
// reads back to an equal configuration. The first line is a comment naming config.source.
std::string ResolvedConfigYaml(const ExperimentConfig& config);

}  // namespace idcal

#endif  // IDCAL_EXPERIMENT_CONFIG_LOADER_H_
