// Grid search and NLopt tuning on known bowls.
#include <atomic>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "idcal/core/error.h"
#include "idcal/tuning/grid_search.h"
#include "idcal/tuning/nlopt_tuner.h"

namespace idcal {
namespace {

double Get(const ParamMap& p, const std::string& key) {
  const ParamValue& v = *p.Find(key);
  if (const long long* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}

// Minimum at rate = 0.05 (searched on a log scale), count = 30, kind = "b".
double Bowl(const ParamMap& p) {
  const double r = std::log(Get(p, "rate") / 0.05);
  const double c = (Get(p, "count") - 30.0) / 84.0;
  const double k = std::get<std::string>(*p.Find("kind")) == "b" ? 0.0 : 0.5;
  return r * r + c * c + k;
}

SearchSpace BowlSpace() {
  return SearchSpace({{"rate", SearchDimension::Kind::kContinuous, 0.001, 1.0, true, {}},
                      {"count", SearchDimension::Kind::kInteger, 0, 84, false, {}},
                      {"kind", SearchDimension::Kind::kChoice, 0, 0, false, {"a", "b", "c"}}});
}

TEST(GridSearch, FindsTheBestPointAndBreaksTiesByOrder) {
  ParamGrid grid;
  grid.Add("rate", {0.01, 0.05, 0.2}).Add("count", {0LL, 30LL, 60LL})
      .Add("kind", {std::string("a"), std::string("b")});
  const TuningSummary summary = GridSearch(grid, Bowl);
  ASSERT_TRUE(summary.HasBest());
  EXPECT_EQ(summary.evaluations.size(), 18u);
  EXPECT_DOUBLE_EQ(summary.best_score, 0.0);
  EXPECT_DOUBLE_EQ(Get(summary.best_params, "rate"), 0.05);
  // A constant objective: the first point wins.
  EXPECT_EQ(GridSearch(grid, [](const ParamMap&) { return 1.0; }).best_index, 0);
}

TEST(GridSearch, ParallelEqualsSerialAndFailuresAreRecorded) {
  ParamGrid grid;
  grid.Add("rate", {0.01, 0.02, 0.05, 0.1, 0.2}).Add("count", {0LL, 30LL})
      .Add("kind", {std::string("a"), std::string("b")});
  const auto flaky = [](const ParamMap& p) {
    if (Get(p, "rate") == 0.1) throw std::runtime_error("diverged");
    return Bowl(p);
  };
  GridSearchOptions serial, parallel;
  parallel.num_threads = 3;
  const TuningSummary a = GridSearch(grid, flaky, serial);
  const TuningSummary b = GridSearch(grid, flaky, parallel);
  ASSERT_EQ(a.evaluations.size(), b.evaluations.size());
  for (size_t i = 0; i < a.evaluations.size(); ++i) {
    EXPECT_EQ(a.evaluations[i].score, b.evaluations[i].score);
    EXPECT_EQ(a.evaluations[i].ok, b.evaluations[i].ok);
  }
  int failed = 0;
  for (const TuningEvaluation& e : a.evaluations) {
    if (!e.ok) {
      ++failed;
      EXPECT_EQ(e.error, "diverged");
    }
  }
  EXPECT_EQ(failed, 4);
  EXPECT_EQ(a.best_index, b.best_index);
  EXPECT_THROW(GridSearch(ParamGrid(), Bowl), InputError);
}

TEST(NloptTune, GlobalSearchThenLocalPolishApproachesTheMinimum) {
  NloptTunerOptions options;
  options.algorithm = "GN_DIRECT_L";
  options.max_evaluations = 150;
  const TuningSummary global = NloptTune(BowlSpace(), Bowl, options);
  ASSERT_TRUE(global.HasBest());
  EXPECT_LE(static_cast<int>(global.evaluations.size()), 150);
  EXPECT_LT(global.best_score, 0.05);
  EXPECT_EQ(std::get<std::string>(*global.best_params.Find("kind")), "b");

  options.local_algorithm = "LN_SBPLX";
  options.local_evaluations = 60;
  const TuningSummary polished = NloptTune(BowlSpace(), Bowl, options);
  EXPECT_LE(polished.best_score, global.best_score);
  EXPECT_LE(static_cast<int>(polished.evaluations.size()), 210);
  EXPECT_EQ(polished.evaluations.back().stage, "local");
  EXPECT_NE(polished.method.find("LN_SBPLX"), std::string::npos);
}

TEST(NloptTune, StochasticAlgorithmsAreSeeded) {
  for (const char* algorithm : {"GN_CRS2_LM", "GN_ISRES"}) {
    NloptTunerOptions options;
    options.algorithm = algorithm;
    options.max_evaluations = 60;
    options.seed = 7;
    const TuningSummary a = NloptTune(BowlSpace(), Bowl, options);
    const TuningSummary b = NloptTune(BowlSpace(), Bowl, options);
    ASSERT_EQ(a.evaluations.size(), b.evaluations.size()) << algorithm;
    for (size_t i = 0; i < a.evaluations.size(); ++i) {
      EXPECT_EQ(a.evaluations[i].score, b.evaluations[i].score) << algorithm << " " << i;
    }
    options.seed = 8;
    const TuningSummary c = NloptTune(BowlSpace(), Bowl, options);
    bool differs = c.evaluations.size() != a.evaluations.size();
    for (size_t i = 0; !differs && i < a.evaluations.size(); ++i) {
      differs = a.evaluations[i].score != c.evaluations[i].score;
    }
    EXPECT_TRUE(differs) << algorithm;
  }
}

TEST(NloptTune, ObjectiveExceptionsAreCaughtAndLogged) {
  std::atomic<int> calls{0};
  const auto sometimes = [&calls](const ParamMap& p) {
    if (++calls % 3 == 0) throw std::runtime_error("fit failed");
    return Bowl(p);
  };
  NloptTunerOptions options;
  options.algorithm = "LN_BOBYQA";
  options.max_evaluations = 40;
  const TuningSummary summary = NloptTune(BowlSpace(), sometimes, options);
  int failures = 0;
  for (const TuningEvaluation& e : summary.evaluations) failures += e.ok ? 0 : 1;
  EXPECT_GT(failures, 0);
  EXPECT_TRUE(summary.HasBest());
  EXPECT_TRUE(summary.evaluations[summary.best_index].ok);
}

TEST(NloptTune, BadOptionsAreInputErrors) {
  NloptTunerOptions options;
  std::string error;
  options.algorithm = "GN_MAGIC";
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THROW(NloptTune(BowlSpace(), Bowl, options), InputError);
  options.algorithm = "LD_LBFGS";  // needs gradients
  EXPECT_FALSE(options.IsValid(&error));
  options.algorithm = "GN_DIRECT_L";
  options.local_algorithm = "GN_ISRES";
  EXPECT_FALSE(options.IsValid(&error));
  options.local_algorithm = "";
  options.max_evaluations = 0;
  EXPECT_FALSE(options.IsValid(&error));
}

}  // namespace
}  // namespace idcal
