#include "idcal/evaluation/bundle_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "idcal/calibration/registration.h"
#include "idcal/calibration/support.h"
#include "idcal/core/error.h"
#include "idcal/core/random.h"
#include "idcal/kinematics/model_factory.h"

namespace idcal {
namespace {

std::string Number(double v) {
  char b[40];
  std::snprintf(b, sizeof(b), "%.10g", v);
  return b;
}

Eigen::Vector3d RmsPerAxis(const Eigen::MatrixXd& errors) {
  if (errors.rows() == 0) return Eigen::Vector3d::Zero();
  return (errors.array().square().colwise().sum() / static_cast<double>(errors.rows())).sqrt().transpose();
}

}  // namespace

BundleEvaluation EvaluateBundle(const CompensationModel& model, const PoseDataset& data,
                                const BundleEvaluationOptions& options) {
  const int m = data.NumPoses();
  if (data.NumJoints() != model.NumJoints()) {
    throw InputError(data.source, 1, "q" + std::to_string(data.NumJoints()),
                     "the poses have " + std::to_string(data.NumJoints()) + " joints, the bundle " +
                         std::to_string(model.NumJoints()));
  }
  int joint = 0;
  const int bad = model.robot_geometry().FirstRowOutsideLimits(data.q, &joint);
  if (bad >= 0) {
    throw InputError(data.source, data.lines[static_cast<size_t>(bad)],
                     "q" + std::to_string(joint + 1),
                     model.robot_geometry().JointLimitMessage(joint, data.q(bad, joint)));
  }
  const FittedPipeline& pipeline = model.pipeline();
  const GeometricFit& geometry = pipeline.geometry();
  BundleEvaluation out;
  // The registration poses.
  std::vector<char> used(static_cast<size_t>(m), 0);
  if (!options.register_ids.empty()) {
    for (long long id : options.register_ids) {
      const auto at = std::find(data.ids.begin(), data.ids.end(), id);
      if (at == data.ids.end()) {
        throw InputError(data.source, 0, "register_ids", "no pose with id " + std::to_string(id));
      }
      used[static_cast<size_t>(at - data.ids.begin())] = 1;
    }
  } else if (options.register_poses > 0) {
    const std::vector<int> order = Rng(options.seed).Permutation(m);
    for (int k = 0; k < std::min(options.register_poses, m); ++k) used[static_cast<size_t>(order[static_cast<size_t>(k)])] = 1;
  }
  std::vector<int> registration_rows, test_rows;
  for (int i = 0; i < m; ++i) (used[static_cast<size_t>(i)] ? registration_rows : test_rows).push_back(i);
  const bool reregister = !registration_rows.empty();
  if (reregister && registration_rows.size() < 3) {
    throw InputError(data.source, 0, "register",
                     "re-registering the frame needs at least 3 poses, got " +
                         std::to_string(registration_rows.size()));
  }
  if (test_rows.empty()) {
    throw InputError(data.source, 0, "register",
                     "every pose is used to re-register: none is left to evaluate");
  }
  const PoseDataset test = data.Subset(test_rows);
  // The nominal robot's prediction and the measurements in its (own) registration's base frame.
  Eigen::MatrixXd measured, calibrated, nominal, nominal_measured;
  const MeasurementOptions& measurement = pipeline.config().calibration.calibrator.measurement;
  if (reregister) {
    const PoseDataset registration = data.Subset(registration_rows);
    for (int r : registration_rows) out.registration_ids.push_back(data.ids[static_cast<size_t>(r)]);
    out.reregistration = Reregister(geometry, pipeline.config().calibration.calibrator.measurement,
                                    registration, test.q, options.registration, options.huber_mm,
                                    options.max_predicted_std_mm);
    measured = out.reregistration->registration.ToBase(test).measured;
    calibrated = geometry.model()->Positions(out.reregistration->parameters, test.q);
    // The nominal robot registered on the same poses (the transfer study's baseline).
    RegistrationOptions frame;
    frame.frame = true;
    frame.tool = options.registration == TransferRegistration::kFrameAndTool;
    frame.huber_mm = options.huber_mm;
    const RobotGeometry robot = pipeline.config().calibration.Robot();
    const Registration nominal_reg = RegisterNominal(robot, registration, measurement, frame);
    const auto nominal_model = CreateKinematicModel("dh", nominal_reg.Apply(robot), geometry.model()->Layout());
    nominal = nominal_model->Positions(nominal_model->NominalParameters(), test.q);
    nominal_measured = nominal_reg.ToBase(test).measured;
    if (!out.reregistration->determined) {
      char buffer[400];
      std::snprintf(buffer, sizeof(buffer),
                    "the re-registration on %zu poses does not determine the frame%s where the "
                    "evaluated poses are: predicted std-dev of the tool point up to %.3g mm "
                    "(limit %.3g): measure more, or better spread, registration poses",
                    registration_rows.size(),
                    options.registration == TransferRegistration::kFrameAndTool ? " and tool" : "",
                    out.reregistration->predicted_std_mm, options.max_predicted_std_mm);
      out.warnings.push_back(buffer);
    }
  } else {
    if (options.frame == PoseFrame::kInstrument && geometry.registration() == nullptr) {
      throw InputError(data.source, 0, "frame",
                       "instrument-frame poses need the bundle's registration (fitted on "
                       "instrument-frame data) or a re-registration (--register K)");
    }
    measured = options.frame == PoseFrame::kInstrument ? geometry.registration()->ToBase(test).measured
                                                       : test.measured;
    calibrated = geometry.Positions(test);
    nominal = geometry.NominalPositions(test);
    nominal_measured = measured;
  }
  const Eigen::MatrixXd residual = pipeline.Residual(test);
  const Eigen::MatrixXd geometric_error = measured - calibrated;
  const Eigen::MatrixXd compensated_error = geometric_error - residual;
  const Eigen::VectorXd nominal_error = (nominal_measured - nominal).rowwise().norm();
  out.nominal = StatsOfNorms(nominal_error);
  out.geometric = StatsOfNorms(geometric_error.rowwise().norm());
  out.compensated = StatsOfNorms(compensated_error.rowwise().norm());
  out.geometric_rms_axis = RmsPerAxis(geometric_error);
  out.compensated_rms_axis = RmsPerAxis(compensated_error);
  const JointSupport& support = pipeline.support();
  int outside = 0, far = 0;
  size_t t = 0;
  for (int i = 0; i < m; ++i) {
    PoseEvaluation p;
    p.id = data.ids[static_cast<size_t>(i)];
    p.line = data.lines[static_cast<size_t>(i)];
    p.registration = used[static_cast<size_t>(i)] != 0;
    const Eigen::VectorXd q = data.q.row(i).transpose();
    p.outside = support.Outside(q, options.extrapolation.joint_margin);
    p.remoteness = support.Remoteness(q);
    p.extrapolation = model.Extrapolation(q, options.extrapolation);
    if (!p.registration) {
      p.nominal_error_mm = nominal_error(static_cast<Eigen::Index>(t));
      p.geometric_error = geometric_error.row(static_cast<Eigen::Index>(t)).transpose();
      p.compensated_error = compensated_error.row(static_cast<Eigen::Index>(t)).transpose();
      ++t;
      outside += p.outside;
      far += p.remoteness > options.extrapolation.far_ratio;
    }
    out.poses.push_back(p);
  }
  const double n = static_cast<double>(test_rows.size());
  out.outside_share = outside / n;
  out.far_share = far / n;
  if (std::max(out.outside_share, out.far_share) > 0.5) {
    char buffer[320];
    std::snprintf(buffer, sizeof(buffer),
                  "%.0f %% of the evaluated poses lie outside the training poses' joint ranges and "
                  "%.0f %% far from every training pose: the bundle extrapolates there",
                  100.0 * out.outside_share, 100.0 * out.far_share);
    out.warnings.push_back(buffer);
  }
  if (!reregister && out.nominal.mean_mm > pipeline.config().calibration.max_nominal_error) {
    char buffer[320];
    std::snprintf(buffer, sizeof(buffer),
                  "even the nominal robot misses these poses by %.4g mm on average (beyond "
                  "calibration.max_nominal_error): they are probably in another frame than the "
                  "bundle's (a moved tracker): re-register it on a few of them (--register K)",
                  out.nominal.mean_mm);
    out.warnings.push_back(buffer);
  }
  if (out.compensated.mean_mm > out.geometric.mean_mm) {
    char buffer[240];
    std::snprintf(buffer, sizeof(buffer),
                  "the learned residual makes these poses worse: %.4g mm mean with it, %.4g mm "
                  "with the geometry alone",
                  out.compensated.mean_mm, out.geometric.mean_mm);
    out.warnings.push_back(buffer);
  }
  out.drift = MeasureDrift(test, compensated_error);
  return out;
}

JsonValue BundleEvaluation::ToJson() const {
  JsonValue out = JsonValue::Object();
  out.Set("poses", static_cast<int>(poses.size()));
  out.Set("evaluated", geometric.n);
  out.Set("nominal", idcal::ToJson(nominal));
  out.Set("geometric", idcal::ToJson(geometric));
  out.Set("compensated", idcal::ToJson(compensated));
  JsonValue axes = JsonValue::Object();
  axes.Set("geometric", JsonValue::NumberArray({geometric_rms_axis[0], geometric_rms_axis[1], geometric_rms_axis[2]}));
  axes.Set("compensated",
           JsonValue::NumberArray({compensated_rms_axis[0], compensated_rms_axis[1], compensated_rms_axis[2]}));
  out.Set("rms_per_axis_mm", axes);
  if (reregistration) {
    JsonValue reg = reregistration->registration.ToJson();
    reg.Set("poses", static_cast<int>(registration_ids.size()));
    JsonValue ids = JsonValue::Array();
    for (long long id : registration_ids) ids.Push(static_cast<double>(id));
    reg.Set("ids", ids);
    reg.Set("predicted_std_mm", reregistration->predicted_std_mm);
    reg.Set("determined", reregistration->determined);
    out.Set("reregistration", reg);
  } else {
    out.Set("reregistration", JsonValue());
  }
  JsonValue support = JsonValue::Object();
  support.Set("outside_share", outside_share);
  support.Set("far_share", far_share);
  out.Set("support", support);
  out.Set("drift", DriftJson(drift));
  JsonValue w = JsonValue::Array();
  for (const std::string& s : warnings) w.Push(s);
  out.Set("warnings", w);
  return out;
}

std::string BundleEvaluation::Csv() const {
  std::ostringstream csv;
  csv << "id,line,set,nominal_error_norm,geometric_error_x,geometric_error_y,geometric_error_z,geometric_error_norm,"
         "compensated_error_x,compensated_error_y,compensated_error_z,compensated_error_norm,"
         "remoteness,extrapolation\n";
  for (const PoseEvaluation& p : poses) {
    csv << p.id << "," << p.line << "," << (p.registration ? "registration" : "test") << ","
        << (p.registration ? "" : Number(p.nominal_error_mm));
    for (const Eigen::Vector3d* e : {&p.geometric_error, &p.compensated_error}) {
      for (int c = 0; c < 3; ++c) csv << "," << (p.registration ? "" : Number((*e)(c)));
      csv << "," << (p.registration ? "" : Number(e->norm()));
    }
    csv << "," << Number(p.remoteness) << ","
        << (p.extrapolation.empty() ? "" : "\"" + p.extrapolation + "\"") << "\n";
  }
  return csv.str();
}

}  // namespace idcal
