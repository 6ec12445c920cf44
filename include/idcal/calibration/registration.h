// Registration of measurements taken in an instrument frame (a laser tracker's) to the robot:
// the rigid transform instrument <- base and the tool (its measured points and, with a 6-DoF
// probe, its orientation in the flange frame) that make the robot's NOMINAL kinematics fit the
// measurements best. The calibration then works on the measurements moved into the base frame.
//
//   1. closed-form start: the rotation and translation that best map the nominal tool points
//      FK_nominal(q_i) t onto the measured points (Kabsch/Horn: SVD of the centred cross-covariance
//      with the reflection fix), t = the robot's tool point; with orientation, the tool rotation
//      start is the chordal mean of (R F_i)^T R_meas,i projected on SO(3);
//   2. least squares (Ceres, Levenberg-Marquardt) over a rotation-vector correction of the
//      rotation, the translation, the tool points and the tool rotation correction, with the
//      calibration's residual weights (measurements.h).
// Without `frame` the transform stays the identity (data in the base frame) and only the tool is
// fitted. The residuals left are those of the nominal kinematics: what a calibration starts from.
#ifndef IDCAL_CALIBRATION_REGISTRATION_H_
#define IDCAL_CALIBRATION_REGISTRATION_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "idcal/calibration/measurements.h"
#include "idcal/core/json_writer.h"
#include "idcal/data/dataset.h"
#include "idcal/kinematics/kinematic_model.h"
#include "idcal/kinematics/robot_geometry.h"

namespace idcal {

struct RegistrationOptions {
  bool frame = true;  // fit instrument <- base (false: the data are in the base frame)
  bool tool = true;   // fit the tool too (false: keep the model's tool; the frame alone)
  // > 0: Huber loss of each pose's residual with this scale [mm] (a few poses to re-register on
  // cannot afford one bad one); 0 = least squares.
  double huber_mm = 0.0;
  int max_iterations = 100;
};

struct Registration {
  bool frame = false;  // whether instrument <- base was fitted
  // instrument <- base:  p_instrument = rotation * p_base + translation [mm].
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  // The fitted tool in the flange frame: one point per measured point [mm], and (with
  // orientation) the tool frame's rotation vector [rad].
  std::vector<Eigen::Vector3d> tool_points;
  Eigen::Vector3d tool_rotation = Eigen::Vector3d::Zero();
  bool orientation = false;
  // Nominal-kinematics errors of tool point 1 after the closed-form start and after the fit [mm],
  // and the orientation errors after the fit [deg].
  double start_mean_mm = 0;
  double mean_mm = 0, rms_mm = 0, max_mm = 0;
  double orientation_mean_deg = 0, orientation_max_deg = 0;
  int num_poses = 0;
  int iterations = 0;
  bool converged = false;
  // Condition number of the registration's Jacobian at the solution, each column scaled to unit
  // norm (the frame's and the tool point's parameters): informational. Whether the registration
  // is determined is a question of where it is used (RegistrationPredictedStd): on Landgraf D
  // (one tool orientation) frame and tool come out at 1e3-1e4 with orientation data and predict
  // well, while positions alone at 2e3-8e3 predict 1-10 mm off.
  double condition_number = 0;

  // The robot with the fitted tool point (tool point 1) and tool rotation.
  RobotGeometry Apply(const RobotGeometry& robot) const;
  // Points in the base frame -> instrument frame, and back (rows are points).
  Eigen::MatrixXd ToInstrument(const Eigen::MatrixXd& base_points) const;
  PoseDataset ToBase(const PoseDataset& instrument_data) const;
  // [tx, ty, tz, rx, ry, rz]: translation [mm] and rotation vector [rad] of instrument <- base.
  std::vector<double> FrameVector() const;
  static void FrameFromVector(const std::vector<double>& v, Eigen::Matrix3d* rotation,
                              Eigen::Vector3d* translation);
  JsonValue ToJson() const;
};

// Throws InputError when the data cannot be registered (fewer than 3 poses with the frame, joint
// count differing from the robot's).
Registration RegisterNominal(const RobotGeometry& robot, const PoseDataset& data,
                             const MeasurementOptions& measurement,
                             const RegistrationOptions& options = {});

// The same with a calibrated chain: `model` at *params held fixed but its tool, which is
// re-fitted (the frame too, with options.frame) and written back into *params. tool_points of the
// result are in the model's last frame (the parameters' coordinates). For moving a calibration to
// a new instrument station and tool mount: re-register on a few poses, keep the links.
Registration RegisterModel(const KinematicModel& model, Eigen::VectorXd* params,
                           const PoseDataset& data, const MeasurementOptions& measurement,
                           const RegistrationOptions& options = {});

// How well a re-registration on `registration` (poses with measurements, in the instrument frame)
// determines the predicted instrument-frame point where it is used: the largest standard
// deviation [mm] over the joint vectors `use_q` of the prediction of tool point 1, from the
// registration parameters' least-squares covariance sigma^2 (J^T J)^-1 (sigma^2 the residual
// variance, at least (0.01 mm)^2; the frame's 6 parameters, and the tool point's 3 when `tool`)
// propagated through the prediction's Jacobian (central differences). A direction the k poses do
// not see (the tool along a flange axis that never turns) gets a large variance; it matters only
// where the poses of use are sensitive to it. `params` are the model's with the fitted tool.
double RegistrationPredictedStd(const KinematicModel& model, const Eigen::VectorXd& params,
                                const Registration& reg, bool tool, const PoseDataset& registration,
                                const Eigen::MatrixXd& use_q);

// The rotation R and translation t minimising sum |R a_i + t - b_i|^2 (rows of a and b are
// points; at least 3, not all on a line).
void KabschAlign(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::Matrix3d* rotation,
                 Eigen::Vector3d* translation);

}  // namespace idcal

#endif  // IDCAL_CALIBRATION_REGISTRATION_H_
