#include "idcal/kinematics/dh_model.h"

#include "chain_model.h"

namespace idcal {
namespace {

using internal::Rigid;
using internal::Vec3;

class DhModel final : public internal::ChainModel<DhModel> {
 public:
  explicit DhModel(const RobotGeometry& g) : ChainModel("dh", g) {
    AddBaseParameters();
    first_link_ = NumParameters();
    for (int i = 0; i < g.NumJoints(); ++i) {
      const std::string j = std::to_string(i + 1);
      AddParameter("theta" + j, ParameterUnit::kRadian, g.theta_offset[i]);
      AddParameter("d" + j, ParameterUnit::kMillimetre, g.d[i]);
      AddParameter("a" + j, ParameterUnit::kMillimetre, g.a[i]);
      AddParameter("alpha" + j, ParameterUnit::kRadian, g.alpha[i]);
    }
    tool_ = AddToolParameters("tool", g.tool_point);
    // The tool point first (the target's mount is what is least known), then the links; the
    // base correction last (it duplicates theta1 and d1).
    std::vector<int> priority = Range(tool_, tool_ + 3);
    for (int k : Range(first_link_, tool_)) priority.push_back(k);
    for (int k : Range(0, first_link_)) priority.push_back(k);
    SetPriority(priority);
  }

  template <typename T>
  Vec3<T> PositionT(const T* p, const double* q) const {
    Rigid<T> x = BaseTransform(p);
    const T* link = p + first_link_;
    for (int i = 0; i < NumJoints(); ++i, link += 4) {
      x = x * internal::RotZ(T(q[i]) + link[0]) * internal::Translation(link[2], T(0), link[1]) *
          internal::RotX(link[3]);
    }
    return x.Apply(Vec3<T>(p[tool_], p[tool_ + 1], p[tool_ + 2]));
  }

 private:
  int first_link_ = 0;
  int tool_ = 0;
};

}  // namespace

std::unique_ptr<KinematicModel> NewDhModel(const RobotGeometry& nominal) {
  return std::make_unique<DhModel>(nominal);
}

}  // namespace idcal
