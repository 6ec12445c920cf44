// The files `idcal calibrate` writes: calibration.yaml, residuals.csv, metrics.json.
#ifndef IDCAL_CLI_CALIBRATION_REPORT_H_
#define IDCAL_CLI_CALIBRATION_REPORT_H_

#include <string>

#include "idcal/calibration/calibration_yaml.h"
#include "idcal/calibration/calibrator.h"
#include "idcal/core/json_writer.h"
#include "idcal/data/dataset.h"
#include "idcal/kinematics/kinematic_model.h"
#include "idcal/pipeline/fitted_pipeline.h"

namespace idcal {
namespace cli {

// residuals.csv: id, set (train|test), calibrated x/y/z, meas - calibrated x/y/z and its norm [mm].
std::string ResidualsCsv(const KinematicModel& model, const Eigen::VectorXd& params,
                         const PoseDataset& train, const PoseDataset* test);

// metrics.json (see README): model, robot, train/test/nominal_train/nominal_test error stats,
// identifiability and solver blocks. `test` may be null.
JsonValue CalibrationMetrics(const KinematicModel& model, const CalibrationSummary& summary,
                             const CalibratorOptions& options, const PoseDataset& train,
                             const PoseDataset* test);

// calibrate's metrics.json for a fitted geometric stage: CalibrationMetrics on the training (and
// test) poses in the base frame, plus the stage's outliers, warnings (when any) and registration
// (when made). `test` (in the data's own frame) may be null. What `idcal calibrate` writes and
// idcal.calibrate(...).metrics() returns.
JsonValue StageCalibrationMetrics(const GeometricStage& stage, const CalibratorOptions& options,
                                  const PoseDataset& train, const PoseDataset* test);

}  // namespace cli
}  // namespace idcal

#endif  // IDCAL_CLI_CALIBRATION_REPORT_H_
