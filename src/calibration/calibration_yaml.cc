#include "idcal/calibration/calibration_yaml.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace idcal {
namespace {

std::string Num(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

// Quotes a YAML scalar when it could be misread.
std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string CalibrationYaml(const KinematicModel& model, const CalibrationSummary& summary,
                            const CalibratorOptions& options, const Registration* registration) {
  std::ostringstream out;
  out << "# idcal geometric calibration; parameter units: mm, rad, 1 (dimensionless), rad/(N m) "
         "(compliances), kg\n";
  out << "format: idcal-calibration\n";
  out << "version: " << kCalibrationFormatVersion << "\n";
  out << "model: " << model.Name() << "\n";
  out << "robot: " << model.RobotName() << "\n";
  out << "num_joints: " << model.NumJoints() << "\n";
  out << "measurement: {points: " << model.Layout().points
      << ", orientation: " << (model.Layout().orientation ? "true" : "false") << "}\n";
  if (registration != nullptr) {
    const std::vector<double> frame = registration->FrameVector();
    out << "registration:\n";
    out << "  frame: " << (registration->frame ? "instrument" : "base") << "\n";
    out << "  instrument_T_base: [";
    for (size_t k = 0; k < frame.size(); ++k) out << (k ? ", " : "") << Num(frame[k]);
    out << "]  # tx, ty, tz [mm], rotation vector [rad]: p_instrument = R p_base + t\n";
    out << "  tool_points:\n";
    for (const Eigen::Vector3d& t : registration->tool_points) {
      out << "    - [" << Num(t(0)) << ", " << Num(t(1)) << ", " << Num(t(2)) << "]\n";
    }
    if (registration->orientation) {
      const Eigen::Vector3d& r = registration->tool_rotation;
      out << "  tool_rotation: [" << Num(r(0)) << ", " << Num(r(1)) << ", " << Num(r(2)) << "]\n";
    }
    out << "  nominal_error_mm: {mean: " << Num(registration->mean_mm)
        << ", rms: " << Num(registration->rms_mm) << ", max: " << Num(registration->max_mm) << "}\n";
  }
  out << "loss: " << LossSpecToString(options.loss) << "\n";
  out << "linear_solver: " << LinearSolverKindToString(options.linear_solver) << "\n";
  out << "solver:\n";
  out << "  usable: " << (summary.usable ? "true" : "false") << "\n";
  out << "  converged: " << (summary.converged ? "true" : "false") << "\n";
  out << "  iterations: " << summary.iterations << "\n";
  out << "  initial_cost: " << Num(summary.initial_cost) << "\n";
  out << "  final_cost: " << Num(summary.final_cost) << "\n";
  out << "  message: " << Quoted(summary.message) << "\n";
  out << "identifiability:\n";
  out << "  parameters: " << summary.identifiability.num_parameters << "\n";
  out << "  rank: " << summary.identifiability.rank << "\n";
  out << "  free: " << summary.identifiability.free.size() << "\n";
  out << "  condition_number: " << Num(summary.identifiability.condition_number) << "\n";
  out << "covariance: " << (summary.covariance_ok ? "ok" : Quoted(summary.covariance_message))
      << "\n";
  out << "parameters:\n";
  const std::vector<ParameterInfo>& info = model.Parameters();
  for (int k = 0; k < model.NumParameters(); ++k) {
    out << "  - {name: " << info[k].name << ", unit: \"" << ParameterUnitToString(info[k].unit)
        << "\", nominal: " << Num(model.NominalParameters()(k))
        << ", delta: " << Num(summary.parameters(k) - model.NominalParameters()(k))
        << ", value: " << Num(summary.parameters(k)) << ", stddev: " << Num(summary.stddev(k))
        << ", fixed: " << (summary.is_fixed[k] ? "true" : "false") << "}\n";
  }
  return out.str();
}

}  // namespace idcal
