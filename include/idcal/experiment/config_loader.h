// Reading experiment configurations (YAML) into ExperimentConfig, and describing their keys.
//
// Every key is declared once, in src/experiment/config_schema.cc, with its type, bounds or
// choices and description; the parser's checks, DescribeConfigKeys, ConfigKeysMarkdown (committed
// as configs/README.md) and ResolvedConfigYaml all come from that one table, and the defaults
// from the ExperimentConfig structs.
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

// Reads the YAML file at `path`, applies `overrides` in order (each replaces or creates its key in
// the parsed tree before anything is checked), and validates everything: unknown keys, types,
// bounds, choices, learner parameters (CreateRegressor), the loss (ParseLossSpec), the tuning
// setup and every ablation value. Relative data paths are kept as written. Throws InputError.
ExperimentConfig LoadExperimentConfig(const std::string& path,
                                      const std::vector<ConfigOverride>& overrides = {});

// The same for YAML text; `source_name` stands for the file in messages and config.source.
ExperimentConfig ParseExperimentConfig(const std::string& yaml_text, const std::string& source_name,
                                       const std::vector<ConfigOverride>& overrides = {});

// Every declared key path, in document order ("experiment", "data", "data.train", ...; list
// entries as "learners[].name", the ablation axes as "ablation.<path>").
std::vector<std::string> ConfigKeyPaths();

// A plain-text table of every key (path, type, default, allowed values / bounds, description),
// followed by each learner's parameters (for `idcal config --describe`).
std::string DescribeConfigKeys();

// The same as a Markdown document: a title, a short introduction, one table per section and the
// learners with their parameters (configs/README.md).
std::string ConfigKeysMarkdown();

// The effective configuration (as returned by the parser) with every default filled in, as YAML
// that ParseExperimentConfig reads back to an equal configuration. The first line is a comment
// naming config.source.
std::string ResolvedConfigYaml(const ExperimentConfig& config);

}  // namespace idcal

#endif  // IDCAL_EXPERIMENT_CONFIG_LOADER_H_
