// The error term "harmonics": sin/cos of h q per joint, for the given orders h.
#include <cmath>
#include <memory>
#include <string>

#include "error_term_support.h"
#include "idcal/core/error.h"

namespace idcal {
namespace internal {
namespace {

class HarmonicsTerm final : public TermBase {
 public:
  HarmonicsTerm(const ErrorTermSpec& spec, int n) : TermBase(spec, n) {
    joints_ = CheckedJoints(spec, n_, Range(2, n_));
    if (spec.orders.empty()) throw InputError("calibration.terms: harmonics needs orders");
    for (int h : spec.orders) {
      if (h < 1 || h > 64) {
        throw InputError("calibration.terms: harmonics order " + std::to_string(h) +
                         " is not in [1, 64]");
      }
    }
    for (int j : joints_) {
      for (int h : spec.orders) {
        const std::string tag = "h" + std::to_string(j) + "_";
        Add(tag + "s" + std::to_string(h), ParameterUnit::kRadian);
        Add(tag + "c" + std::to_string(h), ParameterUnit::kRadian);
      }
    }
  }

  void Offsets(const double* theta, const double* q, double* dq, double* jacobian) const override {
    ZeroJacobian(jacobian);
    int p = 0;
    for (int j : joints_) {
      const int i = j - 1;
      for (int h : spec_.orders) {
        const double s = std::sin(h * q[i]), c = std::cos(h * q[i]);
        dq[i] += theta[p] * s + theta[p + 1] * c;
        if (jacobian != nullptr) {
          jacobian[i * NumParameters() + p] = s;
          jacobian[i * NumParameters() + p + 1] = c;
        }
        p += 2;
      }
    }
  }

  std::unique_ptr<JointErrorTerm> Clone() const override {
    return std::make_unique<HarmonicsTerm>(*this);
  }
};

}  // namespace

std::unique_ptr<JointErrorTerm> NewHarmonicsTerm(const ErrorTermSpec& spec, int num_joints) {
  return std::make_unique<HarmonicsTerm>(spec, num_joints);
}

}  // namespace internal
}  // namespace idcal
