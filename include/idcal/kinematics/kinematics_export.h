// Export of calibrated kinematics for other tools, and the parsers that read the files back.
//
// Every number is printed with %.17g, so a file read back gives the exported doubles exactly.
// The URDF and UR formats are in metres and radians, idcal itself in millimetres and radians.
// Rotations are written as URDF roll-pitch-yaw (fixed axes):  R = Rz(yaw) * Ry(pitch) * Rx(roll).
#ifndef IDCAL_KINEMATICS_KINEMATICS_EXPORT_H_
#define IDCAL_KINEMATICS_KINEMATICS_EXPORT_H_

#include <string>

#include <Eigen/Core>

#include "idcal/kinematics/joint_chain.h"
#include "idcal/kinematics/kinematic_model.h"

namespace idcal {

// A URDF robot: links base_link, link_1 .. link_n, tool0; revolute joints joint_1 .. joint_n whose
// <origin> is parent_T_joint[i], axis "0 0 1" and limits lower[i], upper[i] [rad] (the robot's;
// +-2pi where none are given); a fixed joint tool0_joint from link_n to tool0 at the tool point
// (identity rotation).
std::string ExportUrdf(const JointChain& chain, const std::string& robot_name,
                       const std::vector<double>& lower = {},
                       const std::vector<double>& upper = {});

// The calibration file of the Universal Robots ROS driver:
//   kinematics:
//     shoulder: {x, y, z, roll, pitch, yaw}, then upper_arm, forearm, wrist_1, wrist_2, wrist_3
//     hash: calib_idcal_<FNV-1a 64 of the printed numbers, hex>
// with the same transforms as the URDF joint origins. The driver's file has no tool entry, so the
// tool point goes into a comment. Throws std::invalid_argument unless the chain has 6 joints.
std::string ExportUrYaml(const JointChain& chain);

// The DH or M-DH parameter table of a dh or mdh model (lengths mm, angles rad) with the base
// correction and the tool point, as Markdown. Throws std::invalid_argument for other models or a
// parameter vector of the wrong size.
std::string ExportDhTable(const KinematicModel& model, const Eigen::VectorXd& params);

// Read back exactly what ExportUrdf writes (joint order = file order). Throws
// std::invalid_argument on anything unexpected: missing attributes, an axis other than "0 0 1",
// joints that do not form one chain, no tool0 joint.
JointChain ParseUrdfChain(const std::string& urdf);

// Read back exactly what ExportUrYaml writes; tool_point [mm] in the wrist_3 frame (the file does
// not carry it). Throws std::invalid_argument on an unknown line, a missing entry or a bad number.
JointChain ParseUrYaml(const std::string& yaml, const Eigen::Vector3d& tool_point);

}  // namespace idcal

#endif  // IDCAL_KINEMATICS_KINEMATICS_EXPORT_H_
