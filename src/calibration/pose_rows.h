// The scaled identification rows that pose selection scores (pose_selection.cc defines them).
// Internal to idcal::calibration.
#ifndef IDCAL_SRC_CALIBRATION_POSE_ROWS_H_
#define IDCAL_SRC_CALIBRATION_POSE_ROWS_H_

#include <vector>

#include <Eigen/Core>

#include "idcal/calibration/identifiability.h"
#include "idcal/kinematics/kinematic_model.h"

namespace idcal {
namespace internal {

// Throws InputError "<caller>: the <what> have N joints, model 'M' has K" or "... are not
// finite" unless q (rows; may be empty) has the model's joint count and finite angles.
void CheckJointMatrix(const KinematicModel& model, const Eigen::MatrixXd& q, const char* caller,
                      const char* what);

// Scaled free Jacobian rows of each pose of q (3 per pose): column c is J[:, free[c]] * scale(c).
Eigen::MatrixXd ScaledRows(const KinematicModel& model, const Eigen::VectorXd& params,
                           const Eigen::MatrixXd& q, const std::vector<int>& free,
                           const Eigen::VectorXd& scale);

// The parameters the pool q identifies and the column scale giving each unit norm over it.
void PoolScaling(const KinematicModel& model, const Eigen::VectorXd& params, const Eigen::MatrixXd& q,
                 const IdentifiabilityOptions& options, std::vector<int>* free,
                 Eigen::VectorXd* scale);

}  // namespace internal
}  // namespace idcal

#endif  // IDCAL_SRC_CALIBRATION_POSE_ROWS_H_
