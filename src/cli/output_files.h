// File helpers of the commands that write one output file. Internal to the command line.
#ifndef IDCAL_SRC_CLI_OUTPUT_FILES_H_
#define IDCAL_SRC_CLI_OUTPUT_FILES_H_

#include <cstdio>
#include <string>
#include <vector>

#include "idcal/calibration/pose_selection.h"
#include "idcal/core/error.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/numeric_table.h"
#include "idcal/kinematics/robot_geometry.h"

namespace idcal {
namespace cli {

// A number as CSV and terminal output print it (%.10g).
inline std::string FormatNumber(double v) {
  char b[40];
  std::snprintf(b, sizeof(b), "%.10g", v);
  return b;
}

// "q1" .. "qn".
inline std::vector<std::string> JointColumns(int n) {
  std::vector<std::string> names;
  for (int j = 1; j <= n; ++j) names.push_back("q" + std::to_string(j));
  return names;
}

// The joint vectors q1..qn [rad] of a CSV (n = the robot's joints), each row under the joint rule
// of the pose reader (RobotGeometry::FirstRowOutsideLimits). Throws InputError naming the file,
// line and joint.
inline NumericColumns ReadJointRows(const std::string& path, const RobotGeometry& robot) {
  NumericColumns joints = ReadNumericColumns(path, JointColumns(robot.NumJoints()));
  int j = 0;
  const int i = robot.FirstRowOutsideLimits(joints.values, &j);
  if (i >= 0) {
    throw InputError(path, joints.lines[static_cast<size_t>(i)], "q" + std::to_string(j + 1),
                     robot.JointLimitMessage(j, joints.values(i, j)));
  }
  return joints;
}

// The candidates of a pose-selection command: the joint vectors of `path` under the joint rule,
// or (path empty) generate.count poses generated inside the robot's usable ranges, ids 1..N.
inline NumericColumns CandidatePoses(const std::string& path, const PoseGenerationOptions& generate,
                                     const RobotGeometry& robot) {
  if (!path.empty()) return ReadJointRows(path, robot);
  NumericColumns candidates;
  candidates.values = GeneratePoses(robot, generate);
  for (long long i = 1; i <= generate.count; ++i) candidates.ids.push_back(i);
  return candidates;
}

}  // namespace cli
}  // namespace idcal

#endif  // IDCAL_SRC_CLI_OUTPUT_FILES_H_
