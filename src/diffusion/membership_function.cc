#include "idcal/diffusion/membership_function.h"

#include <cmath>
#include <stdexcept>

#include "idcal/core/error.h"

namespace idcal {
namespace {

void CheckShiftArguments(const std::string& name, double mu, double sigma) {
  if (!(mu > 0.0 && mu < 1.0)) {
    throw std::invalid_argument(name + " membership: mu = " + std::to_string(mu) +
                                " must be in (0, 1)");
  }
  if (!(sigma >= 0.0) || !std::isfinite(sigma)) {
    throw std::invalid_argument(name + " membership: diffusion coefficient must be finite and >= 0");
  }
}

// Half-width of the triangular and trapezoidal supports: the variance-matched sqrt(6 sigma).
double SupportHalfWidth(double sigma) { return std::sqrt(6.0 * sigma); }

class NormalMembership final : public MembershipFunction {
 public:
  explicit NormalMembership(bool printed_eq7) : factor_(printed_eq7 ? 1.0 : 2.0) {}
  std::string Name() const override { return "normal"; }
  double Value(double distance, double sigma) const override {
    if (sigma <= 0.0) return distance == 0.0 ? 1.0 : 0.0;
    return std::exp(-distance * distance / (factor_ * sigma));
  }
  double Shift(double mu, double sigma) const override {
    CheckShiftArguments(Name(), mu, sigma);
    return std::sqrt(-factor_ * sigma * std::log(mu));
  }

 private:
  double factor_;  // 2 from Eq. 3; 1 in the paper's printed Eq. 7
};

class TrapezoidalMembership final : public MembershipFunction {
 public:
  // plateau_fraction = 0 is the triangle.
  TrapezoidalMembership(std::string name, double plateau_fraction)
      : name_(std::move(name)), plateau_fraction_(plateau_fraction) {}
  std::string Name() const override { return name_; }
  double Value(double distance, double sigma) const override {
    const double h = SupportHalfWidth(sigma);
    const double a = plateau_fraction_ * h;
    const double d = std::abs(distance);
    if (d <= a) return 1.0;
    if (d >= h) return 0.0;
    return (h - d) / (h - a);
  }
  double Shift(double mu, double sigma) const override {
    CheckShiftArguments(Name(), mu, sigma);
    const double h = SupportHalfWidth(sigma);
    return h - mu * (h - plateau_fraction_ * h);
  }

 private:
  std::string name_;
  double plateau_fraction_;
};

}  // namespace

std::unique_ptr<MembershipFunction> NewNormalMembership(bool printed_eq7) {
  return std::make_unique<NormalMembership>(printed_eq7);
}

std::unique_ptr<MembershipFunction> NewTriangularMembership() {
  return std::make_unique<TrapezoidalMembership>("triangular", 0.0);
}

std::unique_ptr<MembershipFunction> NewTrapezoidalMembership(double plateau_fraction) {
  if (!(plateau_fraction >= 0.0 && plateau_fraction < 1.0)) {
    throw InputError("trapezoidal membership: plateau_fraction = " +
                     std::to_string(plateau_fraction) + " must be in [0, 1)");
  }
  return std::make_unique<TrapezoidalMembership>("trapezoidal", plateau_fraction);
}

std::vector<std::string> MembershipFunctionNames() {
  return {"normal", "triangular", "trapezoidal"};
}

std::unique_ptr<MembershipFunction> CreateMembershipFunction(const std::string& name,
                                                             bool printed_eq7,
                                                             double plateau_fraction) {
  if (name == "normal") return NewNormalMembership(printed_eq7);
  if (name == "triangular") return NewTriangularMembership();
  if (name == "trapezoidal") return NewTrapezoidalMembership(plateau_fraction);
  throw InputError("unknown membership function '" + name +
                   "' (valid: normal, triangular, trapezoidal)");
}

}  // namespace idcal
