#include "idcal/cli/calibration_report.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "idcal/core/error_stats.h"

namespace idcal {
namespace cli {
namespace {

void AppendResidualRows(const KinematicModel& model, const Eigen::VectorXd& params,
                        const PoseDataset& data, const char* set, std::ostringstream& out) {
  const Eigen::MatrixXd calibrated = model.Positions(params, data.q);
  char buffer[512];
  for (int i = 0; i < data.NumPoses(); ++i) {
    const Eigen::Vector3d error = (data.measured.row(i) - calibrated.row(i)).transpose();
    std::snprintf(buffer, sizeof(buffer), "%lld,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  data.ids[i], set, calibrated(i, 0), calibrated(i, 1), calibrated(i, 2),
                  error(0), error(1), error(2), error.norm());
    out << buffer;
  }
}

}  // namespace

std::string ResidualsCsv(const KinematicModel& model, const Eigen::VectorXd& params,
                         const PoseDataset& train, const PoseDataset* test) {
  std::ostringstream out;
  out << "id,set,calibrated_x,calibrated_y,calibrated_z,error_x,error_y,error_z,error_norm\n";
  AppendResidualRows(model, params, train, "train", out);
  if (test != nullptr) AppendResidualRows(model, params, *test, "test", out);
  return out.str();
}

JsonValue CalibrationMetrics(const KinematicModel& model, const CalibrationSummary& summary,
                             const CalibratorOptions& options, const PoseDataset& train,
                             const PoseDataset* test) {
  const Eigen::VectorXd& nominal = model.NominalParameters();
  JsonValue out = JsonValue::Object();
  out.Set("model", model.Name());
  out.Set("robot", model.RobotName());
  out.Set("train", ToJson(PositionErrorStats(model.Positions(summary.parameters, train.q),
                                             train.measured)));
  out.Set("test", test == nullptr ? JsonValue()
                                  : ToJson(PositionErrorStats(
                                        model.Positions(summary.parameters, test->q),
                                        test->measured)));
  out.Set("nominal_train",
          ToJson(PositionErrorStats(model.Positions(nominal, train.q), train.measured)));
  out.Set("nominal_test", test == nullptr ? JsonValue()
                                          : ToJson(PositionErrorStats(
                                                model.Positions(nominal, test->q),
                                                test->measured)));
  out.Set("identifiability", ToJson(model, summary.identifiability));
  JsonValue solver = JsonValue::Object();
  solver.Set("usable", summary.usable);
  solver.Set("converged", summary.converged);
  solver.Set("iterations", summary.iterations);
  solver.Set("seconds", summary.seconds);
  solver.Set("total_seconds", summary.total_seconds);
  solver.Set("initial_cost", summary.initial_cost);
  solver.Set("final_cost", summary.final_cost);
  solver.Set("message", summary.message);
  solver.Set("linear_solver", LinearSolverKindToString(options.linear_solver));
  solver.Set("loss", LossSpecToString(options.loss));
  solver.Set("covariance", summary.covariance_ok ? std::string("ok") : summary.covariance_message);
  out.Set("solver", solver);
  return out;
}

JsonValue StageCalibrationMetrics(const GeometricStage& stage, const CalibratorOptions& options,
                                  const PoseDataset& train, const PoseDataset* test) {
  const PoseDataset train_base = stage.InBase(train);
  std::unique_ptr<PoseDataset> test_base;
  if (test != nullptr) test_base = std::make_unique<PoseDataset>(stage.InBase(*test));
  JsonValue metrics = CalibrationMetrics(*stage.model(), *stage.calibration(), options,
                                         train_base, test_base.get());
  metrics.Set("outliers", OutliersJson(stage.outliers()));
  if (!stage.warnings().empty()) {
    JsonValue warnings = JsonValue::Array();
    for (const std::string& w : stage.warnings()) warnings.Push(w);
    metrics.Set("warnings", warnings);
  }
  if (stage.registration() != nullptr) metrics.Set("registration", stage.registration()->ToJson());
  return metrics;
}

}  // namespace cli
}  // namespace idcal
