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

std::string AblationAxisRefusal(const std::string& path, bool tuned) {
  const std::string head = path.substr(0, path.find('.'));
  if (path == "calibration.covariance") {
    return "the fits of an ablation cell's splits never compute the covariance";
  }
  if (head == "calibration" || head == "residuals" || head == "diffusion" || head == "learners") {
    return "";
  }
  if (head == "tuning") {
    return tuned ? "" : "a tuning key changes an ablation cell only with ablation.tuned: true";
  }
  if (head == "data" || head == "split" || head == "seed") {
    return "every ablation cell is evaluated on the primary study's data and splits (drawn with "
           "seed), so an axis over '" + path + "' would repeat one result; run one config per "
           "value instead (--set " + path + "=...)";
  }
  if (head == "threads") return "threads changes the speed of a run, not its results";
  return "'" + path + "' is not a key of the pipeline an ablation cell evaluates (an axis is a "
         "calibration, residuals, diffusion, learners or, with ablation.tuned, tuning key)";
}

AblationCellSetup AblationSetup(const ExperimentConfig& config, const ExperimentConfig& cell) {
  LearnerSpec learner;
  learner.name = config.ablation.learner;
  for (const LearnerSpec& entry : config.learners) {
    if (entry.name == config.ablation.learner) learner = entry;
  }
  AblationCellSetup setup{internal::SplitPipeline(cell, 0, -1), cell.tuning};
  setup.pipeline.learner = learner;
  for (const LearnerSpec& entry : cell.learners) {
    if (entry.name == config.ablation.learner) setup.pipeline.learner = entry;  // an axis changed it
  }
  return setup;
}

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
  PipelineConfig baseline = AblationSetup(config, config).pipeline;
  baseline.diffusion.enabled = false;
  results->ablation_baseline = RunProtocol(in.data, in.splits, baseline, protocol);
  for (const AblationCell& cell : AblationCells(config)) {
    const AblationCellSetup setup = AblationSetup(config, cell.config);
    ProtocolOptions cell_protocol = protocol;
    if (config.ablation.tuned) {
      cell_protocol.tuning = setup.tuning;
      cell_protocol.tuning.num_threads = 1;
    }
    if (!CellKeepsGeometry(config, cell.config)) cell_protocol.geometries = nullptr;
    results->ablation.push_back(
        {cell.settings, RunProtocol(in.data, in.splits, setup.pipeline, cell_protocol)});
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
      const std::string refusal = AblationAxisRefusal(axis.first, config.ablation.tuned);
      if (!refusal.empty()) config.Fail(field, "not an ablation axis: " + refusal);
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
