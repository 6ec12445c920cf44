// idcal.CompensationModel: model bundles (`idcal fit`, `predict`, `compensate`) from Python.
#include <Eigen/Geometry>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "bindings.h"
#include "idcal/evaluation/bundle_evaluation.h"
#include "idcal/experiment/model_bundle.h"
#include "idcal/core/error.h"
#include "idcal/core/input_limits.h"
#include "idcal/core/run_directory.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/experiment/data_loading.h"
#include "idcal/experiment/provenance.h"
#include "idcal/pipeline/compensation_model.h"

namespace idcal {
namespace python {
namespace {

// A bundle loaded from disk, or a model fitted here (then with its config, for save()).
struct Model {
  std::shared_ptr<const CompensationModel> model;
  std::optional<ExperimentConfig> config;
  std::string config_path;
  std::vector<ConfigOverride> overrides;
  int fitted_poses = 0;
  std::string start_utc;
};

const double kNaN = std::numeric_limits<double>::quiet_NaN();

PoseFrame Frame(const std::string& name) {
  PoseFrame frame = PoseFrame::kBase;
  if (!NameToEnum(PoseFrameNames(), name, &frame)) {
    throw InputError("frame: '" + name + "' (valid: base, instrument)");
  }
  return frame;
}

// Each row of q (m x n) within the robot's joint limits, as `idcal predict` checks its CSV.
void CheckJoints(const CompensationModel& model, const Eigen::MatrixXd& q, const std::string& what) {
  if (q.cols() != model.NumJoints()) {
    throw InputError(what + ": " + std::to_string(q.cols()) + " columns, the model has " +
                     std::to_string(model.NumJoints()) + " joints");
  }
  int j = 0;
  const int i = model.robot_geometry().FirstRowOutsideLimits(q, &j);
  if (i >= 0) {
    throw InputError(what + "[" + std::to_string(i) + ", " + std::to_string(j) + "]: " +
                     model.robot_geometry().JointLimitMessage(j, q(i, j)));
  }
}

ExtrapolationOptions Extrapolation(double joint_margin, double max_std) {
  ExtrapolationOptions options;
  options.joint_margin = joint_margin;
  options.max_stddev_mm = max_std;
  if (!(options.joint_margin >= 0)) throw InputError("joint_margin must be >= 0");
  if (!(options.max_stddev_mm >= 0)) {
    throw InputError("max_std must be >= 0 (0 = relative to the training residual)");
  }
  return options;
}

Model Fit(const std::string& config_path, const std::vector<ConfigOverride>& overrides,
          const PoseDataset* poses) {
  Model m;
  m.config_path = config_path;
  m.overrides = overrides;
  m.config = config_path.empty()
                 ? ParseExperimentConfig("", "idcal.CompensationModel.fit()", overrides)
                 : LoadExperimentConfig(config_path, overrides);
  PoseDataset data;
  if (poses != nullptr) {
    data = *poses;
  } else {
    ExperimentTables tables = LoadExperimentTables(*m.config);
    data = std::move(tables.train);
    if (tables.test) data = PoseDataset::Concatenate(data, *tables.test);
  }
  CheckBundleData(*m.config, data);
  m.start_utc = UtcTimestamp();
  m.model = std::make_shared<const CompensationModel>(FitBundleModel(*m.config, data));
  m.fitted_poses = data.NumPoses();
  return m;
}

std::string Save(const Model& m, const std::string& dir, bool force) {
  if (!m.config) {
    throw InputError(dir, 0, "", "save(): only a model fitted with CompensationModel.fit can be "
                                 "saved (a loaded bundle is already on disk)");
  }
  RunDirectory run = RunDirectory::Create(dir, force);
  SaveVerifiedBundle(*m.model, &run);
  run.WriteFile("config.resolved.yaml", ResolvedConfigYaml(*m.config));
  JsonValue provenance = MakeProvenance(m.config_path, m.overrides,
                                        "idcal.CompensationModel.fit (Python)", m.config->seed,
                                        m.start_utc, UtcTimestamp());
  provenance.Set("poses", m.fitted_poses);
  run.WriteFile("provenance.json", provenance.Dump() + "\n");
  run.Commit();
  return run.final_path();
}

}  // namespace

void BindModels(py::module_& m) {
  py::class_<Model>(m, "_Model")
      .def_property_readonly("model_name", [](const Model& x) { return x.model->kinematic_model().Name(); })
      .def_property_readonly("learner_name", [](const Model& x) { return x.model->learner_name(); })
      .def_property_readonly("robot", [](const Model& x) { return x.model->robot_geometry(); })
      .def_property_readonly("num_joints", [](const Model& x) { return x.model->NumJoints(); })
      .def_property_readonly("parameters", [](const Model& x) { return x.model->parameters(); })
      .def_property_readonly("parameter_names", [](const Model& x) { return ParameterNames(x.model->kinematic_model()); })
      .def_property_readonly("training_poses", [](const Model& x) { return x.model->training_poses(); })
      .def_property_readonly("has_registration", [](const Model& x) { return x.model->registration() != nullptr; })
      .def("_config_json", [](const Model& x) { return ToJsonText(x.model->config().ToTree(), 0); })
      .def("predict", [](const Model& x, const Eigen::MatrixXd& q, const std::string& frame_name,
                         double joint_margin, double max_std) {
        const CompensationModel& model = *x.model;
        CheckJoints(model, q, "q");
        const PoseFrame frame = Frame(frame_name);
        model.BaseToFrame(Eigen::Vector3d::Zero(), frame);  // the frame exists
        const ExtrapolationOptions extrapolation = Extrapolation(joint_margin, max_std);
        const Eigen::Index n = q.rows();
        Eigen::MatrixXd calibrated(n, 3), residual(n, 3), compensated(n, 3), stddev(n, 3);
        std::vector<std::string> outside(static_cast<size_t>(n));
        bool has_stddev = false;
        {
          py::gil_scoped_release release;
          for (Eigen::Index i = 0; i < n; ++i) {
            const FramePrediction row =
                PredictInFrame(model, q.row(i).transpose(), frame, extrapolation);
            const CompensationPrediction& p = row.prediction;
            outside[i] = row.extrapolation;
            calibrated.row(i) = p.calibrated.transpose();
            compensated.row(i) = p.compensated.transpose();
            residual.row(i) = p.residual.transpose();
            has_stddev = p.has_stddev;
            stddev.row(i) = p.has_stddev ? Eigen::RowVector3d(p.residual_stddev.transpose())
                                         : Eigen::RowVector3d(Eigen::RowVector3d::Constant(kNaN));
          }
        }
        py::dict out;
        out["calibrated"] = calibrated;
        out["residual"] = residual;
        out["predicted"] = compensated;
        out["residual_std"] = has_stddev ? py::cast(stddev) : py::object(py::none());
        out["extrapolation"] = outside;
        return out;
      }, py::arg("q"), py::arg("frame") = "base", py::arg("joint_margin") = ExtrapolationOptions().joint_margin,
         py::arg("max_std") = ExtrapolationOptions().max_stddev_mm)
      .def("compensate", [](const Model& x, const Eigen::MatrixXd& targets,
                            const std::optional<Eigen::MatrixXd>& seeds, double tolerance,
                            const std::string& frame_name, double joint_margin, double max_std,
                            const std::optional<Eigen::MatrixXd>& orientations,
                            const std::string& orientation_mode) {
        const CompensationModel& model = *x.model;
        if (targets.cols() != 3) {
          throw InputError("targets: " + std::to_string(targets.cols()) + " columns, expected x, y, z");
        }
        if (seeds) {
          CheckJoints(model, *seeds, "seeds");
          if (seeds->rows() != targets.rows()) throw InputError("seeds: one row per target needed");
        }
        const PoseFrame frame = Frame(frame_name);
        model.BaseToFrame(Eigen::Vector3d::Zero(), frame);
        const ExtrapolationOptions extrapolation = Extrapolation(joint_margin, max_std);
        CompensateOptions options;
        if (!NameToEnum(OrientationModeNames(), orientation_mode, &options.orientation)) {
          throw InputError("orientation: '" + orientation_mode + "' (valid: keep, free)");
        }
        std::vector<Eigen::Matrix3d> rotations;
        if (orientations) {
          if (orientations->cols() != 4 || orientations->rows() != targets.rows()) {
            throw InputError("orientations: one unit quaternion (w, x, y, z) per target needed");
          }
          if (options.orientation == OrientationMode::kFree) {
            throw InputError("orientations given with orientation='free'");
          }
          for (Eigen::Index i = 0; i < orientations->rows(); ++i) {
            const Eigen::Quaterniond q((*orientations)(i, 0), (*orientations)(i, 1),
                                       (*orientations)(i, 2), (*orientations)(i, 3));
            if (!(std::abs(q.norm() - 1.0) <= 1e-3)) {
              throw InputError("orientations: row " + std::to_string(i) + " is not a unit quaternion");
            }
            rotations.push_back(q.normalized().toRotationMatrix());
          }
        }
        options.tolerance_mm = tolerance;
        if (!(options.tolerance_mm > 0)) throw InputError("tolerance must be > 0");
        if (!targets.allFinite()) throw InputError("targets: not finite numbers");
        if (targets.size() > 0 && targets.cwiseAbs().maxCoeff() > kMaxCoordinateMm) {
          throw InputError("targets: a coordinate beyond 1 km (1e6 mm): not a target");
        }
        const Eigen::Index n = targets.rows();
        Eigen::MatrixXd q(n, model.NumJoints()), predicted(n, 3), nominal(n, 3);
        Eigen::VectorXd error(n), orientation_error(n), joint_change(n);
        std::vector<int> iterations(static_cast<size_t>(n));
        std::vector<std::string> status(static_cast<size_t>(n)), outside(static_cast<size_t>(n));
        {
          py::gil_scoped_release release;
          for (Eigen::Index i = 0; i < n; ++i) {
            const FrameCompensation row = CompensateInFrame(
                model, targets.row(i).transpose(),
                seeds ? Eigen::VectorXd(seeds->row(i).transpose()) : Eigen::VectorXd(), options,
                frame, extrapolation, rotations.empty() ? nullptr : &rotations[static_cast<size_t>(i)]);
            orientation_error(i) = row.result.orientation_error_deg;
            joint_change(i) = row.result.joint_change_deg;
            const CompensationResult& r = row.result;
            outside[i] = row.extrapolation;
            // A failed row carries no command (as `idcal compensate` leaves those fields empty).
            q.row(i) = row.ok() ? Eigen::RowVectorXd(r.q.transpose())
                                : Eigen::RowVectorXd(Eigen::RowVectorXd::Constant(model.NumJoints(), kNaN));
            nominal.row(i) = row.ok() ? Eigen::RowVector3d(r.nominal_target.transpose())
                                      : Eigen::RowVector3d(Eigen::RowVector3d::Constant(kNaN));
            predicted.row(i) = row.predicted.transpose();
            error(i) = r.error_mm;
            iterations[i] = r.iterations;
            status[i] = r.status;
          }
        }
        py::dict out;
        out["q"] = q;
        out["predicted"] = predicted;
        out["error_mm"] = error;
        out["orientation_error_deg"] = orientation_error;
        out["joint_change_deg"] = joint_change;
        out["iterations"] = iterations;
        out["status"] = status;
        out["nominal_target"] = nominal;
        out["extrapolation"] = outside;
        return out;
      }, py::arg("targets"), py::arg("seeds") = std::nullopt, py::arg("tolerance") = CompensateOptions().tolerance_mm,
         py::arg("frame") = "base", py::arg("joint_margin") = ExtrapolationOptions().joint_margin,
         py::arg("max_std") = ExtrapolationOptions().max_stddev_mm,
         py::arg("orientations") = std::nullopt, py::arg("orientation") = "keep")
      .def("seed_for", [](const Model& x, const Eigen::Vector3d& target) { return x.model->SeedFor(target); },
           py::arg("target"))
      .def("_support_json", [](const Model& x) { return x.model->pipeline().support().ToJson().Dump(0); })
      .def("_evaluate", [](const Model& x, const PoseDataset& poses, const std::string& frame_name,
                           int register_poses, const std::vector<long long>& register_ids,
                           const std::string& register_what, double huber_mm, long long seed,
                           double joint_margin, double far_ratio) {
        BundleEvaluationOptions options;
        options.frame = Frame(frame_name);
        if (register_poses < 0) throw InputError("register: must be >= 0");
        if (seed < 0) throw InputError("seed: must be >= 0");
        if (!(huber_mm >= 0)) throw InputError("huber_mm: must be >= 0");
        if (!register_ids.empty() && register_poses > 0) {
          throw InputError("give register or register_ids, not both");
        }
        options.register_poses = register_poses;
        options.register_ids = register_ids;
        if (!NameToEnum(TransferRegistrationNames(), register_what, &options.registration)) {
          throw InputError("register_what: '" + register_what + "' (valid: frame, frame_and_tool)");
        }
        options.huber_mm = huber_mm;
        options.seed = static_cast<uint64_t>(seed);
        options.extrapolation.joint_margin = joint_margin;
        options.extrapolation.far_ratio = far_ratio;
        BundleEvaluation result;
        {
          py::gil_scoped_release release;
          result = EvaluateBundle(*x.model, poses, options);
        }
        const Eigen::Index n = static_cast<Eigen::Index>(result.poses.size());
        Eigen::MatrixXd geometric(n, 3), compensated(n, 3);
        Eigen::VectorXd remoteness(n);
        std::vector<bool> registration(static_cast<size_t>(n)), outside(static_cast<size_t>(n));
        std::vector<std::string> why(static_cast<size_t>(n));
        for (Eigen::Index i = 0; i < n; ++i) {
          const PoseEvaluation& p = result.poses[static_cast<size_t>(i)];
          geometric.row(i) = p.registration ? Eigen::RowVector3d::Constant(kNaN)
                                            : Eigen::RowVector3d(p.geometric_error.transpose());
          compensated.row(i) = p.registration ? Eigen::RowVector3d::Constant(kNaN)
                                              : Eigen::RowVector3d(p.compensated_error.transpose());
          remoteness(i) = p.remoteness;
          registration[static_cast<size_t>(i)] = p.registration;
          outside[static_cast<size_t>(i)] = p.outside;
          why[static_cast<size_t>(i)] = p.extrapolation;
        }
        py::dict out;
        out["metrics"] = result.ToJson().Dump(0);
        out["geometric_error"] = geometric;
        out["compensated_error"] = compensated;
        out["registration"] = registration;
        out["outside"] = outside;
        out["remoteness"] = remoteness;
        out["extrapolation"] = why;
        return out;
      }, py::arg("poses"), py::arg("frame") = "base", py::arg("register") = 0,
         py::arg("register_ids") = std::vector<long long>(), py::arg("register_what") = "frame",
         py::arg("huber_mm") = 1.0, py::arg("seed") = 0,
         py::arg("joint_margin") = ExtrapolationOptions().joint_margin,
         py::arg("far_ratio") = ExtrapolationOptions().far_ratio)
      .def("save", &Save, py::arg("dir"), py::arg("force") = false,
           py::call_guard<py::gil_scoped_release>());

  m.def("_load_model", [](const std::string& dir) {
    Model x;
    x.model = std::make_shared<const CompensationModel>(CompensationModel::Load(dir));
    return x;
  }, py::arg("dir"), py::call_guard<py::gil_scoped_release>());
  m.def("_fit_model", [](const std::string& config_path, const py::handle& overrides,
                         const PoseDataset* poses) {
    const std::vector<ConfigOverride> list = ToOverrides(overrides, "overrides");
    py::gil_scoped_release release;
    return Fit(config_path, list, poses);
  }, py::arg("config_path"), py::arg("overrides"), py::arg("poses") = nullptr);
}

}  // namespace python
}  // namespace idcal
