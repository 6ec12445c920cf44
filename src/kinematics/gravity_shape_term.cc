// The error term "gravity_shape": cos/sin of the sums of the selected joints, per joint.
#include <cmath>
#include <memory>
#include <string>

#include "error_term_support.h"
#include "idcal/core/error.h"

namespace idcal {
namespace internal {
namespace {

class GravityShapeTerm final : public TermBase {
 public:
  GravityShapeTerm(const ErrorTermSpec& spec, int n) : TermBase(spec, n) {
    joints_ = CheckedJoints(spec, n_, Range(2, std::min(4, n_)));
    for (size_t a = 0; a < joints_.size(); ++a) {
      for (size_t b = a; b < joints_.size(); ++b) {
        const std::string tag = "gs" + std::to_string(joints_[a]) + "_";
        Add(tag + "c" + std::to_string(joints_[b]), ParameterUnit::kRadian);
        Add(tag + "s" + std::to_string(joints_[b]), ParameterUnit::kRadian);
      }
    }
  }

  void Offsets(const double* theta, const double* q, double* dq, double* jacobian) const override {
    ZeroJacobian(jacobian);
    const size_t count = joints_.size();
    std::vector<double> cs(count), sn(count);
    double sum = 0.0;
    for (size_t k = 0; k < count; ++k) {
      sum += q[joints_[k] - 1];
      cs[k] = std::cos(sum);
      sn[k] = std::sin(sum);
    }
    int p = 0;
    for (size_t a = 0; a < count; ++a) {
      const int i = joints_[a] - 1;
      for (size_t b = a; b < count; ++b, p += 2) {
        dq[i] += theta[p] * cs[b] + theta[p + 1] * sn[b];
        if (jacobian != nullptr) {
          jacobian[i * NumParameters() + p] = cs[b];
          jacobian[i * NumParameters() + p + 1] = sn[b];
        }
      }
    }
  }

  std::unique_ptr<JointErrorTerm> Clone() const override {
    return std::make_unique<GravityShapeTerm>(*this);
  }
};

}  // namespace

std::unique_ptr<JointErrorTerm> NewGravityShapeTerm(const ErrorTermSpec& spec, int num_joints) {
  return std::make_unique<GravityShapeTerm>(spec, num_joints);
}

}  // namespace internal
}  // namespace idcal
