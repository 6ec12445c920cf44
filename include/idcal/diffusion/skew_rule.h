// Skew rules of ID-DE: how a feature's shift is split between the lower and the upper virtual
// sample (Eq. 8):  lower = v - skew_lower * shift,  upper = v + skew_upper * shift.
//
//   mtd        Mega-Trend-Diffusion skewness: N_L, N_U = number of samples strictly below / above
//              the mean;  skew_lower = N_L / (N_L + N_U),  skew_upper = N_U / (N_L + N_U)  (sum 1).
//              A constant column (N_L + N_U = 0) gets 1/2, 1/2.
//   symmetric  skew_lower = skew_upper = 1: the full shift on both sides.
//   none       skew_lower = skew_upper = 0: the virtual samples are weighted copies of the real
//              ones; an ablation that separates the effect of moving samples from that of
//              duplicating them.
#ifndef IDCAL_DIFFUSION_SKEW_RULE_H_
#define IDCAL_DIFFUSION_SKEW_RULE_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace idcal {

struct SkewPair {
  double lower = 0.5;
  double upper = 0.5;
};

class SkewRule {
 public:
  virtual ~SkewRule() = default;
  virtual std::string Name() const = 0;
  // Skew of one feature column (the m training values).
  virtual SkewPair Skew(const Eigen::VectorXd& column) const = 0;
};

std::unique_ptr<SkewRule> NewMtdSkew();
std::unique_ptr<SkewRule> NewSymmetricSkew();
std::unique_ptr<SkewRule> NewNoSkew();

// "mtd", "symmetric", "none".
std::vector<std::string> SkewRuleNames();
// Throws InputError on an unknown name, listing the valid ones.
std::unique_ptr<SkewRule> CreateSkewRule(const std::string& name);

}  // namespace idcal

#endif  // IDCAL_DIFFUSION_SKEW_RULE_H_
