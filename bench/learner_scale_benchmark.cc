// How the residual learners scale with the number of training rows.
//
// Each case builds the learner a pipeline trains (LearnerStage::MakeLearner: one copy of the factory's
// default learner per residual axis), fits it on n rows of a synthetic residual function and
// predicts 2,000 held-out rows. The reported time is wall-clock (fit + predict); the counters
// give the two parts in seconds and the held-out RMSE in mm:
//   rmse_mm       against the noisy held-out targets (the noise floor is kNoiseMm)
//   rmse_true_mm  against the noise-free function
//
// Synthetic data, per axis k = 0, 1, 2 (q uniform in [-pi, pi)^6, seeded):
//   e_k(q) = A sum_t c_t sin(f_t . q + 0.7 t + 1.3 k) + N(0, kNoiseMm^2)
// with the six frequency vectors f_t below, all distinct, so the terms are orthogonal over the
// cube and the noise-free RMS of each axis is A sqrt(sum c_t^2 / 2) = kRmsMm.
//
// The learners fit their axes concurrently (PerAxisRegressor, all cores), so the wall-clock time
// is the one to read (fit_s and predict_s are wall-clock too); cpu_s is the process CPU time of
// fit + predict summed over all threads, the figure to compare on a machine shared with other
// work.
//
// BM_GprLmlEvaluation times one log-marginal-likelihood + gradient evaluation of the exact GP,
// the step whose O(n^3) cost dominates an exact GPR fit; with a fit's time at small n it gives
// the number of evaluations a fit takes, for extrapolating to sizes too slow to run.
#include <chrono>
#include <cmath>
#include <ctime>
#include <iterator>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "idcal/core/random.h"
#include "idcal/pipeline/fitted_pipeline.h"
#include "idcal/regression/gpr_regressor.h"
#include "idcal/regression/per_axis_regressor.h"
#include "idcal/regression/standardized_regressor.h"

namespace idcal {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRmsMm = 0.3;
constexpr double kNoiseMm = 0.03;
constexpr int kJoints = 6;
constexpr int kTestRows = 2000;
constexpr uint64_t kTestSeed = 999;

// One term c sin(f . q + phase) of the residual function.
struct Term {
  double f[kJoints];
  double c;
};
constexpr Term kTerms[] = {
    {{1, 0, 0, 0, 0, 0}, 1.0}, {{0, 1, 1, 0, 0, 0}, 0.8}, {{0, 0, 1, 0, 0, 0}, 0.6},
    {{0, 0, 0, 1, -1, 0}, 0.5}, {{0, 2, 0, 0, 0, 0}, 0.4}, {{0, 0, 0, 0, 1, 1}, 0.3},
};

struct Sample {
  Eigen::MatrixXd q;       // n x 6 joint angles [rad]
  Eigen::MatrixXd truth;   // n x 3 noise-free residuals [mm]
  Eigen::MatrixXd target;  // truth + noise
};

Sample MakeSample(int n, uint64_t seed) {
  double sum_c2 = 0;
  for (const Term& term : kTerms) sum_c2 += term.c * term.c;
  const double amplitude = kRmsMm / std::sqrt(sum_c2 / 2);
  Rng rng(seed);
  Sample s;
  s.q.resize(n, kJoints);
  s.truth.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < kJoints; ++j) s.q(i, j) = rng.Uniform(-kPi, kPi);
  }
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      double e = 0;
      for (int t = 0; t < static_cast<int>(std::size(kTerms)); ++t) {
        double phase = 0.7 * t + 1.3 * k;
        for (int j = 0; j < kJoints; ++j) phase += kTerms[t].f[j] * s.q(i, j);
        e += kTerms[t].c * std::sin(phase);
      }
      s.truth(i, k) = amplitude * e;
    }
  }
  s.target = s.truth;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) s.target(i, k) += rng.Normal(0, kNoiseMm);
  }
  return s;
}

// Training sets by size (seeded by n) and the one test set.
const Sample& Training(int n) {
  static std::map<int, Sample> cache;
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, MakeSample(n, static_cast<uint64_t>(n))).first;
  return it->second;
}
const Sample& Test() {
  static const Sample test = MakeSample(kTestRows, kTestSeed);
  return test;
}

double Rms(const Eigen::MatrixXd& d) { return std::sqrt(d.squaredNorm() / d.size()); }

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// range(0) = training rows. `params` are learner keys on top of the defaults.
void BM_Scale(benchmark::State& state, const std::string& name, const ParamMap& params) {
  const Sample& train = Training(static_cast<int>(state.range(0)));
  const Sample& test = Test();
  PipelineConfig config;
  config.learner.name = name;
  config.learner.params = params;
  double fit_seconds = 0, predict_seconds = 0, cpu_seconds = 0;
  Eigen::MatrixXd predicted;
  for (auto _ : state) {
    std::unique_ptr<Regressor> learner = LearnerStage::MakeLearner(config);
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    learner->Train(train.q, train.target);
    const auto t1 = std::chrono::steady_clock::now();
    predicted = learner->Predict(test.q);
    const auto t2 = std::chrono::steady_clock::now();
    cpu_seconds += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    fit_seconds += Seconds(t0, t1);
    predict_seconds += Seconds(t1, t2);
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["fit_s"] = fit_seconds / iterations;
  state.counters["predict_s"] = predict_seconds / iterations;
  state.counters["cpu_s"] = cpu_seconds / iterations;
  state.counters["rmse_mm"] = Rms(predicted - test.target);
  state.counters["rmse_true_mm"] = Rms(predicted - test.truth);
}

// One exact-GP LML + gradient on range(0) standardised training rows of axis 0, at the default
// initial hyper-parameters (the units GprRegressor starts from).
void BM_GprLmlEvaluation(benchmark::State& state) {
  const Sample& train = Training(static_cast<int>(state.range(0)));
  Eigen::RowVectorXd mean, scale, y_mean, y_scale;
  ColumnMeanAndScale(train.q, Eigen::VectorXd(), &mean, &scale);
  const Eigen::MatrixXd X = (train.q.rowwise() - mean).array().rowwise() / scale.array();
  const Eigen::MatrixXd Y = train.target.col(0);
  ColumnMeanAndScale(Y, Eigen::VectorXd(), &y_mean, &y_scale);
  const Eigen::VectorXd t = (Y.col(0).array() - y_mean(0)) / y_scale(0);
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(X.rows());
  Eigen::VectorXd log_params = Eigen::VectorXd::Zero(kJoints + 2);
  log_params(kJoints + 1) = std::log(0.1);
  Eigen::VectorXd gradient;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        GprLogMarginalLikelihood(GprKernel::kRbf, X, t, w, log_params, &gradient));
  }
}

void Sizes(benchmark::internal::Benchmark* b) {
  b->Arg(1000)->Arg(3000)->Arg(10000)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
}

BENCHMARK_CAPTURE(BM_Scale, gbdt, std::string("gbdt"), ParamMap())->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Scale, xgboost, std::string("xgboost"), ParamMap())->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Scale, random_forest, std::string("random_forest"), ParamMap())->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Scale, bayesian_ridge, std::string("bayesian_ridge"), ParamMap())
    ->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Scale, sgd, std::string("sgd"), ParamMap())->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Scale, svr, std::string("svr"), ParamMap())->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Scale, mlp, std::string("mlp"), ParamMap())->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Scale, gpr, std::string("gpr"), ParamMap())->Apply(Sizes);
// The exact GP forced beyond its automatic limit (an hour and more per fit from 3,000 rows).
BENCHMARK_CAPTURE(BM_Scale, gpr_exact, std::string("gpr"),
                  ParamMap{{"approximation", std::string("exact")}})
    ->Arg(500)
    ->Arg(1000)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);
BENCHMARK(BM_GprLmlEvaluation)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(3000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace idcal

BENCHMARK_MAIN();
