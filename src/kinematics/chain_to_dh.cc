#include "idcal/kinematics/chain_to_dh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "frames.h"

namespace idcal {
using internal::DhLink;
using internal::PoseFromVector;
namespace {

// |z_i-1 x z_i| below which two consecutive axes count as parallel.
constexpr double kParallelSine = 1e-10;
// |axis n x flange z| below which the flange z counts as along axis n (the flange rotation takes
// the rest exactly, so this can be generous).
constexpr double kFlangeParallelSine = 1e-6;
// Distance [mm] below which a common normal has no direction (coincident axes, a point on an axis).
constexpr double kCoincidentMm = 1e-9;
// |cos theta| below which the two signs of x_i tie; the tie goes to the sign rule's default.
constexpr double kSignTie = 1e-9;
// The self-check: largest allowed distance [mm] between the table's and the chain's flange
// points (the origin and points kCheckLeverMm along each flange axis) and tool points, at
// kCheckPoses joint vectors; and the rounding bound, kRoundingUlps machine epsilons of the
// longest length in the table (seen: up to about 1.2 of them over random q).
constexpr double kCheckToleranceMm = 1e-6;
constexpr double kCheckLeverMm = 1000.0;
constexpr int kCheckPoses = 8;
constexpr double kRoundingUlps = 4.0;
// Largest |R^T R - I| entry accepted as a rotation.
constexpr double kOrthonormalTol = 1e-9;

// A frame from its origin, x and z axes (x is made normal to z first).
Eigen::Isometry3d MakeFrame(const Eigen::Vector3d& origin, const Eigen::Vector3d& x_dir,
                            const Eigen::Vector3d& z) {
  const Eigen::Vector3d x = (x_dir - z * z.dot(x_dir)).normalized();
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear().col(0) = x;
  frame.linear().col(1) = z.cross(x);
  frame.linear().col(2) = z;
  frame.translation() = origin;
  return frame;
}

// Angles in (-pi, pi]; atan2 gives -pi for a negative zero, which reads worse than pi.
double WrapAngle(double angle) {
  if (angle <= -M_PI + 1e-12) angle += 2.0 * M_PI;
  return angle;
}

// The inverse of PoseFromVector. With R = Rz(rz) Ry(ry) Rx(rx): rz = atan2(R10, R00), and
// M = Rz(-rz) R = Ry(ry) Rx(rx) = [cy, sy sx, sy cx; 0, cx, -sx; -sy, cy sx, cy cx], so
// rx = atan2(-M12, M11), ry = atan2(-M20, M00) (full precision near ry = +-pi/2 too).
std::vector<double> VectorFromPose(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  const double rz = std::atan2(r(1, 0), r(0, 0));
  const Eigen::Matrix3d m = Eigen::AngleAxisd(-rz, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r;
  const double rx = std::atan2(-m(1, 2), m(1, 1));
  const double ry = std::atan2(-m(2, 0), m(0, 0));
  const Eigen::Vector3d p = t.translation();
  return {p(0), p(1), p(2), WrapAngle(rx), WrapAngle(ry), WrapAngle(rz)};
}

// Feet of the common normal of two non-parallel lines p1 + s u and p2 + t v (unit u, v):
// minimising |p1 + s u - p2 - t v|^2 gives, with w = p1 - p2, b = u.v, e = u.w, f = v.w,
//   s = (b f - e) / (1 - b^2),  t = (f - b e) / (1 - b^2).
void CommonNormalFeet(const Eigen::Vector3d& p1, const Eigen::Vector3d& u,
                      const Eigen::Vector3d& p2, const Eigen::Vector3d& v, Eigen::Vector3d* foot1,
                      Eigen::Vector3d* foot2) {
  const Eigen::Vector3d w = p1 - p2;
  const double b = u.dot(v), e = u.dot(w), f = v.dot(w);
  const double denom = u.cross(v).squaredNorm();  // 1 - b^2, without the cancellation
  *foot1 = p1 + u * ((b * f - e) / denom);
  *foot2 = p2 + v * ((f - b * e) / denom);
}

// Throws unless t is finite with an orthonormal, right-handed rotation.
void CheckPose(const Eigen::Isometry3d& t, const std::string& what) {
  if (!t.matrix().allFinite()) throw std::invalid_argument("ChainToDh: " + what + " is not finite");
  const Eigen::Matrix3d r = t.linear();
  const double off = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(off < kOrthonormalTol) || !(r.determinant() > 0.0)) {
    std::ostringstream msg;
    msg << "ChainToDh: the rotation of " << what << " is not a rotation (|R^T R - I| = " << off
        << ", det " << r.determinant() << ")";
    throw std::invalid_argument(msg.str());
  }
}

void CheckChain(const JointChain& chain) {
  const int n = chain.NumJoints();
  if (n == 0) throw std::invalid_argument("ChainToDh: the chain has no joints");
  for (int i = 0; i < n; ++i) CheckPose(chain.parent_T_joint[i], "joint " + std::to_string(i + 1));
  CheckPose(chain.last_T_flange, "the flange");
  if (!chain.tool_point.allFinite()) {
    throw std::invalid_argument("ChainToDh: the tool point is not finite");
  }
  if (!chain.joint_names.empty() && static_cast<int>(chain.joint_names.size()) != n) {
    throw std::invalid_argument("ChainToDh: " + std::to_string(chain.joint_names.size()) +
                                " joint names for " + std::to_string(n) + " joints");
  }
  if (!chain.links.empty() && static_cast<int>(chain.links.size()) != n) {
    throw std::invalid_argument("ChainToDh: " + std::to_string(chain.links.size()) +
                                " links for " + std::to_string(n) + " joints");
  }
  for (const LinkInertia& link : chain.links) {
    if (!std::isfinite(link.mass) || link.mass < 0.0 || !link.com.allFinite()) {
      throw std::invalid_argument("ChainToDh: a link mass is negative, or a mass or centre of "
                                  "mass not finite");
    }
  }
}

// Largest distance [mm] between the table's and the chain's flange and tool points over a few
// joint vectors.
double TableError(const JointChain& chain, const RobotGeometry& geometry) {
  const JointChain table = DhToChain(geometry);
  const int n = chain.NumJoints();
  double worst = 0.0;
  for (int k = 0; k < kCheckPoses; ++k) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q(i) = k == 0 ? 0.0 : 2.5 * std::sin(1.3 * k + 0.7 * i);
    const Eigen::Isometry3d want = chain.FlangePose(q), got = table.FlangePose(q);
    worst = std::max(worst, (want.translation() - got.translation()).norm());
    const double rotation = (want.linear() - got.linear()).colwise().norm().maxCoeff();
    worst = std::max(worst, kCheckLeverMm * rotation);
    worst = std::max(worst, (chain.Position(q) - table.Position(q)).norm());
  }
  return worst;
}

}  // namespace

RobotGeometry ChainToDh(const JointChain& chain, const std::string& robot_name) {
  CheckChain(chain);
  const int n = chain.NumJoints();

  // Joint frames and axes at q = 0, in the base frame.
  std::vector<Eigen::Isometry3d> joint(n);
  Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
  for (int i = 0; i < n; ++i) {
    f = f * chain.parent_T_joint[i];
    joint[i] = f;
  }
  const auto point = [&](int i) -> Eigen::Vector3d { return joint[i].translation(); };
  const auto axis = [&](int i) -> Eigen::Vector3d { return joint[i].linear().col(2); };
  const Eigen::Isometry3d flange = joint[n - 1] * chain.last_T_flange;

  // DH frames 1 .. n at q = 0 (dh[0] is set last), built along the rules in the header.
  std::vector<Eigen::Isometry3d> dh(n + 1);
  // o_0: the point of axis 1 nearest the base origin.
  Eigen::Vector3d prev_origin = point(0) - axis(0) * axis(0).dot(point(0));
  Eigen::Vector3d prev_x = Eigen::Vector3d::Zero();  // none before x_1
  // Frame 1's fallback x when axes 1 and 2 coincide: the base x (or y) normal to axis 1.
  const Eigen::Vector3d z0 = axis(0);
  Eigen::Vector3d reference_x = Eigen::Vector3d::UnitX() - z0 * z0.x();
  if (reference_x.norm() < 0.1) reference_x = Eigen::Vector3d::UnitY() - z0 * z0.y();
  // Keeps theta_i within +-pi/2; from joint 2 on (x_1 keeps the sign it was built with).
  const auto keep_theta_small = [&](int i, Eigen::Vector3d x) {
    if (i > 1 && x.dot(prev_x) < -kSignTie) x = -x;
    return x;
  };
  double closest_sine = 1.0;  // smallest |z_i-1 x z_i| above kParallelSine, for the error text
  int closest_joint = 0;
  for (int i = 1; i < n; ++i) {
    const Eigen::Vector3d z_prev = axis(i - 1), z = axis(i);
    const Eigen::Vector3d normal = z_prev.cross(z);
    const double sine = normal.norm();
    Eigen::Vector3d origin, x;
    if (sine >= kParallelSine) {
      Eigen::Vector3d foot_prev;
      CommonNormalFeet(point(i - 1), z_prev, point(i), z, &foot_prev, &origin);
      x = keep_theta_small(i, normal / sine);
      if (sine < closest_sine) {
        closest_sine = sine;
        closest_joint = i;
      }
    } else {
      // d_i = 0: the foot on axis i+1 of the perpendicular from o_i-1.
      origin = point(i) + z * z.dot(prev_origin - point(i));
      Eigen::Vector3d v = origin - prev_origin;
      v -= z_prev * z_prev.dot(v);
      if (v.norm() < kCoincidentMm) {
        x = i > 1 ? prev_x : reference_x;
      } else {
        x = keep_theta_small(i, v.normalized());
      }
    }
    dh[i] = MakeFrame(origin, x, z);
    prev_origin = origin;
    prev_x = dh[i].linear().col(0);
  }
  {
    // DH frame n: the flange, as far as one DH link reaches.
    const Eigen::Vector3d z_prev = axis(n - 1);
    const Eigen::Vector3d flange_z = flange.linear().col(2), flange_x = flange.linear().col(0);
    const Eigen::Vector3d flange_origin = flange.translation();
    const Eigen::Vector3d normal = z_prev.cross(flange_z);
    const double sine = normal.norm();
    const Eigen::Vector3d on_axis = prev_origin;  // o_n-1 lies on axis n
    Eigen::Vector3d origin, x, z;
    if (sine < kFlangeParallelSine) {
      z = z_prev.dot(flange_z) >= 0.0 ? z_prev : Eigen::Vector3d(-z_prev);
      origin = flange_origin;
      Eigen::Vector3d radial = origin - on_axis;
      radial -= z_prev * z_prev.dot(radial);
      x = radial.norm() < kCoincidentMm ? flange_x : radial.normalized();
    } else {
      Eigen::Vector3d foot_axis;
      CommonNormalFeet(on_axis, z_prev, flange_origin, flange_z, &foot_axis, &origin);
      x = normal / sine;
      if (x.dot(flange_x) < -kSignTie) x = -x;
      z = flange_z;
    }
    dh[n] = MakeFrame(origin, x, z);
  }
  // DH frame 0: on axis 1 with x_0 = x_1, so theta_1 = 0.
  {
    const Eigen::Vector3d origin0 = point(0) - z0 * z0.dot(point(0));
    dh[0] = MakeFrame(origin0, dh[1].linear().col(0), z0);
  }

  RobotGeometry g;
  g.name = robot_name;
  for (int i = 1; i <= n; ++i) {
    const Eigen::Matrix4d m = (dh[i - 1].inverse() * dh[i]).matrix();
    // m = Rz(theta) Tz(d) Tx(a) Rx(alpha)
    //   = [c, -s ca, s sa, a c;  s, c ca, -c sa, a s;  0, sa, ca, d].
    const double theta = std::atan2(m(1, 0), m(0, 0));
    const double alpha = std::atan2(m(2, 1), m(2, 2));
    const double a = m(0, 3) * std::cos(theta) + m(1, 3) * std::sin(theta);
    const std::string name = chain.joint_names.empty() ? "" : chain.joint_names[i - 1];
    g.AddJoint(WrapAngle(theta), m(2, 3), a, WrapAngle(alpha), -2.0 * M_PI, 2.0 * M_PI, name);
  }
  g.base = VectorFromPose(dh[0]);
  g.flange = VectorFromPose(dh[n].inverse() * flange);
  g.tool_point = chain.last_T_flange.inverse() * chain.tool_point;
  for (int i = 0; i < static_cast<int>(chain.links.size()); ++i) {
    LinkInertia link = chain.links[i];
    link.com = dh[i + 1].inverse() * (joint[i] * chain.links[i].com);
    g.links.push_back(link);
  }

  double longest = std::max(Eigen::Vector3d(g.base[0], g.base[1], g.base[2]).norm(),
                            Eigen::Vector3d(g.flange[0], g.flange[1], g.flange[2]).norm());
  for (int i = 0; i < n; ++i) longest = std::max({longest, std::abs(g.d[i]), std::abs(g.a[i])});
  const double rounding = kRoundingUlps * std::numeric_limits<double>::epsilon() * longest;
  const double error = TableError(chain, g);
  if (!(error <= kCheckToleranceMm && rounding <= kCheckToleranceMm)) {
    std::ostringstream msg;
    msg << "ChainToDh: the standard DH table misses the chain by " << error
        << " mm at the poses checked, and its longest length (" << longest
        << " mm) may round to errors of " << rounding << " mm (limit " << kCheckToleranceMm
        << " mm)";
    if (closest_joint > 0 && closest_sine < 1e-5) {
      msg << ": axes " << closest_joint << " and " << (closest_joint + 1) << " are "
          << std::asin(closest_sine) << " rad from parallel, which puts their common normal "
          << "too far away for double precision; use a model without this singularity "
          << "(mdh, poe, cpc)";
    }
    throw std::invalid_argument(msg.str());
  }
  return g;
}

JointChain DhToChain(const RobotGeometry& geometry) {
  std::string error;
  if (!geometry.IsValid(&error)) throw std::invalid_argument("DhToChain: " + error);
  const int n = geometry.NumJoints();
  JointChain chain;
  std::vector<Eigen::Isometry3d> link(n);
  for (int i = 0; i < n; ++i) {
    link[i] = DhLink(geometry.theta_offset[i], geometry.d[i], geometry.a[i], geometry.alpha[i]);
  }
  chain.parent_T_joint.push_back(PoseFromVector(geometry.base));
  for (int i = 0; i + 1 < n; ++i) chain.parent_T_joint.push_back(link[i]);
  chain.last_T_flange = link[n - 1] * PoseFromVector(geometry.flange);
  chain.tool_point = chain.last_T_flange * geometry.tool_point;
  chain.joint_names = geometry.joint_names;
  for (int i = 0; i < static_cast<int>(geometry.links.size()); ++i) {
    LinkInertia l = geometry.links[i];
    l.com = link[i] * geometry.links[i].com;
    chain.links.push_back(l);
  }
  return chain;
}

}  // namespace idcal
