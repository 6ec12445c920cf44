// Shared machinery of the serial-chain models: the parameter layout with its base correction and
// tool block, the forward kinematics as a product of one transform per joint, and its residual
// with the analytic Jacobian (kinematic_model.h explains both). Internal to the kinematics
// library.
//
// A concrete model derives as  class DhModel : public ChainModel<DhModel>  and describes the
// transform of joint i (0-based) from its LinkSize() parameters and its joint angle in one of two
// ways:
//   elementary (kElementary = true): as a product of rotations about and translations along the
//     axes of the moving frame,
//       template <typename T, class Sink> void LinkOps(int i, const T* link, const T& q, Sink* s) const;
//     calling s->Rot(axis, angle, param) / s->Trans(axis, length, param) in order (param = the
//     link parameter the value is, or adds to; -1 for none). Every derivative is then geometric:
//     a rotation parameter turns the points about its world axis w through its frame origin o
//     (dp = w x (p - o), omega = w), a translation moves them along w (dp = w);
//   general (kElementary = false): as a transform,
//       template <typename T> Rigid<T> LinkT(int i, const T* link, const T& q) const;
//     differentiated per link by a small forward-mode (ceres::Jet) pass.
// Each model's .cc is the one translation unit that instantiates the templates.
#ifndef IDCAL_SRC_KINEMATICS_CHAIN_MODEL_H_
#define IDCAL_SRC_KINEMATICS_CHAIN_MODEL_H_

#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <ceres/dynamic_autodiff_cost_function.h>
#include <ceres/jet.h>
#include <Eigen/Geometry>

#include "idcal/kinematics/kinematic_model.h"
#include "idcal/kinematics/robot_geometry.h"
#include "rigid.h"

namespace idcal {
namespace internal {

// Number of derivatives Ceres propagates per pass of the dynamic autodiff.
constexpr int kAutodiffStride = 16;
// The largest number of parameters of one joint's link (CPC has 7).
constexpr int kMaxLinkSize = 8;

// vee of the (skew-symmetric) matrix dR R^T: the angular velocity of a rotation derivative.
inline Eigen::Vector3d AngularVelocity(const Eigen::Matrix3d& dR, const Eigen::Matrix3d& R) {
  const Eigen::Matrix3d w = dR * R.transpose();
  return Eigen::Vector3d(w(2, 1) - w(1, 2), w(0, 2) - w(2, 0), w(1, 0) - w(0, 1)) / 2.0;
}

// The inverse right Jacobian of SO(3) at phi: d log(E exp([d])) / d d at d = 0, E = exp([phi]).
Eigen::Matrix3d InverseRightJacobian(const Eigen::Vector3d& phi);

// Accumulates elementary rotations and translations about the axes of the moving frame.
template <typename T>
struct FrameBuilder {
  Rigid<T> x;
  // x = x * Rot_axis(angle): only the two other columns of R change.
  void Rot(int axis, const T& angle, int /*param*/ = -1) {
    using std::cos;
    using std::sin;
    RotCosSin(axis, cos(angle), sin(angle));
  }
  // The same with c = cos(angle), s = sin(angle) given.
  void RotCosSin(int axis, const T& c, const T& s) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const Vec3<T> ca = x.R.col(a), cb = x.R.col(b);
    x.R.col(a) = c * ca + s * cb;
    x.R.col(b) = c * cb - s * ca;
  }
  // x = x * Trans_axis(length).
  void Trans(int axis, const T& length, int /*param*/ = -1) { x.t += x.R.col(axis) * length; }
};

// cos and sin of the angles of the last evaluation, by parameter column: within one solver
// evaluation every pose shares the link and base angles, so only the joint rotations (whose angle
// changes with the pose) pay for a sincos. A hit needs the same bits, so the result is the one
// std::cos/std::sin would give.
class TrigCache {
 public:
  void CosSin(int column, double angle, double* c, double* s) {
    if (static_cast<size_t>(column) >= entries_.size()) entries_.resize(column + 1);
    Entry& e = entries_[column];
    if (!e.valid || std::memcmp(&e.angle, &angle, sizeof angle) != 0) {
      e.angle = angle;
      e.c = std::cos(angle);
      e.s = std::sin(angle);
      e.valid = true;
    }
    *c = e.c;
    *s = e.s;
  }
  static TrigCache& ThreadLocal() {
    thread_local TrigCache cache;
    return cache;
  }

 private:
  struct Entry {
    double angle = 0, c = 1, s = 0;
    bool valid = false;
  };
  std::vector<Entry> entries_;
};

// A FrameBuilder<double> whose parameter rotations go through the thread's TrigCache; `offset`
// is the column of the current link's first parameter (0 for the base operations).
struct CachedFrameBuilder {
  FrameBuilder<double> builder;
  TrigCache* cache = &TrigCache::ThreadLocal();
  int offset = 0;
  void Rot(int axis, double angle, int param) {
    if (param < 0) {
      builder.Rot(axis, angle);
      return;
    }
    double c, s;
    cache->CosSin(offset + param, angle, &c, &s);
    builder.RotCosSin(axis, c, s);
  }
  void Trans(int axis, double length, int /*param*/) { builder.Trans(axis, length); }
};

// The base correction Trans(tx, ty, tz) Rz(rz) Ry(ry) Rx(rx) of params[0 .. 5] as elementary
// operations (param = the index in params).
template <typename T, class Sink>
void BaseOps(const T* p, Sink* sink) {
  sink->Trans(0, p[0], 0);
  sink->Trans(1, p[1], 1);
  sink->Trans(2, p[2], 2);
  sink->Rot(2, p[5], 5);
  sink->Rot(1, p[4], 4);
  sink->Rot(0, p[3], 3);
}

class ChainModelBase : public KinematicModel {
 public:
  const std::string& Name() const override { return name_; }
  const std::string& RobotName() const override { return robot_name_; }
  int NumJoints() const override { return num_joints_; }
  const MeasurementLayout& Layout() const override { return layout_; }
  const std::vector<ParameterInfo>& Parameters() const override { return params_; }
  const Eigen::VectorXd& NominalParameters() const override { return nominal_; }
  std::vector<int> IdentificationPriority() const override { return priority_; }
  int ToolPointIndex(int k) const override { return tool_ + 3 * k; }
  int ToolRotationIndex() const override { return tool_rotation_; }
  const Eigen::Matrix3d& NominalToolRotation() const override { return tool_rotation0_; }

 protected:
  ChainModelBase(std::string name, const RobotGeometry& geometry, const MeasurementLayout& layout);

  // Appends a parameter and returns its index.
  int AddParameter(const std::string& name, ParameterUnit unit, double nominal);
  // Appends the six base-correction parameters base_tx, base_ty, base_tz [mm],
  // base_rx, base_ry, base_rz [rad] with the robot's nominal base pose; returns the index of
  // base_tx.
  int AddBaseParameters();
  // Marks the start of the per-joint blocks, each `link_size` (<= kMaxLinkSize) parameters long.
  void BeginLinks(int link_size);
  // Appends the tool block: PREFIX_x, PREFIX_y, PREFIX_z [mm] for tool point 1 and
  // PREFIX_<k>_x.. for point k >= 2 with the nominal `points` (Layout().points of them, in the
  // last frame), then, with orientation, tool_rx, tool_ry, tool_rz [rad] (nominal 0) correcting
  // `rotation0`.
  void AddToolBlock(const std::string& prefix, const std::vector<Eigen::Vector3d>& points,
                    const Eigen::Matrix3d& rotation0);
  // The priority every chain model uses: the tool block first (the target's mount is what is
  // least known), then joint by joint the link parameters in `order_in_link` (offsets within a
  // block), the base correction last (the first links duplicate most of it).
  void SetToolLinksBasePriority(const std::vector<int>& order_in_link);

  int LinkSize() const { return link_size_; }
  // Parameters of joint i (0-based), read from the full vector.
  template <typename T>
  const T* Link(const T* p, int i) const {
    return p + first_link_ + i * link_size_;
  }
  template <typename T>
  Vec3<T> ToolPointT(const T* p, int k) const {
    const int at = tool_ + 3 * k;
    return Vec3<T>(p[at], p[at + 1], p[at + 2]);
  }
  // Base correction  base_T_robot = Trans(tx, ty, tz) * Rz(rz) * Ry(ry) * Rx(rx),
  // read from params[0 .. 5].
  template <typename T>
  static Rigid<T> BaseTransform(const T* p) {
    FrameBuilder<T> builder;
    BaseOps(p, &builder);
    return builder.x;
  }
  // The tool rotation correction Rz(rz) Ry(ry) Rx(rx) from its three parameters.
  template <typename T>
  static Mat3<T> ToolCorrection(const T* r) {
    FrameBuilder<T> builder;
    builder.Rot(2, r[2]);
    builder.Rot(1, r[1]);
    builder.Rot(0, r[0]);
    return builder.x.R;
  }

 private:
  std::string name_;
  std::string robot_name_;
  int num_joints_;
  MeasurementLayout layout_;
  std::vector<double> nominal_base_;
  std::vector<ParameterInfo> params_;
  Eigen::VectorXd nominal_;
  std::vector<int> priority_;
  int first_link_ = 0;
  int link_size_ = 0;
  int tool_ = 0;
  int tool_rotation_ = -1;
  Eigen::Matrix3d tool_rotation0_ = Eigen::Matrix3d::Identity();
};

template <class Derived>
class ChainModel : public ChainModelBase {
 public:
  using KinematicModel::Position;

  Eigen::Vector3d Point(const double* params, const double* q, int k) const override {
    return FrameT<double>(params, q).Apply(ToolPointT(params, k));
  }

  void LastFrame(const double* params, const double* q, Eigen::Matrix3d* rotation,
                 Eigen::Vector3d* origin) const override {
    const Rigid<double> frame = FrameT<double>(params, q);
    *rotation = frame.R;
    *origin = frame.t;
  }

  Eigen::Matrix3d Orientation(const double* params, const double* q) const override {
    Eigen::Matrix3d R = FrameT<double>(params, q).R * NominalToolRotation();
    if (ToolRotationIndex() >= 0) R = R * ToolCorrection(params + ToolRotationIndex());
    return R;
  }

  void Evaluate(const double* params, const PoseObservation& observation, double* residual,
                double* jacobian) const override {
    EvaluateImpl(params, observation, residual, jacobian, nullptr);
  }
  // Elementary models: the joint angle of link i enters as Rot(z, q + link[0]), so the joint
  // column is link parameter 0's; general models: one more forward-mode component.
  void EvaluateWithJoints(const double* params, const PoseObservation& observation,
                          double* residual, double* jacobian,
                          double* joint_jacobian) const override {
    thread_local std::vector<double> full;
    if (jacobian == nullptr) {
      full.resize(static_cast<size_t>(Layout().NumResiduals()) * NumParameters());
      jacobian = full.data();
    }
    EvaluateImpl(params, observation, residual, jacobian, joint_jacobian);
  }

  ceres::CostFunction* NewAutoDiffPositionResidual(const Eigen::VectorXd& q,
                                                   const Eigen::Vector3d& measured) const override {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<Residual, kAutodiffStride>(
        new Residual(Self(), q, measured));
    cost->AddParameterBlock(NumParameters());
    cost->SetNumResiduals(3);
    return cost;
  }

  std::unique_ptr<KinematicModel> Clone() const override {
    return std::make_unique<Derived>(Self());
  }

 protected:
  using ChainModelBase::ChainModelBase;

  // F(q) = Base * L_1(q_1) * ... * L_n(q_n).
  template <typename T>
  Rigid<T> FrameT(const T* p, const double* q) const {
    if constexpr (Derived::kElementary && std::is_same_v<T, double>) {
      CachedFrameBuilder builder;
      BaseOps(p, &builder);
      for (int i = 0; i < NumJoints(); ++i) {
        builder.offset = static_cast<int>(Link(p, i) - p);
        Self().LinkOps(i, Link(p, i), q[i], &builder);
      }
      return builder.builder.x;
    } else if constexpr (Derived::kElementary) {
      FrameBuilder<T> builder;
      BaseOps(p, &builder);
      for (int i = 0; i < NumJoints(); ++i) Self().LinkOps(i, Link(p, i), T(q[i]), &builder);
      return builder.x;
    } else {
      Rigid<T> x = BaseTransform(p);
      for (int i = 0; i < NumJoints(); ++i) x = x * Self().LinkT(i, Link(p, i), T(q[i]));
      return x;
    }
  }

 private:
  const Derived& Self() const { return static_cast<const Derived&>(*this); }
  void EvaluateImpl(const double* params, const PoseObservation& observation, double* residual,
                    double* jacobian, double* joint_jacobian) const;

  // Records, for every elementary operation with a parameter, its world axis and origin.
  struct AxisRecorder {
    struct Entry {
      int column;
      bool rotation;
      Eigen::Vector3d axis, origin;
    };
    CachedFrameBuilder frame;
    std::vector<Entry> entries;
    void Rot(int axis, double angle, int param) {
      if (param >= 0) {
        entries.push_back({frame.offset + param, true, frame.builder.x.R.col(axis), frame.builder.x.t});
      }
      frame.Rot(axis, angle, param);
    }
    void Trans(int axis, double length, int param) {
      if (param >= 0) {
        entries.push_back({frame.offset + param, false, frame.builder.x.R.col(axis), frame.builder.x.t});
      }
      frame.Trans(axis, length, param);
    }
  };

  // r = FK(params, q) - measured; keeps its own copy of the (small, immutable) model.
  struct Residual {
    Residual(const Derived& m, const Eigen::VectorXd& joints, const Eigen::Vector3d& meas)
        : model(m), q(joints), measured(meas) {}
    template <typename T>
    bool operator()(T const* const* blocks, T* residual) const {
      const Vec3<T> p = model.template FrameT<T>(blocks[0], q.data())
                            .Apply(model.template ToolPointT<T>(blocks[0], 0));
      for (int k = 0; k < 3; ++k) residual[k] = p(k) - measured(k);
      return true;
    }
    Derived model;
    Eigen::VectorXd q;
    Eigen::Vector3d measured;
  };
};

template <class Derived>
void ChainModel<Derived>::EvaluateImpl(const double* p, const PoseObservation& obs,
                                       double* residual, double* jacobian,
                                       double* joint_jacobian) const {
  const int n = NumJoints();
  const int num_points = Layout().points;
  const bool with_orientation = Layout().orientation;
  const double* q = obs.q.data();
  const auto point_weight = [&](int k, int c) {
    return obs.point_weights.rows() == 0 ? 1.0 : obs.point_weights(k, c);
  };
  if (jacobian == nullptr) {
    // The residual alone: the frame without recording axes.
    const Rigid<double> frame = FrameT<double>(p, q);
    for (int k = 0; k < num_points; ++k) {
      const Eigen::Vector3d x = frame.Apply(ToolPointT(p, k));
      for (int c = 0; c < 3; ++c) residual[3 * k + c] = point_weight(k, c) * (x(c) - obs.points(k, c));
    }
    if (with_orientation) {
      const Eigen::Matrix3d R =
          frame.R * NominalToolRotation() * ToolCorrection(p + ToolRotationIndex());
      const Eigen::Vector3d phi = RotationLog(obs.rotation * R.transpose());
      for (int c = 0; c < 3; ++c) residual[3 * num_points + c] = obs.rotation_weights(c) * phi(c);
    }
    return;
  }

  // Forward pass. Elementary operations (the base, and every link of an elementary model) record
  // their world axes; a general model keeps the frames before and after each link.
  thread_local AxisRecorder recorder;  // reused: no allocation per residual
  recorder.entries.clear();
  recorder.frame.builder = FrameBuilder<double>();
  recorder.frame.offset = 0;
  BaseOps(p, &recorder);
  std::vector<Rigid<double>> before, links;
  if constexpr (!Derived::kElementary) {
    before.resize(n);
    links.resize(n);
  }
  for (int i = 0; i < n; ++i) {
    recorder.frame.offset = static_cast<int>(Link(p, i) - p);
    if constexpr (Derived::kElementary) {
      Self().LinkOps(i, Link(p, i), q[i], &recorder);
    } else {
      before[i] = recorder.frame.builder.x;
      links[i] = Self().LinkT(i, Link(p, i), q[i]);
      recorder.frame.builder.x = recorder.frame.builder.x * links[i];
    }
  }
  const Rigid<double> frame = recorder.frame.builder.x;
  thread_local std::vector<Eigen::Vector3d> x;
  x.resize(num_points);
  for (int k = 0; k < num_points; ++k) {
    x[k] = frame.Apply(ToolPointT(p, k));
    for (int c = 0; c < 3; ++c) {
      residual[3 * k + c] = point_weight(k, c) * (x[k](c) - obs.points(k, c));
    }
  }
  Eigen::Matrix3d to_frame = NominalToolRotation();  // R_tool0 * correction
  Eigen::Vector3d phi = Eigen::Vector3d::Zero();
  const int rot_row = 3 * num_points;
  if (with_orientation) {
    to_frame = to_frame * ToolCorrection(p + ToolRotationIndex());
    phi = RotationLog(obs.rotation * (frame.R * to_frame).transpose());
    for (int c = 0; c < 3; ++c) residual[rot_row + c] = obs.rotation_weights(c) * phi(c);
  }
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
      jacobian, Layout().NumResiduals(), NumParameters());
  J.setZero();
  // d residual_rot / d param = -W_r Jr^-1(phi) omega, omega the spatial angular velocity.
  Eigen::Matrix3d rot_map = Eigen::Matrix3d::Zero();
  if (with_orientation) {
    rot_map = -(obs.rotation_weights.asDiagonal() * InverseRightJacobian(phi));
  }
  const auto add_point = [&](int k, int col, const Eigen::Vector3d& dx) {
    for (int c = 0; c < 3; ++c) J(3 * k + c, col) = point_weight(k, c) * dx(c);
  };
  const auto add_rotation = [&](int col, const Eigen::Vector3d& omega) {
    J.block<3, 1>(rot_row, col) = rot_map * omega;
  };

  // Elementary operations: dp = w x (p - o) and omega = w for a rotation, dp = w for a
  // translation.
  for (const typename AxisRecorder::Entry& e : recorder.entries) {
    for (int k = 0; k < num_points; ++k) {
      add_point(k, e.column, e.rotation ? Eigen::Vector3d(e.axis.cross(x[k] - e.origin)) : e.axis);
    }
    if (with_orientation && e.rotation) add_rotation(e.column, e.axis);
  }
  // Tool points: dx_k / dt_k = F.R.
  for (int k = 0; k < num_points; ++k) {
    for (int c = 0; c < 3; ++c) add_point(k, ToolPointIndex(k) + c, frame.R.col(c));
  }
  // Tool rotation correction Rz(rz) Ry(ry) Rx(rx) after F.R * R_tool0: rotations only.
  if (with_orientation) {
    FrameBuilder<double> tool;
    tool.x.R = frame.R * NominalToolRotation();
    const double* r = p + ToolRotationIndex();
    for (int axis : {2, 1, 0}) {
      add_rotation(ToolRotationIndex() + axis, tool.x.R.col(axis));
      tool.Rot(axis, r[axis]);
    }
  }
  const int rows = Layout().NumResiduals();
  const auto joint_column = [&](int i, int col) {
    for (int r = 0; r < rows; ++r) joint_jacobian[r * n + i] = J(r, col);
  };
  // General links: one forward-mode pass over each link's own parameters, and the joint angle
  // as component m when the joint Jacobian is wanted.
  if constexpr (Derived::kElementary) {
    if (joint_jacobian != nullptr) {
      for (int i = 0; i < n; ++i) joint_column(i, static_cast<int>(Link(p, i) - p));
    }
  } else {
    using Jet = ceres::Jet<double, kMaxLinkSize>;
    const int m = LinkSize();
    const bool joints = joint_jacobian != nullptr;
    const int dims = joints ? m + 1 : m;
    static_assert(kMaxLinkSize >= 8, "a general link needs a spare component for its joint");
    Jet lp[kMaxLinkSize];
    for (int i = 0; i < n; ++i) {
      const double* link = Link(p, i);
      for (int j = 0; j < m; ++j) lp[j] = Jet(link[j], j);
      const Rigid<Jet> L = Self().LinkT(i, lp, joints ? Jet(q[i], m) : Jet(q[i]));
      const Rigid<double>& B = before[i];
      // The frame after link i, and the tool points in it.
      const Rigid<double> after = B * links[i];
      const int col0 = static_cast<int>(link - p);
      for (int k = 0; k < num_points; ++k) {
        const Eigen::Vector3d s = after.R.transpose() * (x[k] - after.t);
        const Vec3<Jet> v = L.Apply(s.cast<Jet>());
        for (int j = 0; j < dims; ++j) {
          const Eigen::Vector3d dx = B.R * Eigen::Vector3d(v(0).v[j], v(1).v[j], v(2).v[j]);
          if (j < m) {
            add_point(k, col0 + j, dx);
          } else {
            for (int c = 0; c < 3; ++c) joint_jacobian[(3 * k + c) * n + i] = point_weight(k, c) * dx(c);
          }
        }
      }
      if (with_orientation) {
        Eigen::Matrix3d d;
        for (int j = 0; j < dims; ++j) {
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) d(a, b) = L.R(a, b).v[j];
          const Eigen::Vector3d omega = B.R * AngularVelocity(d, links[i].R);
          if (j < m) {
            add_rotation(col0 + j, omega);
          } else {
            const Eigen::Vector3d dr = rot_map * omega;
            for (int c = 0; c < 3; ++c) joint_jacobian[(rot_row + c) * n + i] = dr(c);
          }
        }
      }
    }
  }
}

}  // namespace internal
}  // namespace idcal

#endif  // IDCAL_SRC_KINEMATICS_CHAIN_MODEL_H_
