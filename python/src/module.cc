// The idcal Python module's entry point (_idcal): exceptions, value conversion, pose tables and
// robot descriptions. The other parts: bind_calibration.cc, bind_learning.cc, bind_models.cc.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <sstream>
#include <tuple>

#include "bindings.h"
#include "idcal/core/error.h"
#include "idcal/data/csv_reader.h"
#include "idcal/experiment/data_loading.h"
#include "idcal/experiment/robot_loader.h"
#include "idcal/kinematics/robot_geometry.h"
#include "idcal/urdf/urdf_robot.h"

namespace idcal {
namespace python {
namespace {

// A read-only NumPy view of a matrix owned by `owner` (no copy).
py::object View(const Eigen::MatrixXd& matrix, const py::object& owner) {
  return py::cast(matrix, py::return_value_policy::reference_internal, owner);
}

py::object OptionalView(const std::optional<Eigen::MatrixXd>& matrix, const py::object& owner) {
  return matrix ? View(*matrix, owner) : py::object(py::none());
}

template <typename T>
py::array_t<T> ToArray(const std::vector<T>& values) {
  py::array_t<T> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::array_t<double> ToArray(const Eigen::Vector3d& v) {
  return ToArray(std::vector<double>{v(0), v(1), v(2)});
}

bool IsYamlPath(const std::string& path) {
  const auto ends = [&](const std::string& s) {
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  return ends(".yaml") || ends(".yml");
}

}  // namespace

ConfigNode ToConfigNode(const py::handle& value, const std::string& where) {
  if (value.is_none()) return ConfigNode::Null();
  if (py::isinstance<py::str>(value)) return ConfigNode::String(value.cast<std::string>());
  const py::module_ numpy = py::module_::import("numpy");
  if (py::isinstance<py::bool_>(value) || py::isinstance(value, numpy.attr("bool_"))) {
    return ConfigNode::Scalar(value.cast<bool>() ? "true" : "false");
  }
  if (py::isinstance<py::int_>(value) || py::isinstance(value, numpy.attr("integer"))) {
    return ConfigNode::Scalar(py::str(py::int_(py::reinterpret_borrow<py::object>(value))).cast<std::string>());
  }
  if (py::isinstance<py::float_>(value) || py::isinstance(value, numpy.attr("floating"))) {
    const double v = value.cast<double>();
    if (!std::isfinite(v)) throw InputError(where + ": " + py::repr(value).cast<std::string>() +
                                            " is not a finite number");
    return ConfigNode::Scalar(DoubleLiteral(v));
  }
  if (py::isinstance<py::dict>(value)) {
    ConfigNode map = ConfigNode::Map();
    for (const auto& item : py::reinterpret_borrow<py::dict>(value)) {
      const std::string key = py::str(item.first).cast<std::string>();
      map.Set(key, ToConfigNode(item.second, where + "[" + key + "]"));
    }
    return map;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value) ||
      py::isinstance<py::array>(value)) {
    ConfigNode list = ConfigNode::List();
    const py::object items = py::isinstance<py::array>(value)
                                 ? py::reinterpret_borrow<py::object>(value).attr("tolist")()
                                 : py::reinterpret_borrow<py::object>(value);
    int k = 0;
    for (const py::handle item : items) {
      list.Push(ToConfigNode(item, where + "[" + std::to_string(k++) + "]"));
    }
    return list;
  }
  throw InputError(where + ": a value of type " +
                   py::str(value.get_type().attr("__name__")).cast<std::string>() +
                   " is not a config value (use None, bool, int, float, str, list or dict)");
}

std::vector<ConfigOverride> ToOverrides(const py::handle& mapping, const std::string& label,
                                        const std::string& prefix) {
  std::vector<ConfigOverride> out;
  if (mapping.is_none()) return out;
  const auto add = [&](const py::handle& key, const py::handle& value, std::string origin) {
    const std::string name = py::str(key).cast<std::string>();
    if (origin.empty()) origin = label.empty() ? name : label + "[" + name + "]";
    // A string is read as --set reads its value (YAML text: '[mcpc]' is a list, as on the command
    // line); every other value is converted.
    if (py::isinstance<py::str>(value)) {
      out.emplace_back(prefix + name, value.cast<std::string>(), origin);
      return;
    }
    out.emplace_back(prefix + name, ToFlowYamlText(ToConfigNode(value, origin)), origin);
  };
  if (py::isinstance<py::dict>(mapping)) {
    for (const auto& item : py::reinterpret_borrow<py::dict>(mapping)) add(item.first, item.second, "");
    return out;
  }
  for (const py::handle entry : mapping) {
    const py::tuple t = py::reinterpret_borrow<py::object>(entry).cast<py::tuple>();
    if (t.size() != 2 && t.size() != 3) {
      throw InputError(label + ": expected (key, value) pairs");
    }
    add(t[0], t[1], t.size() == 3 ? t[2].cast<std::string>() : std::string());
  }
  return out;
}

std::vector<std::string> ParameterNames(const KinematicModel& model) {
  std::vector<std::string> names;
  for (const ParameterInfo& p : model.Parameters()) names.push_back(p.name);
  return names;
}

ParamMap ToParamMap(const py::dict& params, const std::string& where) {
  ParamMap out;
  for (const auto& item : params) {
    const std::string key = py::str(item.first).cast<std::string>();
    if (item.second.is_none()) continue;
    const ConfigNode node = ToConfigNode(item.second, where + "[" + key + "]");
    ParamValue value;
    std::string error;
    if (!node.IsScalar() || !node.ToParam(&value, &error)) {
      throw InputError(where, 0, key, "expected a bool, number or string" +
                                          (error.empty() ? std::string() : ": " + error));
    }
    out.Set(key, value);
  }
  return out;
}

void BindData(py::module_& m) {
  py::class_<PoseDataset>(m, "Poses",
                          "Measured poses: joint angles q (m x n, rad) and the measured tool point "
                          "(m x 3, mm), with ids, source lines and the optional groups of the pose "
                          "CSV. The arrays are read-only views of the C++ data (no copy).")
      .def_property_readonly("q", [](py::object self) { return View(self.cast<const PoseDataset&>().q, self); })
      .def_property_readonly("measured", [](py::object self) { return View(self.cast<const PoseDataset&>().measured, self); })
      .def_property_readonly("nominal", [](py::object self) { return OptionalView(self.cast<const PoseDataset&>().nominal, self); })
      .def_property_readonly("calibrated", [](py::object self) { return OptionalView(self.cast<const PoseDataset&>().calibrated, self); })
      .def_property_readonly("residual", [](py::object self) { return OptionalView(self.cast<const PoseDataset&>().residual, self); })
      .def_property_readonly("orientation", [](py::object self) { return OptionalView(self.cast<const PoseDataset&>().orientation, self); })
      .def_property_readonly("position_std", [](py::object self) { return OptionalView(self.cast<const PoseDataset&>().position_std, self); })
      .def_property_readonly("orientation_std", [](py::object self) { return OptionalView(self.cast<const PoseDataset&>().orientation_std, self); })
      .def_property_readonly("extra_points", [](py::object self) {
        py::list out;
        for (const Eigen::MatrixXd& p : self.cast<const PoseDataset&>().extra_points) out.append(View(p, self));
        return out;
      }, "further measured points of a multi-point tool (point k + 2 at index k), m x 3 each")
      .def_property_readonly("extra", [](py::object self) {
        const PoseDataset& d = self.cast<const PoseDataset&>();
        py::dict out;
        for (size_t k = 0; k < d.extra_names.size(); ++k) {
          out[py::str(d.extra_names[k])] = Eigen::VectorXd(d.extra.col(static_cast<Eigen::Index>(k)));
        }
        return out;
      }, "the other numeric columns (temperature, ...) by name, each a copy")
      .def_property_readonly("extra_names", [](const PoseDataset& d) { return d.extra_names; })
      .def_property_readonly("ids", [](const PoseDataset& d) { return ToArray(d.ids); })
      .def_property_readonly("lines", [](const PoseDataset& d) { return ToArray(d.lines); },
                             "1-based line of each pose in its source")
      .def_property_readonly("source", [](const PoseDataset& d) { return d.source; })
      .def_property_readonly("num_poses", &PoseDataset::NumPoses)
      .def_property_readonly("num_joints", &PoseDataset::NumJoints)
      .def("__len__", &PoseDataset::NumPoses)
      .def("subset", [](const PoseDataset& d, const std::vector<int>& rows) {
        for (int r : rows) {
          if (r < 0 || r >= d.NumPoses()) {
            throw py::index_error("row " + std::to_string(r) + " is outside [0, " +
                                  std::to_string(d.NumPoses()) + ")");
          }
        }
        return d.Subset(rows);
      }, py::arg("rows"), "the given rows (0-based), in the given order")
      .def("to_csv", &FormatPoseCsv, "the poses as idcal's pose CSV (17 significant digits)")
      .def("__repr__", [](const PoseDataset& d) {
        std::ostringstream s;
        s << "<idcal.Poses " << d.NumPoses() << " poses x " << d.NumJoints() << " joints, "
          << d.NumPoints() << " point(s) from '" << d.source << "'>";
        return s.str();
      });

  m.def("_load_poses", [](const std::string& path, const std::string& dialect) {
    return LoadPoseTable(path, dialect);
  }, py::arg("path"), py::arg("dialect") = "", py::call_guard<py::gil_scoped_release>());
  m.def("_parse_poses_csv", [](const std::string& text, const std::string& source) {
    std::istringstream in(text);
    return ParsePoseCsv(in, source);
  }, py::arg("text"), py::arg("source"));
  // Columns (name, kind 'f' | 'i' | 't', values, dtype), as poses_from_frame / _arrays give them.
  m.def("_poses_from_columns",
        [](const std::vector<std::tuple<std::string, std::string, py::object, std::string>>& given,
           const std::string& source) {
          std::vector<PoseColumn> columns;
          for (const auto& [name, kind, values, dtype] : given) {
            PoseColumn c;
            c.name = name;
            c.dtype = dtype;
            if (kind == "f") {
              c.numbers = values.cast<std::vector<double>>();
            } else if (kind == "i") {
              c.kind = PoseColumn::kInteger;
              c.integers = values.cast<std::vector<long long>>();
            } else {
              c.kind = PoseColumn::kText;
              c.texts = values.cast<std::vector<std::string>>();
            }
            columns.push_back(std::move(c));
          }
          return PosesFromColumns(columns, source);
        },
        py::arg("columns"), py::arg("source"));

  py::class_<RobotGeometry>(m, "Robot",
                            "A serial robot's nominal description (standard DH table, joint names "
                            "and limits, tool point). Lengths in mm, angles in rad.")
      .def_static("preset", &RobotPreset, py::arg("name"), "a shipped preset ('ur10', 'ur5e', ...)")
      .def_static("presets", &RobotPresetNames, "the names of the shipped presets")
      .def_static("_from_yaml", [](const std::string& path) {
        if (!IsYamlPath(path)) throw InputError(path, 0, "", "a robot file must end in .yaml or .yml");
        return LoadRobot(path);
      }, py::arg("path"), "a robot file (robots/*.yaml shows the keys)")
      .def_static("_from_urdf", &ReadUrdfRobot, py::arg("path"), py::arg("base") = "base_link",
                  py::arg("tip") = "tool0", "the chain from `base` to `tip` of a URDF file")
      .def_static("_load", &LoadRobot, py::arg("name_or_path"), py::arg("base") = "base_link",
                  py::arg("tip") = "tool0", "a preset name, a robot YAML file or a URDF file")
      .def_readonly("name", &RobotGeometry::name)
      .def_readonly("source", &RobotGeometry::source)
      .def_readonly("joint_names", &RobotGeometry::joint_names)
      .def_property_readonly("num_joints", &RobotGeometry::NumJoints)
      .def_property_readonly("theta_offset", [](const RobotGeometry& r) { return ToArray(r.theta_offset); })
      .def_property_readonly("d", [](const RobotGeometry& r) { return ToArray(r.d); })
      .def_property_readonly("a", [](const RobotGeometry& r) { return ToArray(r.a); })
      .def_property_readonly("alpha", [](const RobotGeometry& r) { return ToArray(r.alpha); })
      .def_property_readonly("lower", [](const RobotGeometry& r) { return ToArray(r.lower); })
      .def_property_readonly("upper", [](const RobotGeometry& r) { return ToArray(r.upper); })
      .def_property_readonly("tool_point", [](const RobotGeometry& r) { return ToArray(r.tool_point); })
      .def("to_yaml", &RobotYaml, "the description as a robot file that reads back the same")
      .def("__repr__", [](const RobotGeometry& r) {
        return "<idcal.Robot '" + r.name + "', " + std::to_string(r.NumJoints()) + " joints>";
      });
}

}  // namespace python
}  // namespace idcal

PYBIND11_MODULE(_idcal, m) {
  namespace py = pybind11;
  m.doc() = "idcal's C++ core (use the idcal package, which wraps it)";
  m.attr("__version__") = IDCAL_VERSION;
  static py::exception<idcal::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.attr("__module__") = "idcal";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const idcal::InputError& e) {
      py::object type = py::reinterpret_borrow<py::object>(input_error.ptr());
      py::object instance = type(e.what());
      instance.attr("file") = e.file();
      instance.attr("line") = e.line();
      instance.attr("field") = e.field();
      instance.attr("message") = e.message();
      PyErr_SetObject(input_error.ptr(), instance.ptr());
    } catch (const idcal::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());  // a full disk, a read-only directory
    }
  });
  idcal::python::BindData(m);
  idcal::python::BindCalibration(m);
  idcal::python::BindLearning(m);
  idcal::python::BindModels(m);
}
