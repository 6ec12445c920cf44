#include "idcal/kinematics/mcpc_model.h"

#include <cmath>

#include "chain_model.h"

namespace idcal {
namespace {

using internal::Rigid;
using internal::Vec3;

class McpcModel final : public internal::ChainModel<McpcModel> {
 public:
  explicit McpcModel(const RobotGeometry& g) : ChainModel("mcpc", g) {
    AddBaseParameters();
    first_link_ = NumParameters();
    for (int i = 0; i < g.NumJoints(); ++i) {
      const std::string j = std::to_string(i + 1);
      const double s = std::sin(g.alpha[i]), c = std::cos(g.alpha[i]);
      AddParameter("o" + j, ParameterUnit::kRadian, g.theta_offset[i]);
      AddParameter("alpha" + j, ParameterUnit::kRadian, g.McpcRotationAlpha(i));
      AddParameter("beta" + j, ParameterUnit::kRadian, 0.0);
      AddParameter("x" + j, ParameterUnit::kMillimetre, g.a[i]);
      AddParameter("y" + j, ParameterUnit::kMillimetre, g.d[i] * s);
      AddParameter("z" + j, ParameterUnit::kMillimetre, g.d[i] * c);
    }
    tool_ = AddToolParameters("tool", g.tool_point);
    // The tool point first; per link alpha, beta, x, y, z, then the offset; the base last.
    std::vector<int> priority = Range(tool_, tool_ + 3);
    for (int i = 0; i < g.NumJoints(); ++i) {
      const int link = first_link_ + 6 * i;
      for (int k = 1; k < 6; ++k) priority.push_back(link + k);
      priority.push_back(link);
    }
    for (int k : Range(0, first_link_)) priority.push_back(k);
    SetPriority(priority);
  }

  template <typename T>
  Vec3<T> PositionT(const T* p, const double* q) const {
    Rigid<T> x = BaseTransform(p);
    const T* link = p + first_link_;
    for (int i = 0; i < NumJoints(); ++i, link += 6) {
      x = x * internal::RotZ(T(q[i]) + link[0]) * internal::RotX(link[1]) *
          internal::RotY(link[2]) * internal::Translation(link[3], link[4], link[5]);
    }
    return x.Apply(Vec3<T>(p[tool_], p[tool_ + 1], p[tool_ + 2]));
  }

 private:
  int first_link_ = 0;
  int tool_ = 0;
};

}  // namespace

std::unique_ptr<KinematicModel> NewMcpcModel(const RobotGeometry& nominal) {
  return std::make_unique<McpcModel>(nominal);
}

}  // namespace idcal
