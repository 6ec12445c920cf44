// Synthetic robots with known errors: perturb a nominal model, draw poses, add measurement
// noise, all seeded. Used to test that calibration recovers what was put in.
#ifndef IDCAL_KINEMATICS_SYNTHETIC_ROBOT_H_
#define IDCAL_KINEMATICS_SYNTHETIC_ROBOT_H_

#include <cstdint>

#include <Eigen/Core>

#include "idcal/data/dataset.h"
#include "idcal/kinematics/kinematic_model.h"

namespace idcal {

struct SyntheticRobotOptions {
  // Standard deviation of the Gaussian error added to each nominal parameter, by unit.
  double length_error_mm = 0.5;
  double angle_error_rad = 1e-3;
  double dimensionless_error = 1e-3;
  double compliance_error = 0.0;  // [rad/(N m)] (error terms)
  double mass_error_kg = 0.0;
  // Standard deviation of the Gaussian noise added to each measured coordinate [mm].
  double noise_mm = 0.0;
  // Range of the uniformly drawn joint angles [rad], used for every joint.
  double joint_min = -M_PI;
  double joint_max = M_PI;
  uint64_t seed = 0;

  bool IsValid(std::string* error) const;
};

struct SyntheticRobot {
  Eigen::VectorXd true_parameters;  // the perturbed parameters that generated the data
  PoseDataset data;                 // ids 1..m, measured = FK(true, q) + noise
};

// Perturbs the model's nominal parameters, draws num_poses joint vectors (or uses `joints`
// when it is non-null, num_poses then ignored) and measures them.
SyntheticRobot MakeSyntheticRobot(const KinematicModel& model, const SyntheticRobotOptions& options,
                                  int num_poses, const Eigen::MatrixXd* joints = nullptr);

// Measures the given joints with the given parameters and noise; a second call with the same seed
// gives the same data. Used to draw held-out poses of an existing synthetic robot.
PoseDataset MeasureSyntheticPoses(const KinematicModel& model, const Eigen::VectorXd& parameters,
                                  const Eigen::MatrixXd& joints, double noise_mm, uint64_t seed);

// num_poses x n joint vectors drawn uniformly in [lo, hi).
Eigen::MatrixXd RandomJointAngles(int num_poses, int num_joints, double lo, double hi,
                                  uint64_t seed);

}  // namespace idcal

#endif  // IDCAL_KINEMATICS_SYNTHETIC_ROBOT_H_
