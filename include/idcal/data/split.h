// Random train/test splits of a data set's rows.
#ifndef IDCAL_DATA_SPLIT_H_
#define IDCAL_DATA_SPLIT_H_

#include <cstdint>
#include <vector>

namespace idcal {

// Row indices of one split, each part sorted ascending.
struct TrainTestSplit {
  std::vector<int> train, test;
};

// repeats splits of rows 0..num_rows-1: for each repeat, the next permutation from one Rng(seed)
// gives train_size training rows (its first entries) and the rest for testing. Throws
// std::invalid_argument unless 0 < train_size < num_rows and repeats >= 1.
std::vector<TrainTestSplit> RandomSplits(int num_rows, int train_size, int repeats, uint64_t seed);

}  // namespace idcal

#endif  // IDCAL_DATA_SPLIT_H_
