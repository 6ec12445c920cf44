// Oracle for parsed robot descriptions: a description idcal accepts is valid
// (RobotGeometry::IsValid), and RobotYaml writes it as a robot file "that reads back to the same
// values" (idcal/kinematics/robot_geometry.h).
#ifndef IDCAL_FUZZ_ROBOT_ROUND_TRIP_H_
#define IDCAL_FUZZ_ROBOT_ROUND_TRIP_H_

#include <string>

#include "fuzz_support.h"
#include "idcal/experiment/robot_loader.h"
#include "idcal/kinematics/robot_geometry.h"

namespace idcal_fuzz {

inline void CheckRobot(const idcal::RobotGeometry& robot, const std::string& parser) {
  std::string error;
  if (!robot.IsValid(&error)) Finding(parser + " returned a robot IsValid refuses: " + error);
  if (!OraclesOn()) return;
  const std::string yaml = idcal::RobotYaml(robot);
  std::string again;
  try {
    again = idcal::RobotYaml(idcal::ParseRobotYaml(yaml, "round-trip.yaml"));
  } catch (const idcal::InputError& e) {
    Finding("RobotYaml output (of a robot from " + parser + ") is refused by ParseRobotYaml: " +
            e.what() + "\n--- RobotYaml (first 1500 bytes):\n" + yaml.substr(0, 1500));
  }
  if (again != yaml) {
    size_t at = 0;
    while (at < yaml.size() && at < again.size() && yaml[at] == again[at]) ++at;
    const size_t from = at > 200 ? at - 200 : 0;
    Finding("RobotYaml/ParseRobotYaml round trip (robot from " + parser + ") differs at byte " +
            std::to_string(at) + "\n--- first:\n" + yaml.substr(from, 400) + "\n--- again:\n" +
            again.substr(from, 400));
  }
}

}  // namespace idcal_fuzz

#endif  // IDCAL_FUZZ_ROBOT_ROUND_TRIP_H_
