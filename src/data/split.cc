#include "idcal/data/split.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "idcal/core/random.h"

namespace idcal {

std::vector<TrainTestSplit> RandomSplits(int num_rows, int train_size, int repeats, uint64_t seed) {
  if (train_size <= 0 || train_size >= num_rows) {
    throw std::invalid_argument("RandomSplits: train size " + std::to_string(train_size) +
                                " must be in (0, " + std::to_string(num_rows) + ")");
  }
  if (repeats < 1) {
    throw std::invalid_argument("RandomSplits: repeats must be at least 1, got " +
                                std::to_string(repeats));
  }
  Rng rng(seed);
  std::vector<TrainTestSplit> splits;
  for (int r = 0; r < repeats; ++r) {
    const std::vector<int> order = rng.Permutation(num_rows);
    TrainTestSplit split;
    split.train.assign(order.begin(), order.begin() + train_size);
    split.test.assign(order.begin() + train_size, order.end());
    std::sort(split.train.begin(), split.train.end());
    std::sort(split.test.begin(), split.test.end());
    splits.push_back(std::move(split));
  }
  return splits;
}

}  // namespace idcal
