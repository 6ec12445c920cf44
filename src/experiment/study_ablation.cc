// The ablation study: a grid of config overrides (ablation.<key>: [values], every combination,
// last axis fastest), each cell evaluated for one learner on the first model over the splits of
// the primary study, against that learner without ID-DE.
#include <string>
#include <utility>
#include <vector>

#include "idcal/core/config_node.h"
#include "idcal/core/error.h"
#include "idcal/experiment/config_loader.h"
#include "study.h"

namespace idcal {
namespace internal {
namespace {

// Ablation axes that change stage 1 need their own geometry.
bool CellKeepsGeometry(const ExperimentConfig& config, const ExperimentConfig& cell) {
  return config.Pipeline(0, -1).SameGeometry(cell.Pipeline(0, -1)) &&
         config.data.train == cell.data.train && config.data.test == cell.data.test &&
         config.seed == cell.seed &&
         ToJsonText(config.tree.Find("split") ? *config.tree.Find("split") : ConfigNode(), 0) ==
             ToJsonText(cell.tree.Find("split") ? *cell.tree.Find("split") : ConfigNode(), 0);
}

// The baseline (the learner without ID-DE) and every cell.
void EvaluateAblation(const ExperimentConfig& config, const StudyInputs& in,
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

class AblationStudy final : public Study {
 public:
  StudyKind kind() const override { return StudyKind::kAblation; }

  // Every axis is a config key with at least one value, the grid is bounded, and each value of
  // each axis gives a valid config alone.
  void Validate(const ExperimentConfig& config) const override {
    long long cells = config.ablation.axes.empty() ? 0 : 1;
    for (const auto& axis : config.ablation.axes) {
      const std::string field = "ablation." + axis.first;
      if (!IsOverridableKey(axis.first) || axis.first.rfind("ablation", 0) == 0) {
        config.Fail(field, "unknown ablation axis '" + axis.first +
                               "' (an axis is a config key such as diffusion.mu, "
                               "diffusion.samples, learners)");
      }
      if (axis.second.empty()) config.Fail(field, "needs at least one value");
      cells *= static_cast<long long>(axis.second.size());
      if (cells > kMaxAblationCells) {
        config.Fail(field, "the ablation grid has more than " + std::to_string(kMaxAblationCells) +
                               " cells");
      }
    }
    if (config.ablation.tuned && config.tuning.method == TuningMethod::kNone) {
      config.Fail("ablation.tuned", "a tuned ablation needs tuning.method grid or nlopt");
    }
    if (!config.ablation.axes.empty() && config.learners.empty()) {
      config.Fail("ablation", "an ablation needs at least one learner");
    }
    for (const auto& axis : config.ablation.axes) {
      const std::string field = "ablation." + axis.first;
      for (const ConfigNode& value : axis.second) {
        try {
          WithKey(config, axis.first, value, "--set " + axis.first);
        } catch (const InputError& e) {
          const bool here = e.field() == "--set " + axis.first;
          config.Fail(field, "value " + ToFlowYamlText(value) + ": " +
                                 (here ? "" : e.field() + ": ") + e.message());
        }
      }
    }
  }

  // It runs on the primary study's splits, whose Prepare has checked them (diffusion.samples);
  // a transfer study, which has none, refuses an ablation.
  void Prepare(const ExperimentConfig&, const StudyInputs&) override {}

  // On the primary study's splits, reusing its first model's geometries where a cell keeps
  // stage 1.
  void Run(StudyContext* context, ExperimentResults* results) override {
    ProtocolOptions protocol = context->protocol;
    protocol.geometries = &context->first_geometries;
    EvaluateAblation(*context->config, *context->inputs, protocol, results);
  }

  std::string Write(const ExperimentResults& results, RunDirectory* run) const override {
    WriteAblationTables(results, run);
    return "";
  }

};

}  // namespace

std::unique_ptr<Study> MakeAblationStudy() { return std::make_unique<AblationStudy>(); }

}  // namespace internal
}  // namespace idcal
