#include "idcal/kinematics/synthetic_robot.h"

#include <cmath>
#include <stdexcept>

#include "idcal/core/random.h"

namespace idcal {

bool SyntheticRobotOptions::IsValid(std::string* error) const {
  if (!(length_error_mm >= 0) || !(angle_error_rad >= 0) || !(dimensionless_error >= 0) ||
      !(noise_mm >= 0) || !(compliance_error >= 0) || !(mass_error_kg >= 0)) {
    *error = "SyntheticRobotOptions: error sizes and noise must be >= 0";
    return false;
  }
  if (!(joint_min < joint_max) || !std::isfinite(joint_min) || !std::isfinite(joint_max)) {
    *error = "SyntheticRobotOptions: need finite joint_min < joint_max";
    return false;
  }
  return true;
}

Eigen::MatrixXd RandomJointAngles(int num_poses, int num_joints, double lo, double hi,
                                  uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd q(num_poses, num_joints);
  for (int i = 0; i < num_poses; ++i) {
    for (int j = 0; j < num_joints; ++j) q(i, j) = rng.Uniform(lo, hi);
  }
  return q;
}

PoseDataset MeasureSyntheticPoses(const KinematicModel& model, const Eigen::VectorXd& parameters,
                                  const Eigen::MatrixXd& joints, double noise_mm, uint64_t seed) {
  Rng rng(seed);
  PoseDataset data;
  data.source = "synthetic:" + model.Name();
  data.q = joints;
  data.measured = model.Positions(parameters, joints);
  for (Eigen::Index i = 0; i < joints.rows(); ++i) {
    data.ids.push_back(static_cast<long long>(i) + 1);
    data.lines.push_back(static_cast<int>(i) + 2);
    for (int k = 0; k < 3; ++k) data.measured(i, k) += noise_mm * rng.Normal();
  }
  return data;
}

SyntheticRobot MakeSyntheticRobot(const KinematicModel& model, const SyntheticRobotOptions& options,
                                  int num_poses, const Eigen::MatrixXd* joints) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (joints == nullptr && num_poses <= 0) {
    throw std::invalid_argument("MakeSyntheticRobot: num_poses must be positive");
  }
  if (joints != nullptr && joints->cols() != model.NumJoints()) {
    throw std::invalid_argument("MakeSyntheticRobot: joints have the wrong number of columns");
  }
  // Three independent seeded streams: parameters, poses, noise.
  Rng rng(options.seed);
  SyntheticRobot robot;
  robot.true_parameters = model.NominalParameters();
  const std::vector<ParameterInfo>& info = model.Parameters();
  for (int k = 0; k < model.NumParameters(); ++k) {
    double sigma = options.length_error_mm;
    if (info[k].unit == ParameterUnit::kRadian) sigma = options.angle_error_rad;
    if (info[k].unit == ParameterUnit::kDimensionless) sigma = options.dimensionless_error;
    if (info[k].unit == ParameterUnit::kRadianPerNewtonMetre) sigma = options.compliance_error;
    if (info[k].unit == ParameterUnit::kKilogram) sigma = options.mass_error_kg;
    robot.true_parameters(k) += sigma * rng.Normal();
  }
  const Eigen::MatrixXd q =
      joints != nullptr ? *joints
                        : RandomJointAngles(num_poses, model.NumJoints(), options.joint_min,
                                            options.joint_max, rng.NextU64());
  robot.data = MeasureSyntheticPoses(model, robot.true_parameters, q, options.noise_mm,
                                     rng.NextU64());
  return robot;
}

}  // namespace idcal
