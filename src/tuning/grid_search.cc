#include "idcal/tuning/grid_search.h"

#include <chrono>
#include <cmath>
#include <exception>

#include "idcal/core/error.h"
#include "idcal/core/parallel.h"

namespace idcal {

TuningEvaluation EvaluatePoint(const ParamMap& params, const TuningObjective& objective,
                               const std::string& stage) {
  TuningEvaluation e;
  e.params = params;
  e.stage = stage;
  const auto start = std::chrono::steady_clock::now();
  try {
    e.score = objective(params);
    if (std::isnan(e.score)) {
      e.ok = false;
      e.error = "objective returned NaN";
    }
  } catch (const std::exception& error) {
    e.ok = false;
    e.error = error.what();
  } catch (...) {
    e.ok = false;
    e.error = "unknown exception";
  }
  if (!e.ok) e.score = HUGE_VAL;
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return e;
}

TuningSummary GridSearch(const ParamGrid& grid, const TuningObjective& objective,
                         const GridSearchOptions& options) {
  const std::vector<ParamMap> points = grid.Points();
  if (points.empty()) throw InputError("grid search: the grid is empty");
  const auto start = std::chrono::steady_clock::now();
  TuningSummary summary;
  summary.method = "grid";
  summary.evaluations.resize(points.size());
  Progress progress("grid search", static_cast<int>(points.size()), options.progress);
  ParallelFor(static_cast<int>(points.size()), options.num_threads, [&](int i) {
    summary.evaluations[i] = EvaluatePoint(points[i], objective, "grid");
    progress.Tick();
  });
  progress.Finish();
  int failed = 0;
  for (size_t i = 0; i < summary.evaluations.size(); ++i) {
    const TuningEvaluation& e = summary.evaluations[i];
    if (!e.ok) {
      ++failed;
      continue;
    }
    if (summary.best_index < 0 || e.score < summary.best_score) {
      summary.best_index = static_cast<int>(i);
      summary.best_score = e.score;
      summary.best_params = e.params;
    }
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.message = std::to_string(points.size()) + " points scored, " + std::to_string(failed) +
                    " failed";
  return summary;
}

}  // namespace idcal
