// idcal's residual learners, ID-DE and experiments, from Python.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <iostream>
#include <memory>

#include "bindings.h"
#include "idcal/core/error.h"
#include "idcal/core/fields.h"
#include "idcal/diffusion/diffusion_enhancer.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/experiment/runner.h"
#include "idcal/pipeline/pipeline_config.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {
namespace python {
namespace {

py::dict FieldDict(const DescribedField& field) {
  py::dict d;
  d["name"] = field.path;
  d["kind"] = std::string(FieldKindName(field.spec.kind));
  d["default"] = field.default_text;
  d["description"] = field.spec.description;
  d["choices"] = field.spec.choices;
  d["lower"] = field.spec.lower;
  d["upper"] = field.spec.upper;
  d["lower_open"] = field.spec.lower_open;
  d["upper_open"] = field.spec.upper_open;
  d["nullable"] = field.spec.nullable;
  return d;
}

}  // namespace

void BindLearning(py::module_& m) {
  py::class_<Regressor>(m, "_Regressor")
      .def("train", [](Regressor& r, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                       const Eigen::VectorXd& w) { r.Train(X, Y, w); },
           py::arg("X"), py::arg("Y"), py::arg("weights") = Eigen::VectorXd(),
           py::call_guard<py::gil_scoped_release>())
      .def("predict", &Regressor::Predict, py::arg("X"), py::call_guard<py::gil_scoped_release>())
      .def("predict_variance", &Regressor::PredictVariance, py::arg("X"),
           py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("name", &Regressor::Name)
      .def_property_readonly("supports_weights", &Regressor::SupportsWeights)
      .def_property_readonly("has_variance", &Regressor::HasVariance)
      .def_property_readonly("is_trained", &Regressor::IsTrained)
      .def_property_readonly("num_inputs", &Regressor::NumInputs)
      .def_property_readonly("num_outputs", &Regressor::NumOutputs)
      .def("clone", &Regressor::Clone);

  m.def("_create_regressor", [](const std::string& name, const py::dict& params, bool per_axis) {
    const ParamMap map = ToParamMap(params, name);
    return per_axis ? CreatePerAxisRegressor(name, map) : CreateRegressor(name, map);
  }, py::arg("name"), py::arg("params"), py::arg("per_axis"));
  m.def("learner_names", &RegressorNames, "the learners' factory names");
  m.def("describe_learner", [](const std::string& name) {
    py::list out;
    for (const DescribedField& f : DescribeRegressor(name)) out.append(FieldDict(f));
    return out;
  }, py::arg("name"), "every parameter of a learner: name, kind, default (as YAML text), ...");
  m.def("describe_learner_briefly", &DescribeRegressorBriefly, py::arg("name"));

  m.def("_diffuse", [](const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const py::dict& options,
                       unsigned long long seed) {
    DiffusionOptions o;
    TreeReadOptions read;
    read.file = "idcal.diffuse()";
    ReadTree(ToConfigNode(options, "idcal.diffuse()"), FieldsOf(&o), read);
    o.seed = seed;
    EnhancedSet set;
    {
      py::gil_scoped_release release;
      set = EnhanceTrainingSet(X, Y, o);
    }
    py::dict out;
    out["X"] = set.X;
    out["Y"] = set.Y;
    out["weights"] = set.weights;
    out["source"] = set.source;
    out["side"] = set.side;
    out["mu"] = set.mu;
    out["num_real"] = set.num_real;
    return out;
  }, py::arg("X"), py::arg("Y"), py::arg("options"), py::arg("seed"));
  m.def("describe_diffusion", [] {
    DiffusionOptions defaults;
    py::list out;
    for (const DescribedField& f : DescribeFields(FieldsOf(&defaults))) out.append(FieldDict(f));
    return out;
  }, "the ID-DE options (the config keys diffusion.*)");
  m.def("describe_pipeline", [] {
    PipelineConfig defaults;
    py::list out;
    for (const DescribedField& f : DescribeFields(FieldsOf(&defaults))) out.append(FieldDict(f));
    return out;
  }, "every key of one pipeline (data.frame, calibration.*, residuals.source, diffusion.*, "
     "learner.*, seed), with its declared default");

  m.def("_run_experiment", [](const std::string& config_path, const py::handle& overrides,
                              const std::string& out, bool force, bool progress,
                              const std::string& command_line) {
    RunOptions options;
    options.config_path = config_path;
    options.overrides = ToOverrides(overrides, "overrides");
    options.out_dir = out;
    options.force = force;
    options.progress = progress ? &std::cerr : nullptr;
    options.command_line = command_line;
    RunReport report;
    {
      py::gil_scoped_release release;
      report = RunExperiment(options);
    }
    py::dict d;
    d["run_dir"] = report.run_dir;
    d["seconds"] = report.seconds;
    d["summary"] = report.summary;
    d["warnings"] = report.warnings;
    return d;
  }, py::arg("config_path"), py::arg("overrides"), py::arg("out"), py::arg("force"),
     py::arg("progress"), py::arg("command_line"));
  m.def("_resolved_config", [](const std::string& config_path, const py::handle& overrides) {
    return ResolvedConfigYaml(LoadExperimentConfig(config_path, ToOverrides(overrides, "overrides")));
  }, py::arg("config_path"), py::arg("overrides"));
}

}  // namespace python
}  // namespace idcal
