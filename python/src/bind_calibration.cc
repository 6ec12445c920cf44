// idcal.calibrate: the geometric stage of `idcal calibrate`, from Python.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>

#include "bindings.h"
#include "idcal/calibration/calibration_yaml.h"
#include "idcal/calibration/geometric_fit.h"
#include "idcal/core/error.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/pipeline/fitted_pipeline.h"
#include "idcal/report/html_report.h"

namespace idcal {
namespace python {
namespace {

// A geometric calibration made by idcal.calibrate: the fitted stage with what it was fitted on.
struct CalibrationResult {
  PipelineConfig pipeline;
  std::shared_ptr<const GeometricFit> stage;
  PoseDataset train;

  const KinematicModel& model() const { return *stage->model(); }
  const CalibrationSummary& summary() const { return *stage->calibration(); }
  const CalibratorOptions& options() const { return pipeline.calibration.calibrator; }
};

// Each row of q within the calibrated robot's joint limits (the rule of the pose reader and of
// `idcal predict`): radians, not degrees, reach no calibration.
void CheckRobotJoints(const CalibrationResult& r, const Eigen::MatrixXd& q, const std::string& what) {
  if (q.cols() != r.model().NumJoints()) {
    throw InputError(what + ": q has " + std::to_string(q.cols()) + " columns, the robot " +
                     std::to_string(r.model().NumJoints()) + " joints");
  }
  const RobotGeometry robot = r.pipeline.calibration.Robot();
  int j = 0;
  const int i = robot.FirstRowOutsideLimits(q, &j);
  if (i >= 0) {
    throw InputError(what + ": row " + std::to_string(i) + ": " + robot.JointLimitMessage(j, q(i, j)));
  }
}

CalibrationResult Calibrate(const PoseDataset& poses, const std::vector<ConfigOverride>& overrides,
                            const RobotGeometry* robot) {
  // The same declarations and checks as `idcal calibrate` (whose flags are these keys).
  const ExperimentConfig config = ParseExperimentConfig("", "idcal.calibrate()", overrides);
  CalibrationResult r;
  r.pipeline = config.Pipeline(0, -1);
  if (robot != nullptr) {
    std::string error;
    if (!robot->IsValid(&error)) throw InputError("idcal.calibrate(): robot: " + error);
    r.pipeline.calibration.resolved_robot = std::make_shared<const RobotGeometry>(*robot);
    r.pipeline.calibration.robot = robot->name;
  }
  if (r.pipeline.calibration.IsNominal()) {
    throw InputError("idcal.calibrate(): model: 'none' is not a model to calibrate");
  }
  r.train = poses;
  r.stage = std::make_shared<const GeometricFit>(GeometricFit::Fit(r.pipeline.Geometry(), poses));
  return r;
}

py::array_t<bool> ToBoolArray(const std::vector<bool>& values) {
  py::array_t<bool> out(static_cast<py::ssize_t>(values.size()));
  for (size_t k = 0; k < values.size(); ++k) out.mutable_data()[k] = values[k];
  return out;
}

}  // namespace

void BindCalibration(py::module_& m) {
  py::class_<CalibrationResult>(m, "CalibrationResult",
                                "A geometric calibration (idcal.calibrate): the identified "
                                "parameters, the solver's outcome and the identifiability analysis.")
      .def_property_readonly("model_name", [](const CalibrationResult& r) { return r.model().Name(); })
      .def_property_readonly("robot_name", [](const CalibrationResult& r) { return r.model().RobotName(); })
      .def_property_readonly("parameter_names", [](const CalibrationResult& r) { return ParameterNames(r.model()); })
      .def_property_readonly("units", [](const CalibrationResult& r) {
        std::vector<std::string> units;
        for (const ParameterInfo& p : r.model().Parameters()) units.push_back(ParameterUnitToString(p.unit));
        return units;
      })
      .def_property_readonly("nominal", [](const CalibrationResult& r) { return Eigen::VectorXd(r.model().NominalParameters()); })
      .def_property_readonly("start", [](const CalibrationResult& r) { return r.summary().start; })
      .def_property_readonly("values", [](const CalibrationResult& r) { return r.summary().parameters; })
      .def_property_readonly("stddev", [](const CalibrationResult& r) { return r.summary().stddev; })
      .def_property_readonly("fixed", [](const CalibrationResult& r) { return ToBoolArray(r.summary().is_fixed); })
      .def_property_readonly("usable", [](const CalibrationResult& r) { return r.summary().usable; })
      .def_property_readonly("converged", [](const CalibrationResult& r) { return r.summary().converged; })
      .def_property_readonly("message", [](const CalibrationResult& r) { return r.summary().message; })
      .def_property_readonly("iterations", [](const CalibrationResult& r) { return r.summary().iterations; })
      .def_property_readonly("initial_cost", [](const CalibrationResult& r) { return r.summary().initial_cost; })
      .def_property_readonly("final_cost", [](const CalibrationResult& r) { return r.summary().final_cost; })
      .def_property_readonly("seconds", [](const CalibrationResult& r) { return r.summary().seconds; },
                             "solver time (identifiability and covariance excluded)")
      .def_property_readonly("total_seconds", [](const CalibrationResult& r) { return r.summary().total_seconds; })
      .def_property_readonly("covariance_ok", [](const CalibrationResult& r) { return r.summary().covariance_ok; })
      .def_property_readonly("warnings", [](const CalibrationResult& r) { return r.stage->warnings(); })
      .def_property_readonly("rejected", [](const CalibrationResult& r) { return r.stage->rejected(); },
                             "ids of the poses calibration.reject_outliers dropped")
      .def_property_readonly("num_poses", [](const CalibrationResult& r) { return r.train.NumPoses(); })
      .def("_identifiability_json", [](const CalibrationResult& r) {
        return ToJson(r.model(), r.summary().identifiability).Dump(0);
      })
      .def("_outliers_json", [](const CalibrationResult& r) { return OutliersJson(r.stage->outliers()).Dump(0); })
      .def("_registration_json", [](const CalibrationResult& r) -> py::object {
        if (r.stage->registration() == nullptr) return py::none();
        return py::str(r.stage->registration()->ToJson().Dump(0));
      })
      .def("_metrics_json", [](const CalibrationResult& r, const PoseDataset* test) {
        return r.stage->ToJson(r.train, test).Dump(2);
      }, py::arg("test") = nullptr)
      .def("positions", [](const CalibrationResult& r, const Eigen::MatrixXd& q) {
        CheckRobotJoints(r, q, "positions(q)");
        return r.model().Positions(r.summary().parameters, q);
      }, py::arg("q"), "calibrated positions [mm, base frame] of joint vectors q (m x n, rad)")
      .def("residuals", [](const CalibrationResult& r, const PoseDataset& poses) {
        CheckRobotJoints(r, poses.q, "residuals(poses)");
        return r.stage->Residuals(poses);
      }, py::arg("poses"), "measured - calibrated position [mm, base frame] of each pose")
      .def("nominal_positions", [](const CalibrationResult& r, const PoseDataset& poses) {
        CheckRobotJoints(r, poses.q, "nominal_positions(poses)");
        return r.stage->NominalPositions(poses);
      }, py::arg("poses"), "the uncompensated robot's positions [mm, base frame]")
      .def("in_base", [](const CalibrationResult& r, const PoseDataset& poses) {
        return r.stage->InBase(poses);
      }, py::arg("poses"), "the poses with their measurements moved into the base frame")
      .def("to_yaml", [](const CalibrationResult& r) {
        return CalibrationYaml(r.model(), r.summary(), r.options(), r.stage->registration());
      }, "calibration.yaml as `idcal calibrate` writes it")
      .def("residuals_csv", [](const CalibrationResult& r, const PoseDataset* test) {
        std::unique_ptr<PoseDataset> test_base;
        if (test != nullptr) test_base = std::make_unique<PoseDataset>(r.stage->InBase(*test));
        return ResidualsCsv(r.model(), r.summary().parameters, r.stage->InBase(r.train),
                            test_base.get());
      }, py::arg("test") = nullptr, "residuals.csv as `idcal calibrate` writes it");

  m.def("_calibrate", [](const PoseDataset& poses, const py::handle& overrides,
                         const RobotGeometry* robot) {
    const std::vector<ConfigOverride> list = ToOverrides(overrides, "");
    py::gil_scoped_release release;
    return Calibrate(poses, list, robot);
  }, py::arg("poses"), py::arg("overrides"), py::arg("robot") = nullptr);

  // The HTML report's summary fragment (`idcal report`'s renderer), for _repr_html_.
  m.def("_calibration_summary_html", [](const std::string& metrics_json, const std::string& calibration_yaml) {
    return RenderHtmlSummary(CalibrationReportSources(metrics_json, calibration_yaml, "idcal.calibrate()"));
  }, py::arg("metrics_json"), py::arg("calibration_yaml"));
  m.def("_report_summary_html", [](const std::string& directory) {
    return RenderHtmlSummary(ReadReportSources(directory));
  }, py::arg("directory"));
}

}  // namespace python
}  // namespace idcal
