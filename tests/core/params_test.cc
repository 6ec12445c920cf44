#include "idcal/core/params.h"

#include <gtest/gtest.h>

#include "idcal/core/error.h"

namespace idcal {
namespace {

TEST(ParamReader, ReturnsDefaultsAndRecordsSpecs) {
  const ParamMap empty;
  ParamReader reader("learner 'demo'", empty);
  EXPECT_DOUBLE_EQ(reader.Double("rate", 0.1, 0.0, 1.0, "step"), 0.1);
  EXPECT_EQ(reader.Int("depth", 3, 1, 10, "depth"), 3);
  EXPECT_TRUE(reader.Bool("flag", true, "flag"));
  EXPECT_EQ(reader.Choice("kind", "a", {"a", "b"}, "kind"), "a");
  reader.Finish();
  ASSERT_EQ(reader.specs().size(), 4u);
  EXPECT_EQ(reader.specs()[0].name, "rate");
  EXPECT_EQ(reader.specs()[0].default_value, "0.1");
  EXPECT_EQ(reader.specs()[1].kind, ParamSpec::Kind::kInt);
  EXPECT_EQ(reader.specs()[3].choices.size(), 2u);
}

TEST(ParamReader, ConvertsCompatibleNumbers) {
  const ParamMap params = {{"rate", 1LL}, {"depth", 4.0}};
  ParamReader reader("demo", params);
  EXPECT_DOUBLE_EQ(reader.Double("rate", 0.1, 0.0, 1.0, ""), 1.0);
  EXPECT_EQ(reader.Int("depth", 3, 1, 10, ""), 4);
  reader.Finish();
}

TEST(ParamReader, RejectsBadValuesWithTheirName) {
  const auto expect_error = [](const ParamMap& params, const std::string& fragment) {
    ParamReader reader("learner 'demo'", params);
    try {
      reader.Double("rate", 0.1, 0.0, 1.0, "");
      reader.Int("depth", 3, 1, 10, "");
      reader.Bool("flag", true, "");
      reader.Choice("kind", "a", {"a", "b"}, "");
      reader.Finish();
      FAIL() << "expected an error containing " << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("learner 'demo'"), std::string::npos) << e.what();
    }
  };
  expect_error({{"rate", 2.0}}, "'rate' = 2: must be in [0, 1]");
  expect_error({{"rate", std::string("fast")}}, "must be a number");
  expect_error({{"depth", 2.5}}, "must be an integer");
  expect_error({{"depth", 11LL}}, "must be in [1, 10]");
  expect_error({{"flag", 1LL}}, "must be true or false");
  expect_error({{"kind", std::string("c")}}, "must be one of a, b");
  expect_error({{"sped", 1.0}}, "unknown parameter(s) sped (valid: rate, depth, flag, kind)");
}

TEST(ParamValue, PrintsShortestRoundTrip) {
  EXPECT_EQ(ParamValueToString(0.1), "0.1");
  EXPECT_EQ(ParamValueToString(1e-6), "1e-06");
  EXPECT_EQ(ParamValueToString(3LL), "3");
  EXPECT_EQ(ParamValueToString(true), "true");
  EXPECT_EQ(ParamValueToString(std::string("rbf")), "rbf");
  EXPECT_EQ(std::strtod(ParamValueToString(1.0 / 3.0).c_str(), nullptr), 1.0 / 3.0);
}

}  // namespace
}  // namespace idcal
