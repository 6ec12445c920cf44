#include "idcal/tuning/search_space.h"

#include <cmath>

#include <gtest/gtest.h>

#include "idcal/core/error.h"

namespace idcal {
namespace {

TEST(SearchSpace, DecodesEveryKind) {
  SearchSpace space({{"rate", SearchDimension::Kind::kContinuous, 0.01, 1.0, true, {}},
                     {"frac", SearchDimension::Kind::kContinuous, 0.0, 2.0, false, {}},
                     {"count", SearchDimension::Kind::kInteger, 0, 84, false, {}},
                     {"kind", SearchDimension::Kind::kChoice, 0, 0, false, {"a", "b", "c"}}});
  space.Validate();
  const ParamMap low = space.Decode({0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(std::get<double>(*low.Find("rate")), 0.01);
  EXPECT_EQ(std::get<long long>(*low.Find("count")), 0);
  EXPECT_EQ(std::get<std::string>(*low.Find("kind")), "a");
  const ParamMap mid = space.Decode({0.5, 0.25, 0.5, 0.5});
  EXPECT_NEAR(std::get<double>(*mid.Find("rate")), 0.1, 1e-12);  // geometric middle
  EXPECT_DOUBLE_EQ(std::get<double>(*mid.Find("frac")), 0.5);
  EXPECT_EQ(std::get<long long>(*mid.Find("count")), 42);
  EXPECT_EQ(std::get<std::string>(*mid.Find("kind")), "b");
  const ParamMap high = space.Decode({1, 1, 1, 1});
  EXPECT_DOUBLE_EQ(std::get<double>(*high.Find("rate")), 1.0);
  EXPECT_EQ(std::get<long long>(*high.Find("count")), 84);
  EXPECT_EQ(std::get<std::string>(*high.Find("kind")), "c");
  EXPECT_THROW(space.Decode({0.5}), std::invalid_argument);
}

// Choices take the type of their text (issue 33: a choice over diffusion.samples was refused as
// "expected an integer, got '0'").
TEST(SearchSpace, ChoicesAreTypedLikeTheirYamlScalars) {
  SearchSpace space({{"samples", SearchDimension::Kind::kChoice, 0, 0, false, {"0", "-1"}},
                     {"rate", SearchDimension::Kind::kChoice, 0, 0, false, {"0.5", "1e-2"}},
                     {"flag", SearchDimension::Kind::kChoice, 0, 0, false, {"true", "false"}},
                     {"loss", SearchDimension::Kind::kChoice, 0, 0, false, {"huber:2", "none"}}});
  space.Validate();
  const ParamMap low = space.Decode({0, 0, 0, 0});
  EXPECT_EQ(std::get<long long>(*low.Find("samples")), 0);
  EXPECT_DOUBLE_EQ(std::get<double>(*low.Find("rate")), 0.5);
  EXPECT_EQ(std::get<bool>(*low.Find("flag")), true);
  EXPECT_EQ(std::get<std::string>(*low.Find("loss")), "huber:2");
  const ParamMap high = space.Decode({1, 1, 1, 1});
  EXPECT_EQ(std::get<long long>(*high.Find("samples")), -1);
  EXPECT_DOUBLE_EQ(std::get<double>(*high.Find("rate")), 0.01);
  EXPECT_EQ(std::get<bool>(*high.Find("flag")), false);
  EXPECT_EQ(std::get<std::string>(*high.Find("loss")), "none");
}

TEST(SearchSpace, ValidationNamesTheDimension) {
  const auto expect_error = [](std::vector<SearchDimension> dims, const std::string& fragment) {
    try {
      SearchSpace(std::move(dims)).Validate();
      FAIL() << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error({}, "no dimension");
  expect_error({{"x", SearchDimension::Kind::kContinuous, 1, 0, false, {}}}, "'x'");
  expect_error({{"x", SearchDimension::Kind::kContinuous, 0, 1, true, {}}}, "log scale");
  expect_error({{"k", SearchDimension::Kind::kChoice, 0, 0, false, {}}}, "needs `choices`");
  expect_error({{"x", SearchDimension::Kind::kContinuous, 0, 1, false, {}},
                {"x", SearchDimension::Kind::kContinuous, 0, 1, false, {}}},
               "twice");
}

TEST(ParamGrid, EnumeratesTheProductLastAxisFastest) {
  ParamGrid grid;
  grid.Add("a", {1LL, 2LL}).Add("b", {std::string("x"), std::string("y"), std::string("z")});
  EXPECT_EQ(grid.NumPoints(), 6);
  const std::vector<ParamMap> points = grid.Points();
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(std::get<long long>(*points[0].Find("a")), 1);
  EXPECT_EQ(std::get<std::string>(*points[1].Find("b")), "y");
  EXPECT_EQ(std::get<long long>(*points[3].Find("a")), 2);
  EXPECT_EQ(std::get<std::string>(*points[3].Find("b")), "x");
  EXPECT_THROW(grid.Add("a", {3LL}), InputError);
  EXPECT_THROW(grid.Add("c", {}), InputError);
  EXPECT_EQ(ParamGrid().NumPoints(), 0);
}

}  // namespace
}  // namespace idcal
