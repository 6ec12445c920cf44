#include "idcal/diffusion/skew_rule.h"

#include <gtest/gtest.h>

#include "idcal/core/error.h"
#include "idcal/core/random.h"

namespace idcal {
namespace {

TEST(MtdSkew, CountsSamplesBelowAndAboveTheMean) {
  Eigen::VectorXd v(5);
  v << 1, 2, 3, 10, 20;  // mean 7.2: three below, two above
  const SkewPair skew = NewMtdSkew()->Skew(v);
  EXPECT_DOUBLE_EQ(skew.lower, 0.6);
  EXPECT_DOUBLE_EQ(skew.upper, 0.4);
  Eigen::VectorXd with_mean(3);
  with_mean << 1, 2, 3;  // the mean itself counts on neither side
  EXPECT_DOUBLE_EQ(NewMtdSkew()->Skew(with_mean).lower, 0.5);
}

TEST(MtdSkew, SplitSumsToOne) {
  Rng rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd v(17);
    for (int i = 0; i < v.size(); ++i) v(i) = rng.Normal() + (trial % 3) * rng.Uniform();
    const SkewPair skew = NewMtdSkew()->Skew(v);
    EXPECT_NEAR(skew.lower + skew.upper, 1.0, 1e-15);
    EXPECT_GE(skew.lower, 0.0);
    EXPECT_GE(skew.upper, 0.0);
  }
}

TEST(MtdSkew, ConstantColumnSplitsEvenly) {
  const SkewPair skew = NewMtdSkew()->Skew(Eigen::VectorXd::Constant(4, 2.5));
  EXPECT_DOUBLE_EQ(skew.lower, 0.5);
  EXPECT_DOUBLE_EQ(skew.upper, 0.5);
}

TEST(SkewRules, SymmetricAndNone) {
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(6, 0, 1);
  EXPECT_DOUBLE_EQ(NewSymmetricSkew()->Skew(v).lower, 1.0);
  EXPECT_DOUBLE_EQ(NewSymmetricSkew()->Skew(v).upper, 1.0);
  EXPECT_DOUBLE_EQ(NewNoSkew()->Skew(v).lower, 0.0);
  EXPECT_DOUBLE_EQ(NewNoSkew()->Skew(v).upper, 0.0);
}

TEST(SkewRules, FactoryByName) {
  for (const std::string& name : SkewRuleNames()) EXPECT_EQ(CreateSkewRule(name)->Name(), name);
  EXPECT_THROW(CreateSkewRule("left"), InputError);
}

}  // namespace
}  // namespace idcal
