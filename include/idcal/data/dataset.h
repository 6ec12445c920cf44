// A set of measured robot poses: joint angles and the measured tool point for each.
#ifndef IDCAL_DATA_DATASET_H_
#define IDCAL_DATA_DATASET_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace idcal {

// Row i of every matrix (and entry i of ids and lines) belongs to the same pose.
struct PoseDataset {
  std::string source;          // file it was read from (for messages)
  std::vector<long long> ids;  // pose ids, unique
  std::vector<int> lines;      // 1-based source line of each row
  Eigen::MatrixXd q;           // m x n joint angles [rad]
  Eigen::MatrixXd measured;    // m x 3 measured tool point [mm], robot base frame
  // m x 3 each, when the file has them.
  std::optional<Eigen::MatrixXd> nominal, calibrated, residual;

  int NumPoses() const { return static_cast<int>(q.rows()); }
  int NumJoints() const { return static_cast<int>(q.cols()); }

  // The given rows, in the given order. A row listed twice appears twice (with its id repeated).
  // Throws std::out_of_range on an index outside [0, NumPoses()).
  PoseDataset Subset(const std::vector<int>& rows) const;

  // The rows of a followed by those of b. An optional group is kept only when both have it (a data
  // set with no poses is ignored, so the other is returned unchanged). Throws InputError when the
  // joint counts differ or an id of b already occurs in a.
  static PoseDataset Concatenate(const PoseDataset& a, const PoseDataset& b);
};

}  // namespace idcal

#endif  // IDCAL_DATA_DATASET_H_
