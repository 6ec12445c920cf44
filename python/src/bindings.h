// Shared pieces of the idcal Python module (_idcal): the conversion of Python values into config
// trees and overrides, and the registration functions of each part.
#ifndef IDCAL_PYTHON_BINDINGS_H_
#define IDCAL_PYTHON_BINDINGS_H_

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "idcal/core/config_node.h"
#include "idcal/core/params.h"
#include "idcal/experiment/experiment_config.h"
#include "idcal/kinematics/kinematic_model.h"

namespace idcal {
namespace python {

namespace py = pybind11;

// A Python value as a config tree: None -> null, bool, int, float (and NumPy scalars), str,
// list/tuple (and 1-D arrays) -> list, dict -> map (keys as str). Throws InputError naming
// `where` for anything else (or a non-finite float, which no config key takes).
ConfigNode ToConfigNode(const py::handle& value, const std::string& where);

// {key: value}, or a list of (key, value) or (key, value, origin) tuples, as overrides of dotted
// config keys; messages show each as its origin, else "<label>[key]" (the key alone when `label`
// is empty). `prefix` is put before every key ("calibration.").
std::vector<ConfigOverride> ToOverrides(const py::handle& mapping, const std::string& label,
                                        const std::string& prefix = "");

// A dict of scalars as learner parameters (bool, int, float, str; None entries are skipped).
ParamMap ToParamMap(const py::dict& params, const std::string& where);

// The model's parameter names, in its order.
std::vector<std::string> ParameterNames(const KinematicModel& model);

void BindData(py::module_& m);
void BindCalibration(py::module_& m);
void BindLearning(py::module_& m);
void BindModels(py::module_& m);

}  // namespace python
}  // namespace idcal

#endif  // IDCAL_PYTHON_BINDINGS_H_
