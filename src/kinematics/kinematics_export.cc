#include "idcal/kinematics/kinematics_export.h"

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "idcal/core/hash.h"

namespace idcal {
namespace {

constexpr double kMmPerMetre = 1000.0;
const char* const kUrJointNames[6] = {"shoulder", "upper_arm", "forearm",
                                      "wrist_1",  "wrist_2",   "wrist_3"};
const char* const kUrKeys[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

// %.17g round-trips every double; -0 is printed as 0.
std::string Num(double v) {
  if (v == 0.0) v = 0.0;
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// Strict number parsing: the whole string, finite.
double ParseNumber(const std::string& text, const std::string& what) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    throw std::invalid_argument(what + ": not a finite number: '" + text + "'");
  }
  return v;
}

// R = Rz(yaw) * Ry(pitch) * Rx(roll)  ->  (roll, pitch, yaw).
// yaw = atan2(R10, R00); then M = Rz(-yaw) * R = Ry(pitch) * Rx(roll), i.e.
//   M = [ cp  sp*sr  sp*cr ;  0  cr  -sr ;  -sp  cp*sr  cp*cr ],
// so roll = atan2(-M12, M11) and pitch = atan2(-M20, M00). Reading roll from the middle row keeps
// full precision near pitch = +-pi/2, where yaw is arbitrary and roll absorbs the rest.
Eigen::Vector3d RotationToRpy(const Eigen::Matrix3d& r) {
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  const Eigen::Matrix3d m =
      Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r;
  const double roll = std::atan2(-m(1, 2), m(1, 1));
  const double pitch = std::atan2(-m(2, 0), m(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw);
}

Eigen::Matrix3d RpyToRotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// (x, y, z) [m] and (roll, pitch, yaw) [rad] of a transform given in mm.
void ToXyzRpy(const Eigen::Isometry3d& t, Eigen::Vector3d* xyz_m, Eigen::Vector3d* rpy) {
  *xyz_m = t.translation() / kMmPerMetre;
  *rpy = RotationToRpy(t.linear());
}

Eigen::Isometry3d FromXyzRpy(const Eigen::Vector3d& xyz_m, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = RpyToRotation(rpy(0), rpy(1), rpy(2));
  t.translation() = xyz_m * kMmPerMetre;
  return t;
}

std::string Triple(const Eigen::Vector3d& v) {
  return Num(v(0)) + " " + Num(v(1)) + " " + Num(v(2));
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// ---- URDF parsing helpers ----

// The value of attribute `name` in the tag text `tag` (from '<' to '>').
std::string Attribute(const std::string& tag, const std::string& name, const std::string& where) {
  const std::string key = " " + name + "=\"";
  const size_t at = tag.find(key);
  if (at == std::string::npos) {
    throw std::invalid_argument("URDF " + where + ": missing attribute '" + name + "'");
  }
  const size_t begin = at + key.size();
  const size_t end = tag.find('"', begin);
  if (end == std::string::npos) {
    throw std::invalid_argument("URDF " + where + ": unterminated attribute '" + name + "'");
  }
  return tag.substr(begin, end - begin);
}

// The text of the first element <NAME .../> inside `body`, or "" if there is none.
std::string FindTag(const std::string& body, const std::string& name) {
  const size_t at = body.find("<" + name + " ");
  if (at == std::string::npos) return "";
  const size_t end = body.find('>', at);
  if (end == std::string::npos) throw std::invalid_argument("URDF: unterminated <" + name + ">");
  return body.substr(at, end - at + 1);
}

Eigen::Vector3d ParseTriple(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  std::string part[3], extra;
  if (!(in >> part[0] >> part[1] >> part[2]) || (in >> extra)) {
    throw std::invalid_argument(where + ": expected three numbers, got '" + text + "'");
  }
  return Eigen::Vector3d(ParseNumber(part[0], where), ParseNumber(part[1], where),
                         ParseNumber(part[2], where));
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

std::string ExportUrdf(const JointChain& chain, const std::string& robot_name,
                       const std::vector<double>& lower, const std::vector<double>& upper) {
  const int n = chain.NumJoints();
  if (n < 1) throw std::invalid_argument("ExportUrdf: the chain has no joints");
  const auto link = [](int i) {
    return i == 0 ? std::string("base_link") : "link_" + std::to_string(i);
  };
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<!-- Calibrated kinematics exported by idcal. Lengths in metres, angles in radians;\n"
      << "     rpy = fixed-axis roll-pitch-yaw, R = Rz(yaw) * Ry(pitch) * Rx(roll).\n"
      << "     Joint limits are the robot file's; effort and velocity limits are placeholders. -->\n"
      << "<robot name=\"" << XmlEscape(robot_name) << "\">\n";
  for (int i = 0; i <= n; ++i) out << "  <link name=\"" << link(i) << "\"/>\n";
  out << "  <link name=\"tool0\"/>\n";
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d xyz, rpy;
    ToXyzRpy(chain.parent_T_joint[i], &xyz, &rpy);
    const std::string name = i < static_cast<int>(chain.joint_names.size()) && !chain.joint_names[i].empty()
                                 ? chain.joint_names[i]
                                 : "joint_" + std::to_string(i + 1);
    out << "  <joint name=\"" << XmlEscape(name) << "\" type=\"revolute\">\n"
        << "    <parent link=\"" << link(i) << "\"/>\n"
        << "    <child link=\"" << link(i + 1) << "\"/>\n"
        << "    <origin xyz=\"" << Triple(xyz) << "\" rpy=\"" << Triple(rpy) << "\"/>\n"
        << "    <axis xyz=\"0 0 1\"/>\n"
        << "    <limit lower=\""
        << Num(i < static_cast<int>(lower.size()) ? lower[i] : -2.0 * M_PI) << "\" upper=\""
        << Num(i < static_cast<int>(upper.size()) ? upper[i] : 2.0 * M_PI)
        << "\" effort=\"1000\" velocity=\"3.14\"/>\n"
        << "  </joint>\n";
  }
  out << "  <joint name=\"tool0_joint\" type=\"fixed\">\n"
      << "    <parent link=\"" << link(n) << "\"/>\n"
      << "    <child link=\"tool0\"/>\n"
      << "    <origin xyz=\"" << Triple(chain.tool_point / kMmPerMetre) << "\" rpy=\"0 0 0\"/>\n"
      << "  </joint>\n"
      << "</robot>\n";
  return out.str();
}

JointChain ParseUrdfChain(const std::string& urdf) {
  if (urdf.find("<robot ") == std::string::npos) {
    throw std::invalid_argument("URDF: no <robot> element");
  }
  JointChain chain;
  std::string last_child;
  bool have_tool = false;
  size_t pos = 0;
  while ((pos = urdf.find("<joint ", pos)) != std::string::npos) {
    const size_t end = urdf.find("</joint>", pos);
    if (end == std::string::npos) throw std::invalid_argument("URDF: unterminated <joint>");
    const std::string body = urdf.substr(pos, end - pos);
    pos = end;
    const std::string head = body.substr(0, body.find('>') + 1);
    const std::string name = Attribute(head, "name", "joint");
    const std::string where = "joint '" + name + "'";
    const std::string type = Attribute(head, "type", where);
    const std::string parent = Attribute(FindTag(body, "parent"), "link", where + " <parent>");
    const std::string child = Attribute(FindTag(body, "child"), "link", where + " <child>");
    const std::string origin = FindTag(body, "origin");
    const Eigen::Vector3d xyz = ParseTriple(Attribute(origin, "xyz", where), where + " xyz");
    const Eigen::Vector3d rpy = ParseTriple(Attribute(origin, "rpy", where), where + " rpy");
    if (have_tool) throw std::invalid_argument("URDF: " + where + " follows the tool0 joint");
    if (!last_child.empty() && parent != last_child) {
      throw std::invalid_argument("URDF: " + where + " has parent '" + parent + "', expected '" +
                                  last_child + "' (joints must form one chain, in order)");
    }
    last_child = child;
    if (type == "revolute") {
      const std::string axis = Attribute(FindTag(body, "axis"), "xyz", where + " <axis>");
      if (ParseTriple(axis, where + " axis") != Eigen::Vector3d::UnitZ()) {
        throw std::invalid_argument("URDF: " + where + " axis must be \"0 0 1\", got \"" + axis +
                                    "\"");
      }
      chain.parent_T_joint.push_back(FromXyzRpy(xyz, rpy));
      chain.joint_names.push_back(name);
    } else if (type == "fixed" && child == "tool0") {
      if (rpy != Eigen::Vector3d::Zero()) {
        throw std::invalid_argument("URDF: the tool0 joint must have rpy=\"0 0 0\"");
      }
      chain.tool_point = xyz * kMmPerMetre;
      have_tool = true;
    } else {
      throw std::invalid_argument("URDF: unexpected " + where + " of type '" + type + "'");
    }
  }
  if (chain.parent_T_joint.empty()) throw std::invalid_argument("URDF: no revolute joints");
  if (!have_tool) throw std::invalid_argument("URDF: no fixed joint to a tool0 link");
  return chain;
}

std::string ExportUrYaml(const JointChain& chain) {
  if (chain.NumJoints() != 6) {
    throw std::invalid_argument("ur-yaml export needs a 6-joint chain, got " +
                                std::to_string(chain.NumJoints()) + " joints");
  }
  std::ostringstream out;
  // FNV-1a (64 bit) over the printed numbers, each followed by a space.
  Fnv1a64 hash;
  out << "# Calibrated kinematics exported by idcal for the Universal Robots ROS driver.\n"
      << "# Metres and radians; rpy: R = Rz(yaw) * Ry(pitch) * Rx(roll).\n"
      << "# Tool point in the wrist_3 (flange) frame [m] (not part of this format): "
      << Triple(chain.tool_point / kMmPerMetre) << "\n"
      << "kinematics:\n";
  for (int i = 0; i < 6; ++i) {
    Eigen::Vector3d xyz, rpy;
    ToXyzRpy(chain.parent_T_joint[i], &xyz, &rpy);
    const double values[6] = {xyz(0), xyz(1), xyz(2), rpy(0), rpy(1), rpy(2)};
    out << "  " << kUrJointNames[i] << ":\n";
    for (int k = 0; k < 6; ++k) {
      const std::string v = Num(values[k]);
      hash.Update(v + " ");
      out << "    " << kUrKeys[k] << ": " << v << "\n";
    }
  }
  out << "  hash: calib_idcal_" << hash.Hex() << "\n";
  return out.str();
}

JointChain ParseUrYaml(const std::string& yaml, const Eigen::Vector3d& tool_point) {
  std::map<std::string, std::map<std::string, double>> entries;
  std::istringstream in(yaml);
  std::string raw, current;
  bool in_kinematics = false;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    const std::string line = Trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::string where = "UR yaml line " + std::to_string(line_no);
    const size_t indent = raw.find_first_not_of(' ');
    const size_t colon = line.find(':');
    if (colon == std::string::npos) throw std::invalid_argument(where + ": expected 'key: value'");
    const std::string key = Trim(line.substr(0, colon));
    const std::string value = Trim(line.substr(colon + 1));
    if (indent == 0) {
      if (key != "kinematics" || !value.empty() || in_kinematics) {
        throw std::invalid_argument(where + ": unexpected '" + line + "'");
      }
      in_kinematics = true;
    } else if (indent == 2 && in_kinematics) {
      current.clear();
      if (key == "hash") continue;
      bool known = false;
      for (const char* name : kUrJointNames) known = known || key == name;
      if (!known || !value.empty() || entries.count(key) > 0) {
        throw std::invalid_argument(where + ": unexpected or repeated entry '" + key + "'");
      }
      current = key;
      entries[key];
    } else if (indent == 4 && !current.empty()) {
      bool known = false;
      for (const char* name : kUrKeys) known = known || key == name;
      if (!known || entries[current].count(key) > 0) {
        throw std::invalid_argument(where + ": unexpected or repeated key '" + key + "'");
      }
      entries[current][key] = ParseNumber(value, where);
    } else {
      throw std::invalid_argument(where + ": unexpected '" + line + "'");
    }
  }
  JointChain chain;
  for (const char* name : kUrJointNames) {
    const auto it = entries.find(name);
    if (it == entries.end()) {
      throw std::invalid_argument(std::string("UR yaml: missing entry '") + name + "'");
    }
    double v[6];
    for (int k = 0; k < 6; ++k) {
      const auto kv = it->second.find(kUrKeys[k]);
      if (kv == it->second.end()) {
        throw std::invalid_argument(std::string("UR yaml: entry '") + name + "' has no '" +
                                    kUrKeys[k] + "'");
      }
      v[k] = kv->second;
    }
    chain.parent_T_joint.push_back(
        FromXyzRpy(Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5])));
    chain.joint_names.push_back(name);
  }
  chain.tool_point = tool_point;
  return chain;
}

std::string ExportDhTable(const KinematicModel& model, const Eigen::VectorXd& params) {
  const bool mdh = model.Name() == "mdh";
  if (model.Name() != "dh" && !mdh) {
    throw std::invalid_argument("dh-table export needs a dh or mdh model; use urdf or ur-yaml");
  }
  if (params.size() != model.NumParameters()) {
    throw std::invalid_argument("ExportDhTable: expected " +
                                std::to_string(model.NumParameters()) + " parameters, got " +
                                std::to_string(params.size()));
  }
  // Value of parameter `name`, or "-" when the model does not have it.
  const auto value = [&](const std::string& name) {
    const int k = model.FindParameter(name);
    return k < 0 ? std::string("-") : Num(params(k));
  };
  std::ostringstream out;
  out << "# " << model.Name() << " parameters of " << model.RobotName() << "\n\n"
      << "Lengths in mm, angles in rad. Link transforms:\n\n";
  if (mdh) {
    out << "    i-1_T_i = Rz(q_i + theta_i) * Tx(a_i) * Tz(d_i) * Rx(alpha_i)\n"
        << "    i-1_T_i = Rz(q_i + theta_i) * Tx(a_i) * Rx(alpha_i) * Ry(beta_i)"
        << "   (links with beta: axis parallel to the next)\n\n"
        << "| joint | theta | d | a | alpha | beta |\n|---|---|---|---|---|---|\n";
  } else {
    out << "    i-1_T_i = Rz(q_i + theta_i) * Tz(d_i) * Tx(a_i) * Rx(alpha_i)\n\n"
        << "| joint | theta | d | a | alpha |\n|---|---|---|---|---|\n";
  }
  for (int i = 1; i <= model.NumJoints(); ++i) {
    const std::string j = std::to_string(i);
    out << "| " << i << " | " << value("theta" + j) << " | " << value("d" + j) << " | "
        << value("a" + j) << " | " << value("alpha" + j) << " |";
    if (mdh) out << " " << value("beta" + j) << " |";
    out << "\n";
  }
  out << "\nBase correction: base_T_robot = Trans(tx, ty, tz) * Rz(rz) * Ry(ry) * Rx(rx)\n\n"
      << "| tx | ty | tz | rx | ry | rz |\n|---|---|---|---|---|---|\n"
      << "| " << value("base_tx") << " | " << value("base_ty") << " | " << value("base_tz")
      << " | " << value("base_rx") << " | " << value("base_ry") << " | " << value("base_rz")
      << " |\n\n"
      << "Tool point in the last link frame:\n\n"
      << "| x | y | z |\n|---|---|---|\n"
      << "| " << value("tool_x") << " | " << value("tool_y") << " | " << value("tool_z") << " |\n";
  return out.str();
}

}  // namespace idcal
