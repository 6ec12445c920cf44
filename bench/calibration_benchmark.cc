// Timings of geometric calibration: the 60 shipped UR10 poses per model (reference: scipy
// least_squares LM, 40-70 ms), 10,000 synthetic poses with the dense and sparse solvers, and the
// 11,911 tracker-frame poses of Landgraf Series A (registration, then MCPC calibration) with
// each solver and trust-region strategy.
// Run: build/bench/calibration_benchmark [--benchmark_filter=...]
#include <string>

#include <benchmark/benchmark.h>

#include "idcal/calibration/calibrator.h"
#include "idcal/calibration/registration.h"
#include "idcal/experiment/data_loading.h"
#include "idcal/data/csv_reader.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/kinematics/synthetic_robot.h"

namespace idcal {
namespace {

const PoseDataset& Ur10Data() {
  static const PoseDataset data =
      ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
  return data;
}

void BM_CalibrateUr10(benchmark::State& state, const std::string& name) {
  const auto model = CreateKinematicModel(name, Ur10Geometry());
  const PoseDataset& data = Ur10Data();
  CalibratorOptions options;
  options.compute_covariance = false;
  for (auto _ : state) {
    const CalibrationSummary summary = Calibrate(*model, data.q, data.measured, options);
    benchmark::DoNotOptimize(summary.final_cost);
    state.counters["iterations"] = summary.iterations;
  }
}

void BM_CalibrateUr10WithCovariance(benchmark::State& state) {
  const auto model = CreateKinematicModel("mcpc", Ur10Geometry());
  const PoseDataset& data = Ur10Data();
  for (auto _ : state) {
    benchmark::DoNotOptimize(Calibrate(*model, data.q, data.measured, CalibratorOptions()).stddev);
  }
}

void BM_CalibrateSynthetic(benchmark::State& state, LinearSolverKind solver,
                           TrustRegionKind strategy = TrustRegionKind::kLevenbergMarquardt) {
  const auto model = CreateKinematicModel("mcpc", Ur10Geometry());
  SyntheticRobotOptions options;
  options.seed = 1;
  options.noise_mm = 0.02;
  const SyntheticRobot robot = MakeSyntheticRobot(*model, options, static_cast<int>(state.range(0)));
  CalibratorOptions calibrator;
  calibrator.linear_solver = solver;
  calibrator.trust_region = strategy;
  calibrator.compute_covariance = false;
  for (auto _ : state) {
    const CalibrationSummary summary =
        Calibrate(*model, robot.data.q, robot.data.measured, calibrator);
    benchmark::DoNotOptimize(summary.final_cost);
    state.counters["iterations"] = summary.iterations;
    state.counters["ms_per_1000_poses"] = summary.total_seconds * 1e6 / state.range(0);
  }
}

const PoseDataset& SeriesA() {
  static const PoseDataset data =
      LoadPoseTable(std::string(IDCAL_SOURCE_DIR) + "/data/landgraf2021/Series_A/measurements_grid.csv",
                    std::string(IDCAL_SOURCE_DIR) + "/configs/data/landgraf2021.yaml");
  return data;
}

void BM_RegisterSeriesA(benchmark::State& state) {
  const PoseDataset& data = SeriesA();
  for (auto _ : state) {
    const Registration r = RegisterNominal(Ur10Geometry(), data, MeasurementOptions());
    benchmark::DoNotOptimize(r.mean_mm);
    state.counters["iterations"] = r.iterations;
  }
}

void BM_CalibrateSeriesA(benchmark::State& state, LinearSolverKind solver, TrustRegionKind strategy) {
  const PoseDataset& data = SeriesA();
  const Registration r = RegisterNominal(Ur10Geometry(), data, MeasurementOptions());
  const PoseDataset base = r.ToBase(data);
  const auto model = CreateKinematicModel("mcpc", r.Apply(Ur10Geometry()));
  CalibratorOptions options;
  options.linear_solver = solver;
  options.trust_region = strategy;
  options.compute_covariance = state.range(0) != 0;
  for (auto _ : state) {
    const CalibrationSummary summary = Calibrate(*model, base.q, base.measured, options);
    benchmark::DoNotOptimize(summary.final_cost);
    state.counters["iterations"] = summary.iterations;
    state.counters["poses"] = base.NumPoses();
  }
}

BENCHMARK(BM_RegisterSeriesA)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_CalibrateSeriesA, qr_lm, LinearSolverKind::kDenseQr,
                  TrustRegionKind::kLevenbergMarquardt)
    ->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_CalibrateSeriesA, normal_lm, LinearSolverKind::kDenseNormalCholesky,
                  TrustRegionKind::kLevenbergMarquardt)
    ->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_CalibrateSeriesA, qr_dogleg, LinearSolverKind::kDenseQr,
                  TrustRegionKind::kDogleg)
    ->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_CalibrateSeriesA, normal_dogleg, LinearSolverKind::kDenseNormalCholesky,
                  TrustRegionKind::kDogleg)
    ->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_CalibrateUr10, dh, std::string("dh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CalibrateUr10, mdh, std::string("mdh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CalibrateUr10, poe, std::string("poe"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CalibrateUr10, cpc, std::string("cpc"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CalibrateUr10, mcpc, std::string("mcpc"))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CalibrateUr10WithCovariance)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CalibrateSynthetic, dense_qr, LinearSolverKind::kDenseQr)
    ->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_CalibrateSynthetic, sparse_cholesky, LinearSolverKind::kSparseCholesky)
    ->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(3);
// The scaling curve: total calibration time (identifiability included) against the number of
// poses, dense normal equations with dogleg (the large-campaign settings).
BENCHMARK_CAPTURE(BM_CalibrateSynthetic, scaling_normal_dogleg, LinearSolverKind::kDenseNormalCholesky,
                  TrustRegionKind::kDogleg)
    ->Arg(1000)->Arg(3000)->Arg(10000)->Arg(30000)->Arg(100000)
    ->Unit(benchmark::kMillisecond)->Iterations(2);


}  // namespace
}  // namespace idcal

BENCHMARK_MAIN();
