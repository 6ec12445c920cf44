// The steps of `idcal fit`, shared with the Python module (idcal.CompensationModel.fit / save):
// the checks of the data, the fit of the first model and learner of an experiment, and the
// writing of a bundle that is verified to load back.
#ifndef IDCAL_CLI_MODEL_BUNDLE_H_
#define IDCAL_CLI_MODEL_BUNDLE_H_

#include "idcal/core/run_directory.h"
#include "idcal/data/dataset.h"
#include "idcal/experiment/experiment_config.h"
#include "idcal/pipeline/compensation_model.h"

namespace idcal {
namespace cli {

// What makes `data` unusable for a bundle of `config`, before anything is written: no learner,
// ID-DE on fewer than 2 poses, the registration and the nominal error (GeometricStage::CheckData).
// Throws InputError naming the config key.
void CheckBundleData(const ExperimentConfig& config, const PoseDataset& data);

// The first model and learner of `config` fitted on every pose of `data`, as `idcal run`
// evaluates it; an InputError naming `learners` when it predicts a non-finite position for a
// training pose.
CompensationModel FitBundleModel(const ExperimentConfig& config, const PoseDataset& data);

// Writes the bundle files of `model` into `run` (not committed) and loads the staged bundle back
// (CompensationModel::Load); std::runtime_error when it does not load.
void SaveVerifiedBundle(const CompensationModel& model, RunDirectory* run);

}  // namespace cli
}  // namespace idcal

#endif  // IDCAL_CLI_MODEL_BUNDLE_H_
