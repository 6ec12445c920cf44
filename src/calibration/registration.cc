#include "idcal/calibration/registration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "idcal/core/error.h"
#include "idcal/kinematics/model_factory.h"

namespace idcal {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

// R = Exp(w) for a rotation vector w (Jet-safe, Ceres' conventions).
template <typename T>
Eigen::Matrix<T, 3, 3> ExpT(const T* w) {
  Eigen::Matrix<T, 3, 3> R;
  ceres::AngleAxisToRotationMatrix(w, ceres::ColumnMajorAdapter3x3(R.data()));
  return R;
}

template <typename T>
Eigen::Matrix<T, 3, 1> LogT(const Eigen::Matrix<T, 3, 3>& R) {
  Eigen::Matrix<T, 3, 1> w;
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(R.data()), w.data());
  return w;
}

// One pose: the nominal last frame F, the measured points (and rotation), the weights.
//   p_k = R0 (Exp(w) (F t_k) + tau) + t0,   R = R0 Exp(w) F.R R_tool0 Exp(rho)
struct PoseResidual {
  Eigen::Matrix3d frame_R;
  Eigen::Vector3d frame_t;
  Eigen::Matrix3d R0;
  Eigen::Vector3d t0;
  Eigen::Matrix3d tool_R0;
  std::vector<Eigen::Vector3d> points;
  Eigen::Matrix3d measured_R;
  bool orientation = false;
  double point_weight = 1.0, rotation_weight = 1.0;

  // blocks: [w (3), tau (3)], tool points (3 k), rho (3, with orientation).
  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    const T* frame = blocks[0];
    const Eigen::Matrix<T, 3, 3> dR = ExpT(frame);
    const Eigen::Matrix<T, 3, 1> tau(frame[3], frame[4], frame[5]);
    const int k_points = static_cast<int>(points.size());
    for (int k = 0; k < k_points; ++k) {
      const Eigen::Matrix<T, 3, 1> t(blocks[1][3 * k], blocks[1][3 * k + 1], blocks[1][3 * k + 2]);
      const Eigen::Matrix<T, 3, 1> in_base = frame_R.cast<T>() * t + frame_t.cast<T>();
      const Eigen::Matrix<T, 3, 1> p = R0.cast<T>() * (dR * in_base + tau) + t0.cast<T>();
      for (int c = 0; c < 3; ++c) residual[3 * k + c] = T(point_weight) * (p(c) - T(points[k](c)));
    }
    if (orientation) {
      const Eigen::Matrix<T, 3, 3> model =
          R0.cast<T>() * dR * frame_R.cast<T>() * tool_R0.cast<T>() * ExpT(blocks[2]);
      const Eigen::Matrix<T, 3, 1> phi = LogT(Eigen::Matrix<T, 3, 3>(measured_R.cast<T>() * model.transpose()));
      for (int c = 0; c < 3; ++c) residual[3 * k_points + c] = T(rotation_weight) * phi(c);
    }
    return true;
  }
};

// The rotation closest to M in the Frobenius norm (the chordal mean of rotations summed in M).
Eigen::Matrix3d ProjectToRotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

}  // namespace

void KabschAlign(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::Matrix3d* rotation,
                 Eigen::Vector3d* translation) {
  const Eigen::Vector3d ca = a.colwise().mean().transpose();
  const Eigen::Vector3d cb = b.colwise().mean().transpose();
  const Eigen::Matrix3d H = (a.rowwise() - ca.transpose()).transpose() * (b.rowwise() - cb.transpose());
  // R maximises trace(R^T H^T) ... : R = V D U^T for H = U S V^T.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  *rotation = svd.matrixV() * D * svd.matrixU().transpose();
  *translation = cb - *rotation * ca;
}

RobotGeometry Registration::Apply(const RobotGeometry& robot) const {
  RobotGeometry out = robot;
  if (!tool_points.empty()) {
    out.tool_point = tool_points[0];
    out.extra_tool_points.assign(tool_points.begin() + 1, tool_points.end());
  }
  if (orientation) out.tool_rotation = tool_rotation;
  return out;
}

Eigen::MatrixXd Registration::ToInstrument(const Eigen::MatrixXd& base_points) const {
  return (base_points * rotation.transpose()).rowwise() + translation.transpose();
}

PoseDataset Registration::ToBase(const PoseDataset& data) const {
  PoseDataset out = data;
  const auto move = [&](const Eigen::MatrixXd& p) -> Eigen::MatrixXd {
    return (p.rowwise() - translation.transpose()) * rotation;
  };
  out.measured = move(data.measured);
  for (Eigen::MatrixXd& p : out.extra_points) p = move(p);
  if (data.orientation) {
    const Eigen::Quaterniond to_base(rotation.transpose());
    for (Eigen::Index i = 0; i < data.orientation->rows(); ++i) {
      const auto& r = data.orientation->row(i);
      const Eigen::Quaterniond q = to_base * Eigen::Quaterniond(r(0), r(1), r(2), r(3));
      out.orientation->row(i) << q.w(), q.x(), q.y(), q.z();
    }
  }
  // Columns computed in the instrument frame do not carry over.
  out.nominal.reset();
  out.calibrated.reset();
  out.residual.reset();
  return out;
}

std::vector<double> Registration::FrameVector() const {
  const Eigen::AngleAxisd aa(rotation);
  const Eigen::Vector3d w = aa.angle() * aa.axis();
  return {translation(0), translation(1), translation(2), w(0), w(1), w(2)};
}

void Registration::FrameFromVector(const std::vector<double>& v, Eigen::Matrix3d* rotation,
                                   Eigen::Vector3d* translation) {
  const Eigen::Vector3d w(v.at(3), v.at(4), v.at(5));
  *rotation = w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()
                           : Eigen::Matrix3d::Identity();
  *translation = Eigen::Vector3d(v.at(0), v.at(1), v.at(2));
}

JsonValue Registration::ToJson() const {
  JsonValue out = JsonValue::Object();
  out.Set("frame", frame ? "instrument" : "base");
  out.Set("instrument_T_base", JsonValue::NumberArray(FrameVector()));
  JsonValue tools = JsonValue::Array();
  for (const Eigen::Vector3d& t : tool_points) {
    tools.Push(JsonValue::NumberArray({t(0), t(1), t(2)}));
  }
  out.Set("tool_points_mm", tools);
  if (orientation) {
    out.Set("tool_rotation_rad",
            JsonValue::NumberArray({tool_rotation(0), tool_rotation(1), tool_rotation(2)}));
  }
  out.Set("poses", num_poses);
  out.Set("start_mean_mm", start_mean_mm);
  out.Set("mean_mm", mean_mm);
  out.Set("rms_mm", rms_mm);
  out.Set("max_mm", max_mm);
  if (orientation) {
    out.Set("orientation_mean_deg", orientation_mean_deg);
    out.Set("orientation_max_deg", orientation_max_deg);
  }
  out.Set("iterations", iterations);
  out.Set("converged", converged);
  out.Set("condition_number", condition_number);
  return out;
}

namespace {

// The registration with the chain of `model` at `params` held fixed: fits instrument <- base
// (when options.frame) and the tool points (in the last frame) and rotation, starting from the
// tool of `params`. The tool points come back in the last frame (tool_points_last).
Registration RegisterChain(const KinematicModel& model, const Eigen::VectorXd& params,
                           const PoseDataset& data, const MeasurementOptions& measurement,
                           const RegistrationOptions& options,
                           std::vector<Eigen::Vector3d>* tool_points_last,
                           Eigen::Matrix3d* tool_rotation_last) {
  const MeasurementSet set = MakeMeasurementSet(data, measurement);
  const MeasurementLayout layout = set.layout;
  const int m = set.NumPoses();
  if (data.NumJoints() != model.NumJoints()) {
    throw InputError(data.source, 1, "q" + std::to_string(data.NumJoints()),
                     "data have " + std::to_string(data.NumJoints()) + " joints, robot '" +
                         model.RobotName() + "' has " + std::to_string(model.NumJoints()));
  }
  if (layout != model.Layout()) {
    throw InputError(data.source, 0, "", "the measurements do not match the model's layout");
  }
  if (options.frame && m < 3) {
    throw InputError(data.source, 0, "", "registering the instrument frame needs at least 3 poses");
  }
  std::vector<Eigen::Matrix3d> frame_R(m);
  std::vector<Eigen::Vector3d> frame_t(m);
  for (int i = 0; i < m; ++i) {
    const Eigen::VectorXd q = set.q.row(i).transpose();
    model.LastFrame(params.data(), q.data(), &frame_R[i], &frame_t[i]);
  }
  const Eigen::Vector3d tool_start = params.segment<3>(model.ToolPointIndex(0));
  Eigen::Matrix3d tool_R_start = model.NominalToolRotation();
  if (model.ToolRotationIndex() >= 0) {
    const double* r = params.data() + model.ToolRotationIndex();
    tool_R_start = tool_R_start * (Eigen::AngleAxisd(r[2], Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(r[1], Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(r[0], Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
  }

  Registration reg;
  reg.frame = options.frame;
  reg.orientation = layout.orientation;
  reg.num_poses = m;
  // Closed-form start of the frame from tool point 1.
  Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t0 = Eigen::Vector3d::Zero();
  Eigen::MatrixXd nominal_points(m, 3);
  for (int i = 0; i < m; ++i) nominal_points.row(i) = (frame_R[i] * tool_start + frame_t[i]).transpose();
  if (options.frame) KabschAlign(nominal_points, set.points[0], &R0, &t0);
  reg.start_mean_mm =
      (((nominal_points * R0.transpose()).rowwise() + t0.transpose()) - set.points[0])
          .rowwise().norm().mean();
  // Tool rotation start: the chordal mean of (R0 F_i.R)^T R_meas,i.
  Eigen::Matrix3d tool_R0 = tool_R_start;
  if (layout.orientation) {
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    for (int i = 0; i < m; ++i) sum += (R0 * frame_R[i]).transpose() * set.rotations[i];
    tool_R0 = ProjectToRotation(sum);
  }

  double frame_block[6] = {0, 0, 0, 0, 0, 0};
  std::vector<double> tools;
  for (int k = 0; k < layout.points; ++k) {
    const Eigen::Vector3d t = params.segment<3>(model.ToolPointIndex(k));
    tools.insert(tools.end(), t.data(), t.data() + 3);
  }
  (void)tool_start;
  double rho[3] = {0, 0, 0};
  ceres::Problem problem;
  for (int i = 0; i < m; ++i) {
    auto* functor = new PoseResidual;
    functor->frame_R = frame_R[i];
    functor->frame_t = frame_t[i];
    functor->R0 = R0;
    functor->t0 = t0;
    functor->tool_R0 = tool_R0;
    for (int k = 0; k < layout.points; ++k) functor->points.push_back(set.points[k].row(i).transpose());
    functor->orientation = layout.orientation;
    if (layout.orientation) {
      functor->measured_R = set.rotations[i];
      functor->rotation_weight = set.rotation_weights(i);
    }
    if (set.point_weights.size() != 0) functor->point_weight = set.point_weights(i);
    // Stride 16: the 9 to 15 derivatives (frame, tool points, tool rotation) in one pass.
    auto* cost = new ceres::DynamicAutoDiffCostFunction<PoseResidual, 16>(functor);
    cost->AddParameterBlock(6);
    cost->AddParameterBlock(3 * layout.points);
    std::vector<double*> blocks = {frame_block, tools.data()};
    if (layout.orientation) {
      cost->AddParameterBlock(3);
      blocks.push_back(rho);
    }
    cost->SetNumResiduals(layout.NumResiduals());
    problem.AddResidualBlock(
        cost, options.huber_mm > 0 ? new ceres::HuberLoss(options.huber_mm) : nullptr, blocks);
  }
  if (!options.frame) problem.SetParameterBlockConstant(frame_block);
  if (!options.tool) {
    problem.SetParameterBlockConstant(tools.data());
    if (layout.orientation) problem.SetParameterBlockConstant(rho);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  reg.iterations = static_cast<int>(summary.iterations.size()) - 1;
  reg.converged = summary.termination_type == ceres::CONVERGENCE;
  // Determinacy: the Jacobian of the fitted blocks at the solution, unit columns.
  {
    ceres::Problem::EvaluateOptions evaluate;
    ceres::CRSMatrix crs;
    problem.Evaluate(evaluate, nullptr, nullptr, nullptr, &crs);
    Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r) {
      for (int at = crs.rows[r]; at < crs.rows[r + 1]; ++at) jacobian(r, crs.cols[at]) = crs.values[at];
    }
    // Unit columns; a constant block's columns are zero and left out, and so are the tool
    // rotation's (the last block): it does not move the points, and poses that share a flange
    // orientation leave it trading off against the frame's rotation harmlessly.
    const Eigen::Index point_columns =
        layout.orientation && options.tool ? jacobian.cols() - 3 : jacobian.cols();
    std::vector<int> fitted;
    for (Eigen::Index c = 0; c < point_columns; ++c) {
      const double norm = jacobian.col(c).norm();
      if (norm > 0) {
        jacobian.col(c) /= norm;
        fitted.push_back(static_cast<int>(c));
      }
    }
    const Eigen::MatrixXd used = jacobian(Eigen::all, fitted);
    const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(used).singularValues();
    reg.condition_number = s.size() == 0 ? 0.0
                           : s(s.size() - 1) > 0 ? s(0) / s(s.size() - 1)
                                                 : std::numeric_limits<double>::infinity();
  }

  // instrument <- base = T0 * (Exp(w), tau).
  const Eigen::Matrix3d dR = ExpT(frame_block);
  reg.rotation = R0 * dR;
  reg.translation = R0 * Eigen::Vector3d(frame_block[3], frame_block[4], frame_block[5]) + t0;
  tool_points_last->clear();
  for (int k = 0; k < layout.points; ++k) {
    tool_points_last->emplace_back(tools[3 * k], tools[3 * k + 1], tools[3 * k + 2]);
  }
  Eigen::Matrix3d tool_R = tool_R0;
  if (layout.orientation) tool_R = tool_R0 * ExpT(rho);
  *tool_rotation_last = tool_R;
  // Nominal errors after the fit.
  const Eigen::Vector3d t1(tools[0], tools[1], tools[2]);
  Eigen::VectorXd errors(m), angles(layout.orientation ? m : 0);
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector3d p = reg.rotation * (frame_R[i] * t1 + frame_t[i]) + reg.translation;
    errors(i) = (p - set.points[0].row(i).transpose()).norm();
    if (layout.orientation) {
      const Eigen::Matrix3d R = reg.rotation * frame_R[i] * tool_R;
      angles(i) = RotationLog(set.rotations[i] * R.transpose()).norm() * kDegPerRad;
    }
  }
  reg.mean_mm = errors.mean();
  reg.rms_mm = std::sqrt(errors.squaredNorm() / m);
  reg.max_mm = errors.maxCoeff();
  if (layout.orientation) {
    reg.orientation_mean_deg = angles.mean();
    reg.orientation_max_deg = angles.maxCoeff();
  }
  return reg;
}

}  // namespace

Registration RegisterNominal(const RobotGeometry& robot, const PoseDataset& data,
                             const MeasurementOptions& measurement,
                             const RegistrationOptions& options) {
  const auto model = CreateKinematicModel("dh", robot, measurement.LayoutOf(data));
  std::vector<Eigen::Vector3d> points;
  Eigen::Matrix3d rotation;
  Registration reg = RegisterChain(*model, model->NominalParameters(), data, measurement, options,
                                   &points, &rotation);
  // Into the flange frame of the robot description.
  const Eigen::Matrix3d flange_R = robot.FlangeRotation();
  const Eigen::Vector3d flange_t(robot.flange[0], robot.flange[1], robot.flange[2]);
  for (const Eigen::Vector3d& t : points) reg.tool_points.push_back(flange_R.transpose() * (t - flange_t));
  if (reg.orientation) reg.tool_rotation = RotationLog(flange_R.transpose() * rotation);
  return reg;
}

namespace {

// The instrument-frame points of tool point 1 at the poses q, for the frame vector v (6: rotation
// vector, translation) and the model's parameters (tool included).
Eigen::MatrixXd InstrumentPoints(const KinematicModel& model, const Eigen::VectorXd& params,
                                 const std::vector<double>& v, const Eigen::MatrixXd& q) {
  Registration frame;
  Registration::FrameFromVector(v, &frame.rotation, &frame.translation);
  return frame.ToInstrument(model.Positions(params, q));
}

}  // namespace

double RegistrationPredictedStd(const KinematicModel& model, const Eigen::VectorXd& params,
                    const Registration& reg, bool tool, const PoseDataset& registration,
                    const Eigen::MatrixXd& use_q) {
  const std::vector<double> v0 = reg.FrameVector();
  const int p = tool ? 9 : 6;
  const auto points = [&](const Eigen::VectorXd& x, const Eigen::MatrixXd& q) {
    std::vector<double> v = v0;
    for (int c = 0; c < 6; ++c) v[c] += x(c);
    Eigen::VectorXd with = params;
    if (tool) with.segment<3>(model.ToolPointIndex(0)) += x.tail<3>();
    const Eigen::MatrixXd m = InstrumentPoints(model, with, v, q);
    return Eigen::Map<const Eigen::VectorXd>(Eigen::MatrixXd(m.transpose()).data(), m.size()).eval();
  };
  const auto jacobian = [&](const Eigen::MatrixXd& q) {
    Eigen::MatrixXd out(3 * q.rows(), p);
    for (int c = 0; c < p; ++c) {
      const double h = c < 3 ? 1e-6 : 1e-3;  // rad, mm
      Eigen::VectorXd plus = Eigen::VectorXd::Zero(p), minus = Eigen::VectorXd::Zero(p);
      plus(c) = h;
      minus(c) = -h;
      out.col(c) = (points(plus, q) - points(minus, q)) / (2 * h);
    }
    return out;
  };
  const Eigen::MatrixXd j = jacobian(registration.q);
  const Eigen::VectorXd residual =
      points(Eigen::VectorXd::Zero(p), registration.q) -
      Eigen::Map<const Eigen::VectorXd>(Eigen::MatrixXd(registration.measured.transpose()).data(),
                                        registration.measured.size());
  const Eigen::Index dof = j.rows() - p;
  const double sigma2 = std::max(dof > 0 ? residual.squaredNorm() / static_cast<double>(dof)
                                         : residual.squaredNorm() / static_cast<double>(j.rows()),
                                 1e-4);  // at least (0.01 mm)^2
  Eigen::MatrixXd gram = j.transpose() * j;
  gram.diagonal().array() += 1e-12 * gram.diagonal().maxCoeff();
  const Eigen::MatrixXd covariance =
      sigma2 * gram.ldlt().solve(Eigen::MatrixXd::Identity(gram.rows(), gram.cols()));
  const Eigen::MatrixXd g = jacobian(use_q);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < use_q.rows(); ++i) {
    const Eigen::MatrixXd gi = g.middleRows(3 * i, 3);
    worst = std::max(worst, std::sqrt(std::max(0.0, (gi * covariance * gi.transpose()).trace())));
  }
  return worst;
}


Registration RegisterModel(const KinematicModel& model, Eigen::VectorXd* params,
                           const PoseDataset& data, const MeasurementOptions& measurement,
                           const RegistrationOptions& options) {
  std::vector<Eigen::Vector3d> points;
  Eigen::Matrix3d rotation;
  Registration reg = RegisterChain(model, *params, data, measurement, options, &points, &rotation);
  for (size_t k = 0; k < points.size(); ++k) {
    params->segment<3>(model.ToolPointIndex(static_cast<int>(k))) = points[k];
  }
  reg.tool_points = points;
  if (reg.orientation) {
    // The tool rotation parameters: the correction Rz Ry Rx of the nominal tool rotation.
    const Eigen::Matrix3d correction = model.NominalToolRotation().transpose() * rotation;
    const Eigen::Vector3d zyx = correction.eulerAngles(2, 1, 0);
    double* r = params->data() + model.ToolRotationIndex();
    r[0] = zyx(2);
    r[1] = zyx(1);
    r[2] = zyx(0);
    reg.tool_rotation = RotationLog(rotation);
  }
  return reg;
}

}  // namespace idcal
