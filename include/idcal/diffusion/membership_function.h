// Membership functions of information diffusion (ID-DE): how strongly a point at distance d from a
// real sample still belongs to it, given the feature's diffusion coefficient sigma (a variance,
// Eq. 4). Each function defines Shift(mu): the distance at which the membership equals mu, which
// is where ID-DE places the virtual samples.
//
//   normal       mu(d) = exp(-d^2 / (2 sigma))                 Shift = sqrt(-2 sigma ln mu)  (Eq. 3)
//                (option printed_eq7: Shift = sqrt(-sigma ln mu), the paper's printed Eq. 7)
//   triangular   mu(d) = max(0, 1 - |d| / h),  h = sqrt(6 sigma) Shift = h (1 - mu)
//   trapezoidal  mu(d) = 1 for |d| <= a, (h - |d|) / (h - a) for a < |d| < h, 0 beyond,
//                h = sqrt(6 sigma), a = plateau_fraction * h   Shift = h - mu (h - a)
// h = sqrt(6 sigma) gives the triangle the variance of the normal kernel (a symmetric triangular
// density of half-width h has variance h^2 / 6), so the three kinds diffuse over comparable ranges.
#ifndef IDCAL_DIFFUSION_MEMBERSHIP_FUNCTION_H_
#define IDCAL_DIFFUSION_MEMBERSHIP_FUNCTION_H_

#include <memory>
#include <string>
#include <vector>

namespace idcal {

class MembershipFunction {
 public:
  virtual ~MembershipFunction() = default;
  virtual std::string Name() const = 0;
  // Membership in [0, 1] of a point at `distance` (any sign) for diffusion coefficient sigma >= 0.
  // With sigma = 0 the membership is 1 at distance 0 and 0 elsewhere.
  virtual double Value(double distance, double sigma) const = 0;
  // Non-negative distance with Value(Shift(mu, sigma), sigma) = mu, for mu in (0, 1). Zero when
  // sigma = 0. Throws std::invalid_argument for mu outside (0, 1) or sigma < 0 / non-finite.
  virtual double Shift(double mu, double sigma) const = 0;
};

std::unique_ptr<MembershipFunction> NewNormalMembership(bool printed_eq7 = false);
std::unique_ptr<MembershipFunction> NewTriangularMembership();
std::unique_ptr<MembershipFunction> NewTrapezoidalMembership(double plateau_fraction = 0.5);

// "normal", "triangular", "trapezoidal".
std::vector<std::string> MembershipFunctionNames();
// Throws InputError on an unknown name (listing the valid ones) or a plateau_fraction outside [0, 1).
std::unique_ptr<MembershipFunction> CreateMembershipFunction(const std::string& name,
                                                             bool printed_eq7 = false,
                                                             double plateau_fraction = 0.5);

}  // namespace idcal

#endif  // IDCAL_DIFFUSION_MEMBERSHIP_FUNCTION_H_
