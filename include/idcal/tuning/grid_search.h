// Exhaustive grid search (the paper's tuning method): every point of a ParamGrid is scored by the
// objective, in parallel; the lowest score wins, ties going to the earlier point.
#ifndef IDCAL_TUNING_GRID_SEARCH_H_
#define IDCAL_TUNING_GRID_SEARCH_H_

#include <ostream>

#include "idcal/tuning/search_space.h"

namespace idcal {

struct GridSearchOptions {
  // Points scored concurrently (0 = all cores). The objective must be thread-safe.
  int num_threads = 1;
  // Progress line destination (stderr in the CLI); null = silent.
  std::ostream* progress = nullptr;
};

// Throws InputError on an empty grid. Objective exceptions are recorded per point.
TuningSummary GridSearch(const ParamGrid& grid, const TuningObjective& objective,
                         const GridSearchOptions& options = {});

// Scores one point, timing it and turning an exception into a failed evaluation.
TuningEvaluation EvaluatePoint(const ParamMap& params, const TuningObjective& objective,
                               const std::string& stage);

}  // namespace idcal

#endif  // IDCAL_TUNING_GRID_SEARCH_H_
