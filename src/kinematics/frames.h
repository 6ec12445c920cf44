// Small frame helpers shared by the kinematics sources. Internal to the kinematics library.
#ifndef IDCAL_SRC_KINEMATICS_FRAMES_H_
#define IDCAL_SRC_KINEMATICS_FRAMES_H_

#include <vector>

#include <Eigen/Geometry>

namespace idcal {
namespace internal {

// Rz(theta) Tz(d) Tx(a) Rx(alpha): one standard DH link.
inline Eigen::Isometry3d DhLink(double theta, double d, double a, double alpha) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  t.translate(Eigen::Vector3d(a, 0.0, d));  // Tz and Tx commute
  t.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
  return t;
}

// (tx, ty, tz, rx, ry, rz) -> Trans(tx, ty, tz) Rz(rz) Ry(ry) Rx(rx).
inline Eigen::Isometry3d PoseFromVector(const std::vector<double>& v) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  t.linear() = (Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

}  // namespace internal
}  // namespace idcal

#endif  // IDCAL_SRC_KINEMATICS_FRAMES_H_
