// The checks a geometric fit (geometric_fit.h) makes on its training poses, each throwing an
// InputError that names the file, line and field (or recording a warning where the options say
// so). Internal to idcal::calibration.
#ifndef IDCAL_SRC_CALIBRATION_POSE_CHECKS_H_
#define IDCAL_SRC_CALIBRATION_POSE_CHECKS_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "idcal/calibration/calibrator.h"
#include "idcal/calibration/geometry_options.h"
#include "idcal/calibration/measurements.h"
#include "idcal/calibration/registration.h"
#include "idcal/data/dataset.h"
#include "idcal/kinematics/kinematic_model.h"
#include "idcal/kinematics/robot_geometry.h"

namespace idcal {

// "%.3g" of a length [mm], and "x,y,z" of a point [mm] to 0.01 mm, for messages.
std::string FormatMm(double v);
std::string FormatVector(const Eigen::Vector3d& v);

// The data's joint count is the robot's (`robot_name` as configured) and every joint angle lies
// within the robot's limits.
void CheckJoints(const PoseDataset& data, const std::string& robot_name,
                 const RobotGeometry& robot);

// Every measured coordinate is finite and within +-1e6 mm (a unit, overflow or typing error
// otherwise).
void CheckCoordinates(const PoseDataset& train);

// The mean nominal error of `base_train` (the training poses in the base frame of the registered
// `robot`) is at most options.max_nominal_error; beyond it an InputError says what is probably
// wrong and, in the base frame, the tool point the poses suggest (a tool-only registration).
void CheckNominalError(const GeometryOptions& options, const RobotGeometry& robot,
                       const PoseDataset& train, const PoseDataset& base_train,
                       const KinematicModel& nominal, const Registration* registration);

// No pose is farther than options.max_pose_error from the nominal prediction: an InputError at
// its line, or one warning per pose with pose_check: warning.
void CheckPoseErrors(const GeometryOptions& options, const PoseDataset& train,
                     const PoseDataset& base_train, const KinematicModel& nominal,
                     std::vector<std::string>* warnings);

// Too few poses: fewer residuals than the parameters generic poses of the robot identify (with
// the same options): an InputError naming the counts, or a warning with rank_check: warning.
void CheckPoseCount(const GeometryOptions& geometry, const PoseDataset& train,
                    const RobotGeometry& robot, const KinematicModel& model,
                    const MeasurementSet& data, const CalibrationSummary& summary,
                    std::vector<std::string>* warnings);

}  // namespace idcal

#endif  // IDCAL_SRC_CALIBRATION_POSE_CHECKS_H_
