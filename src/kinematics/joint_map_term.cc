// The error term "joint_map": per selected joint, the whole spectrum up to max_order,
//   dq_i = sum_{h=1..H} (a_ih cos(h q_i) + b_ih sin(h q_i)),
// parameters m<j>_c<h>, m<j>_s<h> [rad] in that order, nominally 0. cos(h q) and sin(h q) come
// from the angle-addition recurrence (two products per order instead of two trigonometric calls).
#include <cmath>
#include <memory>
#include <string>

#include "error_term_support.h"
#include "idcal/core/error.h"

namespace idcal {
namespace internal {
namespace {

class JointMapTerm final : public TermBase {
 public:
  JointMapTerm(const ErrorTermSpec& spec, int n) : TermBase(spec, n) {
    joints_ = CheckedJoints(spec, n_, Range(1, n_));
    if (spec.max_order < 1 || spec.max_order > 64) {
      throw InputError("calibration.terms: joint_map max_order " + std::to_string(spec.max_order) +
                       " is not in [1, 64]");
    }
    for (int j : joints_) {
      const std::string tag = "m" + std::to_string(j) + "_";
      for (int h = 1; h <= spec.max_order; ++h) {
        Add(tag + "c" + std::to_string(h), ParameterUnit::kRadian);
        Add(tag + "s" + std::to_string(h), ParameterUnit::kRadian);
      }
    }
  }

  void Offsets(const double* theta, const double* q, double* dq, double* jacobian) const override {
    ZeroJacobian(jacobian);
    const int orders = spec_.max_order, m = NumParameters();
    int p = 0;
    for (int j : joints_) {
      const int i = j - 1;
      const double c1 = std::cos(q[i]), s1 = std::sin(q[i]);
      double c = c1, s = s1;  // cos(h q), sin(h q) at h = 1
      double sum = 0.0;
      for (int h = 1; h <= orders; ++h, p += 2) {
        sum += theta[p] * c + theta[p + 1] * s;
        if (jacobian != nullptr) {
          jacobian[i * m + p] = c;
          jacobian[i * m + p + 1] = s;
        }
        const double next_c = c * c1 - s * s1;
        s = s * c1 + c * s1;
        c = next_c;
      }
      dq[i] += sum;
    }
  }

  std::unique_ptr<JointErrorTerm> Clone() const override {
    return std::make_unique<JointMapTerm>(*this);
  }
};

}  // namespace

std::unique_ptr<JointErrorTerm> NewJointMapTerm(const ErrorTermSpec& spec, int num_joints) {
  return std::make_unique<JointMapTerm>(spec, num_joints);
}

}  // namespace internal
}  // namespace idcal
