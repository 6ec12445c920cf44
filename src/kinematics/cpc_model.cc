#include "idcal/kinematics/cpc_model.h"

#include <cmath>

#include "chain_model.h"

namespace idcal {
namespace {

using internal::Rigid;
using internal::Vec3;

class CpcModel final : public internal::ChainModel<CpcModel> {
 public:
  explicit CpcModel(const RobotGeometry& g) : ChainModel("cpc", g) {
    AddBaseParameters();
    first_link_ = NumParameters();
    // DH link Rz(q+theta) Tz(d) Tx(a) Rx(alpha) = Rz(q+theta) Rx(alpha) Trans(a, d sin, d cos),
    // and R(b) = Rx(alpha) exactly for b = (0, -sin alpha, cos alpha).
    for (int i = 0; i < g.NumJoints(); ++i) {
      const std::string j = std::to_string(i + 1);
      const double s = std::sin(g.alpha[i]), c = std::cos(g.alpha[i]);
      AddParameter("o" + j, ParameterUnit::kRadian, g.theta_offset[i]);
      AddParameter("b" + j + "x", ParameterUnit::kDimensionless, 0.0);
      AddParameter("b" + j + "y", ParameterUnit::kDimensionless, -s);
      AddParameter("b" + j + "z", ParameterUnit::kDimensionless, c);
      AddParameter("l" + j + "x", ParameterUnit::kMillimetre, g.a[i]);
      AddParameter("l" + j + "y", ParameterUnit::kMillimetre, g.d[i] * s);
      AddParameter("l" + j + "z", ParameterUnit::kMillimetre, g.d[i] * c);
    }
    tool_ = AddToolParameters("tool", g.tool_point);
    // The tool point first; per link the axis direction and translation before the offset,
    // which is the most often redundant; the base correction last.
    std::vector<int> priority = Range(tool_, tool_ + 3);
    for (int i = 0; i < g.NumJoints(); ++i) {
      const int link = first_link_ + 7 * i;
      for (int k = 1; k < 7; ++k) priority.push_back(link + k);
      priority.push_back(link);
    }
    for (int k : Range(0, first_link_)) priority.push_back(k);
    SetPriority(priority);
  }

  template <typename T>
  Vec3<T> PositionT(const T* p, const double* q) const {
    using std::sqrt;
    Rigid<T> x = BaseTransform(p);
    const T* link = p + first_link_;
    for (int i = 0; i < NumJoints(); ++i, link += 7) {
      Vec3<T> b(link[1], link[2], link[3]);
      b /= sqrt(b.squaredNorm());
      const T k = T(1) / (T(1) + b(2));
      Rigid<T> rb;
      rb.R << T(1) - b(0) * b(0) * k, -b(0) * b(1) * k, b(0),  //
          -b(0) * b(1) * k, T(1) - b(1) * b(1) * k, b(1),      //
          -b(0), -b(1), b(2);
      x = x * internal::RotZ(T(q[i]) + link[0]) * rb *
          internal::Translation(link[4], link[5], link[6]);
    }
    return x.Apply(Vec3<T>(p[tool_], p[tool_ + 1], p[tool_ + 2]));
  }

 private:
  int first_link_ = 0;
  int tool_ = 0;
};

}  // namespace

std::unique_ptr<KinematicModel> NewCpcModel(const RobotGeometry& nominal) {
  return std::make_unique<CpcModel>(nominal);
}

}  // namespace idcal
