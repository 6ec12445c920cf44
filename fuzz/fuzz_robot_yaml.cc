// libFuzzer target: robot files (ParseRobotYaml, idcal/experiment/robot_loader.h). The whole
// input is the file; a robot that parses goes through fuzz/robot_round_trip.h.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "idcal/core/error.h"
#include "idcal/experiment/robot_loader.h"
#include "robot_round_trip.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const idcal::RobotGeometry robot =
        idcal::ParseRobotYaml(idcal_fuzz::AsString(data, size), "fuzz-robot.yaml");
    idcal_fuzz::CheckRobot(robot, "ParseRobotYaml");
  } catch (const idcal::InputError& e) {
    idcal_fuzz::CheckReported(e);
  }
  return 0;
}
