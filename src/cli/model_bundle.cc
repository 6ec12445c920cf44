#include "idcal/cli/model_bundle.h"

#include <stdexcept>
#include <string>

#include "idcal/core/error.h"

namespace idcal {
namespace cli {

void CheckBundleData(const ExperimentConfig& config, const PoseDataset& data) {
  if (config.learners.empty()) {
    config.Fail("learners", "a model bundle needs a learner (the config lists none)");
  }
  if (config.diffusion.enabled && data.NumPoses() < 2) {
    config.Fail("diffusion.enabled", data.source + " has " + std::to_string(data.NumPoses()) +
                                         " pose(s); ID-DE needs at least 2 training poses");
  }
  GeometricStage::CheckData(config.Pipeline(0, 0), data);
}

CompensationModel FitBundleModel(const ExperimentConfig& config, const PoseDataset& data) {
  CompensationModel model = CompensationModel::Fit(config.Pipeline(0, 0), data);
  // A bundle is written only when it predicts finite positions on its own training poses.
  const Eigen::MatrixXd fitted = model.PredictCompensated(data.q);
  for (Eigen::Index i = 0; i < fitted.rows(); ++i) {
    if (!fitted.row(i).allFinite()) {
      config.Fail("learners", "the fitted pipeline (" + model.kinematic_model().Name() + " + " +
                                  model.learner_name() + ") predicts a non-finite position for "
                                  "training pose " + std::to_string(data.ids[i]) +
                                  ": the learner's settings overflow; nothing was written");
    }
  }
  return model;
}

void SaveVerifiedBundle(const CompensationModel& model, RunDirectory* run) {
  model.Save(run);
  // ... and it loads back, verified, reproducing its check rows.
  try {
    CompensationModel::Load(run->staging_path());
  } catch (const InputError& e) {
    throw std::runtime_error(std::string("the bundle just fitted does not load back: ") + e.what());
  }
}

}  // namespace cli
}  // namespace idcal
