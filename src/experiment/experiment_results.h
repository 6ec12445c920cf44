// What an experiment run computed, handed from the runner to the table and figure writers.
// Internal to the experiment library.
#ifndef IDCAL_SRC_EXPERIMENT_EXPERIMENT_RESULTS_H_
#define IDCAL_SRC_EXPERIMENT_EXPERIMENT_RESULTS_H_

#include <string>
#include <vector>

#include "idcal/core/run_directory.h"
#include "idcal/evaluation/protocol.h"
#include "idcal/experiment/experiment_config.h"

namespace idcal {
namespace internal {

// One learner under one variant of the pipeline.
struct VariantResult {
  std::string learner;
  std::string variant;  // "none" | "idde" | "tuned" | "leaky"
  bool diffusion = false;
  ProtocolResult result;
};

// One cell of the ablation grid.
struct AblationCell {
  std::vector<ConfigOverride> overrides;  // axis path -> value
  ProtocolResult result;
};

struct ExperimentResults {
  ExperimentConfig config;
  std::string protocol_kind;
  int num_splits = 0;
  std::vector<VariantResult> variants;  // config order, none before idde before tuned before leaky
  std::vector<AblationCell> ablation;   // in grid order (last axis fastest)
  std::string ablation_learner;
  ProtocolResult ablation_baseline;     // the ablation learner without diffusion
  double seconds = 0;
};

// The first result with this learner and variant, or null.
const VariantResult* FindVariant(const ExperimentResults& results, const std::string& learner,
                                 const std::string& variant);

// Writes figures/ (PNG through gnuplot, with the CSV and script behind each).
void WriteFigures(const ExperimentResults& results, RunDirectory* run);

// Writes tables/ and (when config.outputs.figures) figures/; returns the main table as Markdown.
std::string WriteTablesAndFigures(const ExperimentResults& results, RunDirectory* run);

}  // namespace internal
}  // namespace idcal

#endif  // IDCAL_SRC_EXPERIMENT_EXPERIMENT_RESULTS_H_
