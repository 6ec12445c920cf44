// Rigid transforms templated on the scalar, so that ceres::Jet passes through the forward
// kinematics. Internal to the kinematics library.
#ifndef IDCAL_SRC_KINEMATICS_RIGID_H_
#define IDCAL_SRC_KINEMATICS_RIGID_H_

#include <cmath>

#include <Eigen/Core>

namespace idcal {
namespace internal {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

// aMb: maps coordinates in frame b to frame a,  p_a = R * p_b + t.
template <typename T>
struct Rigid {
  Mat3<T> R = Mat3<T>::Identity();
  Vec3<T> t = Vec3<T>::Zero();

  Rigid operator*(const Rigid& other) const {
    Rigid out;
    out.R = R * other.R;
    out.t = R * other.t + t;
    return out;
  }
  Vec3<T> Apply(const Vec3<T>& p) const { return R * p + t; }
};

template <typename T>
Rigid<T> RotX(const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle), s = sin(angle);
  Rigid<T> out;
  out.R << T(1), T(0), T(0), T(0), c, -s, T(0), s, c;
  return out;
}

template <typename T>
Rigid<T> RotY(const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle), s = sin(angle);
  Rigid<T> out;
  out.R << c, T(0), s, T(0), T(1), T(0), -s, T(0), c;
  return out;
}

template <typename T>
Rigid<T> RotZ(const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle), s = sin(angle);
  Rigid<T> out;
  out.R << c, -s, T(0), s, c, T(0), T(0), T(0), T(1);
  return out;
}

template <typename T>
Rigid<T> Translation(const T& x, const T& y, const T& z) {
  Rigid<T> out;
  out.t << x, y, z;
  return out;
}

// Rotation by `angle` about the unit axis w through the point r (Rodrigues):
//   p -> R (p - r) + r,  R = I + sin(angle) [w]x + (1 - cos(angle)) [w]x^2
template <typename T>
Rigid<T> RotationAboutLine(const Vec3<T>& w, const Vec3<T>& r, const T& angle) {
  using std::cos;
  using std::sin;
  Mat3<T> K;
  K << T(0), -w(2), w(1), w(2), T(0), -w(0), -w(1), w(0), T(0);
  Rigid<T> out;
  out.R = Mat3<T>::Identity() + sin(angle) * K + (T(1) - cos(angle)) * (K * K);
  out.t = r - out.R * r;
  return out;
}

}  // namespace internal
}  // namespace idcal

#endif  // IDCAL_SRC_KINEMATICS_RIGID_H_
