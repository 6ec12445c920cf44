// What the pipeline-level tests share: the shipped UR10 poses and a fast pipeline on them.
#ifndef IDCAL_TESTS_PIPELINE_FIXTURES_H_
#define IDCAL_TESTS_PIPELINE_FIXTURES_H_

#include <string>

#include "idcal/data/csv_reader.h"
#include "idcal/pipeline/pipeline_config.h"

namespace idcal {
namespace testing_util {

// The 60 shipped UR10 poses.
inline PoseDataset Ur10Poses() {
  return ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
}

// M-DH without covariance, GBDT of 20 trees, 30 ID-DE samples: the pipeline's code paths at a
// fraction of the paper pipeline's cost.
inline PipelineConfig FastPipelineConfig() {
  PipelineConfig config;
  config.calibration.model = "mdh";
  config.calibration.calibrator.compute_covariance = false;
  config.learner.name = "gbdt";
  config.learner.params = {{"n_estimators", 20LL}};
  config.diffusion.options.samples = 30;
  return config;
}

}  // namespace testing_util
}  // namespace idcal

#endif  // IDCAL_TESTS_PIPELINE_FIXTURES_H_
