// Timings of the residual learners and of ID-DE on the shipped UR10 data.
// scikit-learn references (tests/fixtures/sklearn/README.md, single-threaded, median of 21 runs):
// GradientBoostingRegressor defaults, 3 axes: 52 ms on 42 rows, 72 ms on 107 rows;
// XGBRegressor defaults, 3 axes, 42 rows: 45 ms.
// 107 rows = the 42 real training rows + 65 ID-DE virtual samples (mu = 0.99), the paper's setting.
#include <string>

#include <benchmark/benchmark.h>

#include "idcal/data/csv_reader.h"
#include "idcal/diffusion/diffusion_enhancer.h"
#include "idcal/regression/regressor_factory.h"

namespace idcal {
namespace {

struct TrainingSets {
  TrainingSets() {
    const PoseDataset data =
        ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
    X42 = data.q.topRows(42);
    Y42 = data.residual->topRows(42);
    DiffusionOptions options;
    options.samples = 65;
    const EnhancedSet set = EnhanceTrainingSet(X42, Y42, options);
    X107 = set.X;
    Y107 = set.Y;
    W107 = set.weights;
  }
  Eigen::MatrixXd X42, Y42, X107, Y107;
  Eigen::VectorXd W107;
};

const TrainingSets& Sets() {
  static const TrainingSets sets;
  return sets;
}

// Fit of one learner with default parameters on 3 axes; range(0) = 42 or 107 rows.
void BM_Fit(benchmark::State& state, const std::string& name, const ParamMap& params = {}) {
  const TrainingSets& sets = Sets();
  const bool enhanced = state.range(0) == 107;
  const Eigen::MatrixXd& X = enhanced ? sets.X107 : sets.X42;
  const Eigen::MatrixXd& Y = enhanced ? sets.Y107 : sets.Y42;
  const Eigen::VectorXd weights = enhanced ? sets.W107 : Eigen::VectorXd();
  std::unique_ptr<Regressor> model = CreatePerAxisRegressor(name, params);
  const bool use_weights = model->SupportsWeights();
  for (auto _ : state) {
    std::unique_ptr<Regressor> fresh = model->Clone();
    fresh->Train(X, Y, use_weights ? weights : Eigen::VectorXd());
    benchmark::DoNotOptimize(fresh->Predict(X.topRows(1)));
  }
}

void BM_Enhance(benchmark::State& state) {
  const TrainingSets& sets = Sets();
  DiffusionOptions options;
  options.samples = static_cast<int>(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(EnhanceTrainingSet(sets.X42, sets.Y42, options).X.data());
  }
}

BENCHMARK_CAPTURE(BM_Fit, gbdt, std::string("gbdt"))->Arg(42)->Arg(107)->Unit(benchmark::kMillisecond);
// Ties (the UR10 joints repeat values) in row order instead of scikit-learn's sort order.
BENCHMARK_CAPTURE(BM_Fit, gbdt_rows, std::string("gbdt"), ParamMap{{"tie_order", std::string("rows")}})
    ->Arg(42)->Arg(107)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, xgboost, std::string("xgboost"))->Arg(42)->Arg(107)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, random_forest, std::string("random_forest"))->Arg(42)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, bayesian_ridge, std::string("bayesian_ridge"))->Arg(42)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, sgd, std::string("sgd"))->Arg(42)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, svr, std::string("svr"))->Arg(42)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, mlp, std::string("mlp"))->Arg(42)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, gpr, std::string("gpr"))->Arg(42)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Enhance)->Arg(65)->Arg(-1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace idcal

BENCHMARK_MAIN();
