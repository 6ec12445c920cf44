// The only file that includes urdfdom (and, through it, console_bridge).
#include "idcal/urdf/urdf_robot.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "idcal/core/error.h"
#include "idcal/core/input_limits.h"
#include "idcal/kinematics/chain_to_dh.h"
#include "idcal/kinematics/joint_chain.h"
#include "xml_outline.h"

namespace idcal {
namespace {

constexpr double kMmPerMetre = 1000.0;
constexpr int kMaxListedLinks = 12;

// urdfdom reports its errors only through console_bridge's log. While one of these exists, the
// log goes to it instead of stderr. console_bridge has one global handler, hence the mutex
// (held by the caller for the capture's lifetime).
class LogCapture : public console_bridge::OutputHandler {
 public:
  LogCapture() { console_bridge::useOutputHandler(this); }
  ~LogCapture() override { console_bridge::restorePreviousOutputHandler(); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }

  std::vector<std::string> errors;
};

std::mutex& ParserMutex() {
  static std::mutex mutex;
  return mutex;
}

// Where errors point: the file name and the outline that gives lines.
struct Source {
  std::string name;
  internal::XmlOutline outline;

  InputError Error(int line, const std::string& field, const std::string& message) const {
    return InputError(name, line, field, message);
  }
  InputError JointError(const urdf::Joint& joint, const std::string& field,
                        const std::string& message, const std::string& child_tag = "") const {
    return Error(outline.Line("joint", joint.name, child_tag), field,
                 "joint '" + joint.name + "': " + message);
  }
};

std::string Join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) out += (i > 0 ? separator : "") + parts[i];
  return out;
}

// "a, b, c, ... (40 links)" in file order.
std::string LinkList(const Source& source) {
  const std::vector<std::string> names = source.outline.Names("link");
  std::vector<std::string> shown;
  for (int i = 0; i < static_cast<int>(names.size()) && i < kMaxListedLinks; ++i) {
    shown.push_back(names[i]);
  }
  std::string list = Join(shown, ", ");
  if (static_cast<int>(names.size()) > kMaxListedLinks) {
    list += ", ... (" + std::to_string(names.size()) + " links)";
  }
  return list;
}

// The error urdfdom logged, placed at the first <joint>/<link> it names that the file has; the
// field is the element it calls malformed ("Malformed parent origin element for joint [j]").
InputError ParserError(const Source& source, const std::vector<std::string>& errors) {
  const std::string message = Join(errors, "; ");
  static const std::regex kNamed(R"((joint|link) (\[([^\]]*)\]|'([^']*)'))", std::regex::icase);
  static const std::regex kElement(R"((\w+) element)");
  std::smatch element;
  std::string field;
  for (const std::string& e : errors) {
    if (std::regex_search(e, element, kElement)) {
      field = element[1];
      break;
    }
  }
  if (field.empty() && message.find("does not specify limits") != std::string::npos) {
    field = "limit";
  }
  for (auto it = std::sregex_iterator(message.begin(), message.end(), kNamed);
       it != std::sregex_iterator(); ++it) {
    std::string tag = (*it)[1];
    for (char& c : tag) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const std::string name = (*it)[3].matched ? (*it)[3] : (*it)[4];
    const int line = source.outline.Line(tag, name, field);
    if (line > 0) return source.Error(line, field, message);
  }
  return source.Error(0, field, message);
}

// A joint whose child link is its own parent, or joints whose parent links lead back to where
// they started, are refused before urdfdom reads the file: urdfdom's links own their children,
// so such a file makes an ownership cycle, which leaks when urdfdom itself then gives up on the
// file (found by fuzz_urdf under LeakSanitizer). Linear in the joints; uses the outline's
// <parent link> and <child link> of each joint.
void CheckLinksFormATree(const Source& source) {
  struct Edge {
    std::string parent, joint;
    int line = 0;
  };
  std::map<std::string, Edge> parent_of;  // child link -> its parent joint
  std::vector<std::string> children;      // in file order
  for (const internal::XmlElementLine& e : source.outline.elements) {
    if (e.tag != "joint" || e.parent_link.empty() || e.child_link.empty()) continue;
    if (e.parent_link == e.child_link) {
      throw source.Error(e.line, "joint",
                         "joint '" + e.name + "': its parent and its child are both link '" +
                             e.child_link + "' (a URDF's links form a tree)");
    }
    const auto [it, fresh] = parent_of.emplace(e.child_link, Edge{e.parent_link, e.name, e.line});
    if (!fresh) {  // two parents: ownership could go round through the second (leak-8eeb6a5a)
      throw source.Error(e.line, "joint",
                         "joint '" + e.name + "': link '" + e.child_link +
                             "' already has a parent, through joint '" + it->second.joint +
                             "' (a URDF's links form a tree)");
    }
    children.push_back(e.child_link);
  }
  std::map<std::string, int> state;  // 1: on the current walk, 2: leads to a root
  for (const std::string& start : children) {
    std::vector<std::string> walk;
    std::string link = start;
    while (state[link] == 0 && parent_of.count(link) > 0) {
      state[link] = 1;
      walk.push_back(link);
      link = parent_of.at(link).parent;
    }
    if (state[link] == 1) {
      std::string loop = link;
      for (auto it = std::find(walk.begin(), walk.end(), link) + 1; it != walk.end(); ++it) {
        loop += " -> " + *it;
      }
      const Edge& closing = parent_of.at(walk.back());
      throw source.Error(closing.line, "joint",
                         "joint '" + closing.joint + "': the parent links lead back to '" +
                             link + "' (" + loop + " -> " + link +
                             "; a URDF's links form a tree)");
    }
    for (const std::string& l : walk) state[l] = 2;
  }
}

// urdfdom's links own their child links (shared_ptr), so links that do not form a tree make an
// ownership cycle that outlives the model and leaks it (found by fuzz_urdf under LeakSanitizer).
// CheckLinksFormATree refuses such files from the outline; as a backstop for a file the outline
// and urdfdom read differently, the model handed out empties every link's child lists when its
// last user lets go of it, which breaks any cycle.
urdf::ModelInterfaceSharedPtr WithoutOwnershipCycles(urdf::ModelInterfaceSharedPtr model) {
  struct Owner {
    urdf::ModelInterfaceSharedPtr model;
    ~Owner() {
      if (model == nullptr) return;
      for (auto& entry : model->links_) {
        if (entry.second == nullptr) continue;
        entry.second->child_links.clear();
        entry.second->child_joints.clear();
      }
    }
  };
  auto owner = std::make_shared<Owner>();  // built in place: no copy runs ~Owner early
  owner->model = std::move(model);
  urdf::ModelInterface* raw = owner->model.get();
  return urdf::ModelInterfaceSharedPtr(std::move(owner), raw);
}

urdf::ModelInterfaceSharedPtr ParseModel(const std::string& xml_text, const Source& source) {
  // Broken XML is refused before urdfdom reads it: the outline then misses joints, and urdfdom
  // (TinyXML) reads on past some breaks, so it could build a cycle CheckLinksFormATree did not see
  // (fuzz_urdf's leak-6f572093).
  if (!source.outline.error.empty()) {
    throw source.Error(source.outline.error_line, "", "malformed XML: " + source.outline.error);
  }
  CheckLinksFormATree(source);
  std::vector<std::string> errors;
  urdf::ModelInterfaceSharedPtr model;
  {
    std::lock_guard<std::mutex> lock(ParserMutex());
    LogCapture capture;
    try {
      model = urdf::parseURDF(xml_text);
    } catch (const std::exception& e) {  // e.g. a malformed version attribute
      capture.errors.push_back(e.what());
    }
    errors = capture.errors;
  }
  if (model != nullptr) model = WithoutOwnershipCycles(std::move(model));
  if (model == nullptr && errors.empty()) errors.push_back("urdfdom could not read the file");
  if (errors.empty()) return model;
  // urdfdom logs some errors and carries on (a bad <inertial> leaves a zero mass): all count.
  throw ParserError(source, errors);
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const urdf::Rotation& r = pose.rotation;
  t.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  t.translation() =
      kMmPerMetre * Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

std::string JointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "of unknown type";
  }
}

// The joints from base_link down to tip_link, base first.
std::vector<urdf::JointConstSharedPtr> FindPath(const urdf::ModelInterface& model,
                                                const Source& source, const std::string& base_link,
                                                const std::string& tip_link) {
  for (const auto& [field, name] : {std::make_pair("base_link", base_link),
                                    std::make_pair("tip_link", tip_link)}) {
    if (model.getLink(name) == nullptr) {
      throw source.Error(0, field,
                         "robot '" + model.getName() + "' has no link '" + name +
                             "' (links: " + LinkList(source) + ")");
    }
  }
  const int tip_line = source.outline.Line("link", tip_link);
  if (base_link == tip_link) {
    throw source.Error(tip_line, "tip_link", "base_link and tip_link are both '" + tip_link + "'");
  }
  // A walk up the tree takes at most one step per link; more means the parents form a cycle
  // (urdfdom accepts one that does not reach the root).
  const size_t max_steps = model.links_.size();
  const auto cycle = [&](const std::string& from) {
    return source.Error(source.outline.Line("link", from), "joint",
                        "the parent links above '" + from + "' form a cycle");
  };
  std::vector<urdf::JointConstSharedPtr> path;
  std::vector<std::string> above_tip;  // tip_link's ancestors, nearest first
  for (urdf::LinkConstSharedPtr link = model.getLink(tip_link); link->parent_joint != nullptr;) {
    if (path.size() >= max_steps) throw cycle(tip_link);
    path.push_back(link->parent_joint);
    link = model.getLink(link->parent_joint->parent_link_name);
    if (link == nullptr) break;
    if (link->name == base_link) return {path.rbegin(), path.rend()};
    above_tip.push_back(link->name);
  }
  // tip_link is not below base_link: say how the two are placed in the tree.
  std::string where;
  size_t steps = 0;
  for (urdf::LinkConstSharedPtr link = model.getLink(base_link); link->parent_joint != nullptr;) {
    if (++steps > max_steps) throw cycle(base_link);
    link = model.getLink(link->parent_joint->parent_link_name);
    if (link == nullptr) break;
    if (link->name == tip_link) {
      where = "'" + tip_link + "' is above '" + base_link + "' (swap base_link and tip_link)";
      break;
    }
    if (where.empty() &&
        std::find(above_tip.begin(), above_tip.end(), link->name) != above_tip.end()) {
      where = "they branch apart at '" + link->name + "'";
    }
  }
  if (where.empty()) where = "they are not connected";
  throw source.Error(tip_line, "tip_link",
                     "no chain of joints leads from '" + base_link + "' down to '" + tip_link +
                         "': " + where);
}

// Mass and mass-weighted centre sum of the body that starts at `link` (frame joint_T_link in the
// moving joint's frame) and hangs from it by fixed joints.
struct BodyMass {
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // sum of mass * centre [kg mm]
  bool has_inertial = false;
};

// An explicit stack, not recursion: a fixed branch may be as deep as the file is long (a
// 100,000-link branch overflowed the call stack).
void AddBody(const urdf::ModelInterface& model, const urdf::LinkConstSharedPtr& start,
             const Eigen::Isometry3d& start_T, BodyMass* body) {
  std::vector<std::pair<urdf::LinkConstSharedPtr, Eigen::Isometry3d>> stack = {{start, start_T}};
  while (!stack.empty()) {
    const auto [link, joint_T_link] = stack.back();
    stack.pop_back();
    if (link->inertial != nullptr) {
      const urdf::Vector3& c = link->inertial->origin.position;
      body->mass += link->inertial->mass;
      body->moment += link->inertial->mass *
                      (joint_T_link * (kMmPerMetre * Eigen::Vector3d(c.x, c.y, c.z)));
      body->has_inertial = true;
    }
    // Children pushed last to first: visited in the order of the file, as a recursion would.
    for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it) {
      const urdf::JointSharedPtr& joint = *it;
      if (joint->type != urdf::Joint::FIXED) continue;
      stack.emplace_back(model.getLink(joint->child_link_name),
                         joint_T_link * ToIsometry(joint->parent_to_joint_origin_transform));
    }
  }
}

}  // namespace

RobotGeometry ParseUrdfRobot(const std::string& xml_text, const std::string& source_name,
                             const std::string& base_link, const std::string& tip_link) {
  Source source{source_name, internal::OutlineXml(xml_text)};
  const urdf::ModelInterfaceSharedPtr model = ParseModel(xml_text, source);
  const std::vector<urdf::JointConstSharedPtr> path =
      FindPath(*model, source, base_link, tip_link);

  JointChain chain;
  std::vector<double> lower, upper;
  std::vector<BodyMass> bodies;
  std::string no_inertial;  // the first moving body without any <inertial>
  // pending: the current link's frame in the last joint frame (the base for joint 1).
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
  for (const urdf::JointConstSharedPtr& joint : path) {
    const Eigen::Isometry3d origin = ToIsometry(joint->parent_to_joint_origin_transform);
    if (joint->type == urdf::Joint::FIXED) {
      pending = pending * origin;
      continue;
    }
    if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS) {
      throw source.JointError(*joint, "type",
                              "is " + JointTypeName(joint->type) + " (between '" +
                                  joint->parent_link_name + "' and '" + joint->child_link_name +
                                  "'); the chain may hold revolute, continuous and fixed "
                                  "joints only");
    }
    if (joint->mimic != nullptr) {
      throw source.JointError(*joint, "mimic",
                              "mimics joint '" + joint->mimic->joint_name +
                                  "'; every joint of the chain must move on its own",
                              "mimic");
    }
    const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
    if (!(axis.norm() > 1e-12)) {
      throw source.JointError(*joint, "axis", "the axis has no direction", "axis");
    }
    double lo = -2.0 * M_PI, hi = 2.0 * M_PI;
    if (joint->type == urdf::Joint::REVOLUTE) {
      lo = joint->limits->lower;
      hi = joint->limits->upper;
      if (!(lo < hi)) {
        std::ostringstream msg;
        msg << "the lower limit " << lo << " is not below the upper limit " << hi;
        throw source.JointError(*joint, "limit", msg.str(), "limit");
      }
    }
    // Joint frame = child link frame turned so that z is the axis: link_T_joint = R(z -> axis).
    Eigen::Isometry3d link_T_joint = Eigen::Isometry3d::Identity();
    link_T_joint.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized())
            .toRotationMatrix();
    chain.parent_T_joint.push_back(pending * origin * link_T_joint);
    chain.joint_names.push_back(joint->name);
    lower.push_back(lo);
    upper.push_back(hi);
    pending = link_T_joint.inverse();

    BodyMass body;
    AddBody(*model, model->getLink(joint->child_link_name), pending, &body);
    if (!body.has_inertial && no_inertial.empty()) no_inertial = joint->child_link_name;
    bodies.push_back(body);
  }
  if (chain.parent_T_joint.empty()) {
    throw source.Error(source.outline.Line("link", tip_link), "tip_link",
                       "no revolute or continuous joint between '" + base_link + "' and '" +
                           tip_link + "'");
  }
  chain.last_T_flange = pending;
  chain.tool_point = pending.translation();
  if (no_inertial.empty()) {
    for (const BodyMass& body : bodies) {
      LinkInertia link;
      link.mass = body.mass;
      if (body.mass > 0.0) link.com = body.moment / body.mass;
      chain.links.push_back(link);
    }
  }

  RobotGeometry geometry;
  try {
    geometry = ChainToDh(chain, model->getName().empty() ? "urdf" : model->getName());
  } catch (const std::invalid_argument& e) {
    throw source.Error(0, "", e.what());
  }
  geometry.lower = lower;
  geometry.upper = upper;
  geometry.source = "URDF " + source_name + ", robot '" + model->getName() + "', chain '" +
                    base_link + "' to '" + tip_link + "'; " +
                    (no_inertial.empty()
                         ? std::string("masses from <inertial>")
                         : "no masses (link '" + no_inertial + "' has no <inertial>)");
  return geometry;
}

RobotGeometry ReadUrdfRobot(const std::string& path, const std::string& base_link,
                            const std::string& tip_link) {
  return ParseUrdfRobot(ReadTextFile(path, kMaxTextFileBytes, "URDF file"), path, base_link,
                        tip_link);
}

}  // namespace idcal
