// libFuzzer target: URDF robot descriptions (ParseUrdfRobot, idcal/urdf/urdf_robot.h), the chain
// from base_link to tool0 as the CLI's defaults name it. The whole input is the XML text; a robot
// that parses goes through fuzz/robot_round_trip.h (IsValid and the robot-file round trip).
//
// Known finding: a URDF whose joints form a cycle above tool0 (e.g. a joint whose parent and
// child are the same link, or two joints tool0 -> b -> tool0; urdfdom accepts both when the
// root is elsewhere) makes ParseUrdfRobot walk the parent chain forever (FindPath,
// src/urdf/urdf_robot.cc), a hang. IDCAL_FUZZ_URDF_SKIP_KNOWN=1 skips such inputs (found with
// urdfdom directly, before idcal sees them) to fuzz past it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "fuzz_support.h"
#include "idcal/core/error.h"
#include "idcal/urdf/urdf_robot.h"
#include "robot_round_trip.h"

namespace {

bool SkipKnown() {
  static const bool on = [] {
    const char* v = std::getenv("IDCAL_FUZZ_URDF_SKIP_KNOWN");
    return v != nullptr && std::string(v) == "1";
  }();
  return on;
}

class Silent : public console_bridge::OutputHandler {
 public:
  void log(const std::string&, console_bridge::LogLevel, const char*, int) override {}
};

// Whether urdfdom reads the text into a model in which some link's chain of parents loops.
bool HasJointCycle(const std::string& xml) {
  Silent silent;
  console_bridge::useOutputHandler(&silent);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception&) {
  }
  console_bridge::restorePreviousOutputHandler();
  if (model == nullptr) return false;
  const size_t limit = model->links_.size() + 1;
  bool cycle = false;
  for (const auto& entry : model->links_) {
    urdf::LinkConstSharedPtr link = entry.second;
    for (size_t steps = 0; !cycle && link != nullptr && link->parent_joint != nullptr; ++steps) {
      if (steps > limit) cycle = true;
      link = model->getLink(link->parent_joint->parent_link_name);
    }
  }
  // Links hold their children by shared_ptr: a cycle would leak this model.
  for (auto& entry : model->links_) {
    entry.second->child_links.clear();
    entry.second->child_joints.clear();
  }
  return cycle;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml = idcal_fuzz::AsString(data, size);
  if (SkipKnown() && HasJointCycle(xml)) return 0;
  try {
    const idcal::RobotGeometry robot = idcal::ParseUrdfRobot(xml, "fuzz.urdf", "base_link", "tool0");
    idcal_fuzz::CheckRobot(robot, "ParseUrdfRobot");
  } catch (const idcal::InputError& e) {
    idcal_fuzz::CheckReported(e);
  }
  return 0;
}
