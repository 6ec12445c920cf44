// Conformance of every membership function: Shift inverts Value, shapes, degenerate inputs.
#include "idcal/diffusion/membership_function.h"

#include <cmath>

#include <gtest/gtest.h>

#include "idcal/core/error.h"

namespace idcal {
namespace {

class EveryMembership : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMembership, ShiftInvertsTheMembership) {
  const auto f = CreateMembershipFunction(GetParam());
  EXPECT_EQ(f->Name(), GetParam());
  for (double sigma : {1e-6, 0.0029, 0.25, 4.0}) {
    for (double mu : {0.01, 0.5, 0.9, 0.97, 0.99, 0.999}) {
      const double d = f->Shift(mu, sigma);
      EXPECT_GE(d, 0.0);
      EXPECT_NEAR(f->Value(d, sigma), mu, 1e-12) << "sigma " << sigma << " mu " << mu;
      EXPECT_NEAR(f->Value(-d, sigma), mu, 1e-12);
    }
  }
}

TEST_P(EveryMembership, IsOneAtTheSampleAndDecreasesAway) {
  const auto f = CreateMembershipFunction(GetParam());
  EXPECT_DOUBLE_EQ(f->Value(0.0, 0.3), 1.0);
  double previous = 1.0;
  for (double d = 0.01; d < 3.0; d += 0.01) {
    const double v = f->Value(d, 0.3);
    EXPECT_LE(v, previous + 1e-15);
    EXPECT_GE(v, 0.0);
    previous = v;
  }
  // Higher membership = closer to the sample.
  EXPECT_LT(f->Shift(0.99, 0.3), f->Shift(0.9, 0.3));
}

TEST_P(EveryMembership, DegenerateInputs) {
  const auto f = CreateMembershipFunction(GetParam());
  EXPECT_EQ(f->Shift(0.99, 0.0), 0.0);  // constant feature: no shift, never NaN
  EXPECT_EQ(f->Value(0.0, 0.0), 1.0);
  for (double mu : {0.0, 1.0, -0.5, 1.5, std::nan("")}) {
    EXPECT_THROW(f->Shift(mu, 0.1), std::invalid_argument) << mu;
  }
  EXPECT_THROW(f->Shift(0.9, -1.0), std::invalid_argument);
  EXPECT_THROW(f->Shift(0.9, INFINITY), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(All, EveryMembership, ::testing::ValuesIn(MembershipFunctionNames()));

TEST(NormalMembership, FollowsEq3AndThePrintedEq7) {
  const double sigma = 0.0028916781120678844, mu = 0.99;
  EXPECT_DOUBLE_EQ(NewNormalMembership()->Shift(mu, sigma), std::sqrt(-2.0 * sigma * std::log(mu)));
  EXPECT_DOUBLE_EQ(NewNormalMembership(true)->Shift(mu, sigma), std::sqrt(-sigma * std::log(mu)));
  EXPECT_DOUBLE_EQ(NewNormalMembership()->Value(0.2, 0.5), std::exp(-0.04 / 1.0));
}

TEST(TrapezoidalMembership, HasAPlateauAndMatchesTheTriangleAtZero) {
  const auto trapezoid = NewTrapezoidalMembership(0.5);
  const double h = std::sqrt(6.0 * 0.2);
  EXPECT_DOUBLE_EQ(trapezoid->Value(0.49 * h, 0.2), 1.0);
  EXPECT_DOUBLE_EQ(trapezoid->Value(h, 0.2), 0.0);
  EXPECT_NEAR(trapezoid->Value(0.75 * h, 0.2), 0.5, 1e-12);
  const auto flat = NewTrapezoidalMembership(0.0);
  const auto triangle = NewTriangularMembership();
  EXPECT_DOUBLE_EQ(flat->Shift(0.8, 0.2), triangle->Shift(0.8, 0.2));
  EXPECT_DOUBLE_EQ(triangle->Shift(0.8, 0.2), 0.2 * h);
  EXPECT_THROW(NewTrapezoidalMembership(1.0), InputError);
}

TEST(MembershipFactory, UnknownNameIsAnInputError) {
  try {
    CreateMembershipFunction("gaussian");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trapezoidal"), std::string::npos);
  }
}

}  // namespace
}  // namespace idcal
