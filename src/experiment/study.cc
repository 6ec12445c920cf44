#include "study.h"

namespace idcal {
namespace internal {

// One factory per study file.
std::unique_ptr<Study> MakeSplitsStudy();
std::unique_ptr<Study> MakeLearningCurveStudy();
std::unique_ptr<Study> MakeTransferStudy();
std::unique_ptr<Study> MakeAblationStudy();

std::unique_ptr<Study> MakeStudy(StudyKind kind) {
  switch (kind) {
    case StudyKind::kSplits:
      return MakeSplitsStudy();
    case StudyKind::kLearningCurve:
      return MakeLearningCurveStudy();
    case StudyKind::kTransfer:
      return MakeTransferStudy();
    case StudyKind::kAblation:
      return MakeAblationStudy();
  }
  return nullptr;  // unreachable: every kind has a case
}

std::string StudyKindName(StudyKind kind) {
  switch (kind) {
    case StudyKind::kSplits:
      return "splits";
    case StudyKind::kLearningCurve:
      return "learning curve";
    case StudyKind::kTransfer:
      return "transfer";
    case StudyKind::kAblation:
      return "ablation";
  }
  return "";  // unreachable
}

std::vector<std::unique_ptr<Study>> StudiesOf(const ExperimentConfig& config) {
  std::vector<std::unique_ptr<Study>> out;
  if (!config.transfer.target.empty()) {
    out.push_back(MakeStudy(StudyKind::kTransfer));
  } else if (!config.learning_curve.train_sizes.empty()) {
    out.push_back(MakeStudy(StudyKind::kLearningCurve));
  } else {
    out.push_back(MakeStudy(StudyKind::kSplits));
  }
  if (!config.ablation.axes.empty()) out.push_back(MakeStudy(StudyKind::kAblation));
  return out;
}

void ValidateStudies(const ExperimentConfig& config, bool with_ablation) {
  // Each study whose keys are set (a config naming two primary studies is refused by either).
  if (!config.learning_curve.train_sizes.empty()) {
    MakeStudy(StudyKind::kLearningCurve)->Validate(config);
  }
  if (!config.transfer.target.empty()) MakeStudy(StudyKind::kTransfer)->Validate(config);
  MakeStudy(StudyKind::kSplits)->Validate(config);
  // The ablation's keys are checked even without axes (ablation.tuned, ...).
  if (with_ablation) MakeStudy(StudyKind::kAblation)->Validate(config);
}

}  // namespace internal
}  // namespace idcal
