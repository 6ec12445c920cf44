#include "pose_checks.h"

#include <cmath>
#include <cstdio>

#include <algorithm>

#include "idcal/calibration/identifiability.h"
#include "idcal/core/error.h"
#include "idcal/core/input_limits.h"

namespace idcal {
namespace {

// The poses of `data` with generic joint angles instead of the measured ones: the joints drawn
// uniformly within the robot's limits (at most +-pi), the measured values and weights cycled. The
// Jacobian's rank on them is what the model can identify from this kind of measurement.
// (`count` poses; the same ones on every call.)
MeasurementSet GenericPoses(const MeasurementSet& data, const RobotGeometry& robot, int count) {
  MeasurementSet generic;
  generic.layout = data.layout;
  const int m = data.NumPoses(), n = static_cast<int>(data.q.cols());
  std::vector<int> rows(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) rows[i] = i % m;
  generic.q.resize(count, n);
  uint64_t state = 0x9E3779B97F4A7C15ull;  // splitmix64: the same poses on every call
  const auto uniform = [&state]() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < count; ++i) {
    for (int j = 0; j < n; ++j) {
      const double lo = std::max(robot.lower[j], -M_PI), hi = std::min(robot.upper[j], M_PI);
      generic.q(i, j) = lo + (hi - lo) * uniform();
    }
  }
  for (const Eigen::MatrixXd& p : data.points) generic.points.push_back(p(rows, Eigen::all));
  for (int r : rows) {
    if (!data.rotations.empty()) generic.rotations.push_back(data.rotations[r]);
  }
  if (data.point_weights.size() > 0) generic.point_weights = data.point_weights(rows);
  if (data.rotation_weights.size() > 0) generic.rotation_weights = data.rotation_weights(rows);
  return generic;
}

}  // namespace

std::string FormatMm(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.3g", v);
  return b;
}

std::string FormatVector(const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof(b), "%.2f,%.2f,%.2f", v(0), v(1), v(2));
  return b;
}

void CheckJoints(const PoseDataset& data, const std::string& robot_name,
                 const RobotGeometry& robot) {
  if (data.NumJoints() != robot.NumJoints()) {
    throw InputError(data.source, 1, "q" + std::to_string(data.NumJoints()),
                     "data have " + std::to_string(data.NumJoints()) + " joints, robot '" +
                         robot_name + "' has " + std::to_string(robot.NumJoints()));
  }
  int j = 0;
  const int i = robot.FirstRowOutsideLimits(data.q, &j);
  if (i >= 0) {
    throw InputError(data.source, i < static_cast<int>(data.lines.size()) ? data.lines[i] : 0,
                     "q" + std::to_string(j + 1), robot.JointLimitMessage(j, data.q(i, j)));
  }
}

// Refuses a nominal error no calibration should start from, saying what it suggests.
void CheckNominalError(const GeometryOptions& options, const RobotGeometry& robot,
                       const PoseDataset& train, const PoseDataset& base_train,
                       const KinematicModel& nominal, const Registration* registration) {
  const Eigen::MatrixXd positions = nominal.Positions(nominal.NominalParameters(), base_train.q);
  const double mean = (positions - base_train.measured).rowwise().norm().mean();
  const double limit = options.max_nominal_error;
  if (mean < options.min_nominal_error) {
    throw InputError(train.source, 0, "calibration.min_nominal_error",
                     "the nominal kinematics of robot '" + robot.name + "' reach the measured "
                     "points within " + FormatMm(mean) + " mm on average over " +
                     std::to_string(train.NumPoses()) + " poses (floor calibration.min_nominal_error "
                     "= " + FormatMm(options.min_nominal_error) + " mm): no real robot is that "
                     "close to nominal, so the position columns look like the commanded targets, "
                     "not the measured points (a dialect with commanded and deviation columns: "
                     "position.deviation; synthetic data: calibration.min_nominal_error: 0)");
  }
  if (!(mean > limit)) return;
  const int m = train.NumPoses();
  std::string message = "the nominal kinematics of robot '" + robot.name + "' miss the measured " +
                        "points by " + FormatMm(mean) + " mm on average over " + std::to_string(m) +
                        " poses (limit calibration.max_nominal_error = " + FormatMm(limit) + " mm)";
  if (registration != nullptr && registration->frame) {
    message += " even after registering the instrument frame and the tool: the robot, its joint "
               "order or zero offsets, or the length unit of the data are probably wrong";
    throw InputError(train.source, 0, "data.frame", message);
  }
  message += ": the tool point, robot, frame (data.frame: instrument for tracker coordinates) or "
             "length unit is probably wrong";
  try {
    MeasurementOptions position_only;
    RegistrationOptions tool_only;
    tool_only.frame = false;
    const Registration fit = RegisterNominal(robot, base_train, position_only, tool_only);
    if (fit.mean_mm < limit) {
      message += "; fitting only the tool point to these poses gives " + FormatVector(fit.tool_points[0]) +
                 " mm (mean error " + FormatMm(fit.mean_mm) + " mm): if that is right, pass it as "
                 "--tool-point / calibration.tool_point";
    } else {
      message += "; fitting the tool point alone still leaves " + FormatMm(fit.mean_mm) +
                 " mm: are the data in an instrument frame (--frame instrument / data.frame: "
                 "instrument), or of another robot than '" + robot.name +
                 "' (--robot / calibration.robot, ur10 when not given)?";
    }
  } catch (const std::exception&) {
    // The hint is optional.
  }
  throw InputError(train.source, 0, "calibration.tool_point", message);
}


void CheckCoordinates(const PoseDataset& train) {
  for (int k = 0; k < train.NumPoints(); ++k) {
    const Eigen::MatrixXd& points = train.Point(k);
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      for (int c = 0; c < 3; ++c) {
        const double v = points(i, c);
        if (std::isfinite(v) && std::abs(v) <= kMaxCoordinateMm) continue;
        const std::string column = (k == 0 ? std::string("meas_") : "meas" + std::to_string(k + 1) + "_") +
                                   "xyz"[c];
        const int line = i < static_cast<Eigen::Index>(train.lines.size()) ? train.lines[i] : 0;
        char value[64];
        std::snprintf(value, sizeof(value), "%.6g", v);
        throw InputError(train.source, line, column,
                         "pose " + std::to_string(train.ids[i]) + ": measured coordinate " + value +
                             " mm is not a position (the bound is +-1e6 mm)");
      }
    }
  }
}

// One pose beyond calibration.max_pose_error from the nominal prediction: an error at its line,
// or a warning per pose with pose_check: warning.
void CheckPoseErrors(const GeometryOptions& options, const PoseDataset& train,
                     const PoseDataset& base_train, const KinematicModel& nominal,
                     std::vector<std::string>* warnings) {
  const Eigen::VectorXd error =
      (nominal.Positions(nominal.NominalParameters(), base_train.q) - base_train.measured)
          .rowwise()
          .norm();
  const double limit = options.max_pose_error;
  for (Eigen::Index i = 0; i < error.size(); ++i) {
    if (!(error(i) > limit)) continue;
    const std::string message = "pose " + std::to_string(train.ids[i]) + " is " + FormatMm(error(i)) +
                                " mm from the nominal prediction (calibration.max_pose_error = " +
                                FormatMm(limit) + " mm): a lost beam, a re-seated target or a typing error?";
    if (options.pose_check == CheckPolicy::kWarning) {
      warnings->push_back(message);
      continue;
    }
    const int line = i < static_cast<Eigen::Index>(train.lines.size()) ? train.lines[i] : 0;
    throw InputError(train.source, line, "meas_x", message + " (calibration.pose_check: warning "
                                                             "keeps it)");
  }
}

// Too few poses: fewer residuals than the parameters generic poses of the robot identify (with
// the same options) cannot determine them; the identifiability analysis would quietly hold the
// rest nominal. An input error naming the counts, or a warning with calibration.rank_check:
// warning. (Poses that are many but too similar show in the identifiability report instead: how
// many parameters calibration.rank_tolerance holds nominal depends on the spread of the poses.)
void CheckPoseCount(const GeometryOptions& geometry, const PoseDataset& train,
                    const RobotGeometry& robot, const KinematicModel& model,
                    const MeasurementSet& data, const CalibrationSummary& summary,
                    std::vector<std::string>* warnings) {
  const int per_pose = model.Layout().NumResiduals();
  const int residuals = data.NumPoses() * per_pose;
  if (residuals >= model.NumParameters()) return;  // enough for every parameter of the model
  const int n = model.NumParameters();
  const int identifiable = static_cast<int>(
      AnalyzeIdentifiability(model, summary.start, GenericPoses(data, robot, std::max(2 * n, 30)),
                             geometry.calibrator.identifiability)
          .free.size());
  if (residuals >= identifiable) return;
  const int free = static_cast<int>(summary.identifiability.free.size());
  const std::string message =
      std::to_string(data.NumPoses()) + " poses give " + std::to_string(residuals) +
      " residuals for the " + std::to_string(identifiable) + " parameters model '" + model.Name() +
      "' identifies from generic poses of robot '" + robot.name + "': " + std::to_string(free) +
      " were fitted" + (free >= residuals ? " exactly (no residual is left to judge them)" : "") +
      " and " + std::to_string(identifiable - free) + " held nominal";
  if (geometry.rank_check == CheckPolicy::kWarning) {
    warnings->push_back("too few poses: " + message);
    return;
  }
  throw InputError(train.source, 0, "calibration.rank_check",
                   message + ". Measure at least " +
                       std::to_string((identifiable + per_pose - 1) / per_pose + 1) +
                       " poses, hold parameters fixed (calibration.fix), or accept it with "
                       "calibration.rank_check: warning");
}

}  // namespace idcal
