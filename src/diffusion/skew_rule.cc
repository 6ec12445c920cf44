#include "idcal/diffusion/skew_rule.h"

#include "idcal/core/error.h"

namespace idcal {
namespace {

class MtdSkew final : public SkewRule {
 public:
  std::string Name() const override { return "mtd"; }
  SkewPair Skew(const Eigen::VectorXd& column) const override {
    const double mean = column.mean();
    const double below = static_cast<double>((column.array() < mean).count());
    const double above = static_cast<double>((column.array() > mean).count());
    if (below + above == 0) return {0.5, 0.5};
    return {below / (below + above), above / (below + above)};
  }
};

class ConstantSkew final : public SkewRule {
 public:
  ConstantSkew(std::string name, double value) : name_(std::move(name)), value_(value) {}
  std::string Name() const override { return name_; }
  SkewPair Skew(const Eigen::VectorXd& /*column*/) const override { return {value_, value_}; }

 private:
  std::string name_;
  double value_;
};

}  // namespace

std::unique_ptr<SkewRule> NewMtdSkew() { return std::make_unique<MtdSkew>(); }
std::unique_ptr<SkewRule> NewSymmetricSkew() {
  return std::make_unique<ConstantSkew>("symmetric", 1.0);
}
std::unique_ptr<SkewRule> NewNoSkew() { return std::make_unique<ConstantSkew>("none", 0.0); }

std::vector<std::string> SkewRuleNames() { return {"mtd", "symmetric", "none"}; }

std::unique_ptr<SkewRule> CreateSkewRule(const std::string& name) {
  if (name == "mtd") return NewMtdSkew();
  if (name == "symmetric") return NewSymmetricSkew();
  if (name == "none") return NewNoSkew();
  throw InputError("unknown skew rule '" + name + "' (valid: mtd, symmetric, none)");
}

}  // namespace idcal
