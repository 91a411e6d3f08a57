#include "arplace/io/urdf.hpp"

#include "arplace/base/error.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/strict_yaml.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

namespace arplace::io {
namespace {

// urdfdom reports why it refuses a file through console_bridge, a process-wide logger: while one
// file is parsed its messages are collected here instead of going to the terminal.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

urdf::ModelInterfaceSharedPtr parseModel(std::string_view xml, std::string_view source) {
  static std::mutex mutex;  // console_bridge's handler is global
  const std::lock_guard<std::mutex> lock(mutex);
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(std::string(xml));
  } catch (const std::exception& e) {
    handler.messages += (handler.messages.empty() ? "" : "; ") + std::string(e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model)
    throw InvalidInput(source, "urdf",
                       "not a URDF urdfdom can read" + (handler.messages.empty() ? "" : ": " + handler.messages));
  return model;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return t;
}

std::string linkList(const urdf::ModelInterface& model) {
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  std::vector<std::string> names;
  for (const auto& l : links) names.push_back(l->name);
  std::sort(names.begin(), names.end());
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < 12; ++i) out += (i > 0 ? ", " : "") + names[i];
  if (names.size() > 12) out += ", ... (" + std::to_string(names.size()) + " links)";
  return out;
}

}  // namespace

KinematicChain parseUrdfChain(std::string_view xml, std::string_view source, const std::string& baseLink,
                              const std::string& tipLink, const std::map<std::string, double>& fixed) {
  const urdf::ModelInterfaceSharedPtr model = parseModel(xml, source);
  if (!model->getLink(baseLink))
    throw InvalidInput(source, "link " + baseLink, "no such link (base link; the URDF has: " + linkList(*model) + ")");
  if (!model->getLink(tipLink))
    throw InvalidInput(source, "link " + tipLink, "no such link (tip link; the URDF has: " + linkList(*model) + ")");

  // The joints from the tip up to the base.
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr link = model->getLink(tipLink); link->name != baseLink;) {
    const urdf::JointConstSharedPtr joint = link->parent_joint;
    if (!joint)
      throw InvalidInput(source, "link " + tipLink,
                         "the tip link is not below the base link '" + baseLink + "' (the chain ends at the root '" +
                             link->name + "')");
    path.push_back(joint);
    link = model->getLink(joint->parent_link_name);
  }
  std::reverse(path.begin(), path.end());

  std::map<std::string, double> unused = fixed;
  KinematicChain chain;
  chain.baseLink = baseLink;
  chain.tipLink = tipLink;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed transforms since the last joint
  for (const urdf::JointConstSharedPtr& j : path) {
    const std::string field = "joint " + j->name;
    pending = pending * toIsometry(j->parent_to_joint_origin_transform);
    if (j->type == urdf::Joint::FIXED) continue;
    if (j->type == urdf::Joint::FLOATING || j->type == urdf::Joint::PLANAR || j->type == urdf::Joint::UNKNOWN)
      throw InvalidInput(source, field, "a floating, planar or unknown joint cannot be part of an arm's chain");
    const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-9) throw InvalidInput(source, field, "the axis is zero or not finite");
    ChainJoint c;
    c.name = j->name;
    c.type = j->type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
    c.axis = axis.normalized();
    c.continuous = j->type == urdf::Joint::CONTINUOUS;
    if (c.continuous) {
      c.lower = -std::numeric_limits<double>::infinity();
      c.upper = std::numeric_limits<double>::infinity();
    } else {
      if (!j->limits) throw InvalidInput(source, field, "a revolute or prismatic joint needs <limit lower upper>");
      c.lower = j->limits->lower;
      c.upper = j->limits->upper;
      if (!std::isfinite(c.lower) || !std::isfinite(c.upper) || !(c.lower <= c.upper))
        throw InvalidInput(source, field,
                           "limits [" + yaml::formatNumber(c.lower) + ", " + yaml::formatNumber(c.upper) +
                               "] are not finite and ordered");
    }
    const auto held = unused.find(j->name);
    if (held != unused.end()) {
      const double v = held->second;
      if (!std::isfinite(v) || (!c.continuous && (v < c.lower || v > c.upper)))
        throw InvalidInput(source, field,
                           "fixed at " + yaml::formatNumber(v) + ", outside its limits [" +
                               yaml::formatNumber(c.lower) + ", " + yaml::formatNumber(c.upper) + "]");
      pending = pending * (c.type == JointType::Revolute ? Eigen::Isometry3d(Eigen::AngleAxisd(v, c.axis))
                                                         : Eigen::Isometry3d(Eigen::Translation3d(v * c.axis)));
      unused.erase(held);
      continue;
    }
    if (j->mimic)
      throw InvalidInput(source, field,
                         "mimics joint '" + j->mimic->joint_name +
                             "': mimic joints are not supported on an arm's chain (hold it with fixed: {" + j->name +
                             ": value})");
    if (static_cast<int>(chain.joints.size()) >= kMaxChainJoints)
      throw InvalidInput(source, field, "more than " + std::to_string(kMaxChainJoints) + " degrees of freedom");
    c.origin = pending;
    pending = Eigen::Isometry3d::Identity();
    chain.joints.push_back(c);
  }
  chain.tip = pending;
  if (!unused.empty())
    throw InvalidInput(source, "joint " + unused.begin()->first,
                       "is held fixed but is not a movable joint between '" + baseLink + "' and '" + tipLink + "'");
  return chain;
}

namespace {

std::string originXml(const Eigen::Isometry3d& t) {
  // URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Eigen::Vector3d ypr = t.linear().eulerAngles(2, 1, 0);
  const Eigen::Vector3d p = t.translation();
  const auto n = [](double v) { return yaml::formatNumber(std::abs(v) < 1e-300 ? 0.0 : v); };
  return "<origin xyz=\"" + n(p.x()) + " " + n(p.y()) + " " + n(p.z()) + "\" rpy=\"" + n(ypr.z()) + " " + n(ypr.y()) +
         " " + n(ypr.x()) + "\"/>";
}

}  // namespace

std::string robotToUrdf(const RobotDescription& robot) {
  std::string x = "<?xml version=\"1.0\"?>\n";
  x += "<!-- " + robot.name + ": written by arplace from its DH robot file (io::robotToUrdf) -->\n";
  x += "<robot name=\"" + robot.name + "\">\n";
  x += "  <link name=\"base_link\">\n    <collision>\n      <origin xyz=\"0 0 " + yaml::formatNumber(robot.baseHeight / 2) +
       "\" rpy=\"0 0 0\"/>\n      <geometry><cylinder radius=\"" + yaml::formatNumber(robot.baseRadius) +
       "\" length=\"" + yaml::formatNumber(robot.baseHeight) + "\"/></geometry>\n    </collision>\n  </link>\n";
  for (const ArmDescription& arm : robot.arms) {
    const KinematicChain chain = chainFromDh(arm);
    std::string parent = "base_link";
    for (std::size_t i = 0; i < chain.joints.size(); ++i) {
      const ChainJoint& j = chain.joints[i];
      const std::string child = arm.name + "_link" + std::to_string(i + 1);
      x += "  <link name=\"" + child + "\"/>\n";
      x += "  <joint name=\"" + j.name + "\" type=\"revolute\">\n    <parent link=\"" + parent + "\"/>\n    <child link=\"" +
           child + "\"/>\n    " + originXml(j.origin) + "\n    <axis xyz=\"0 0 1\"/>\n    <limit lower=\"" +
           yaml::formatNumber(j.lower) + "\" upper=\"" + yaml::formatNumber(j.upper) +
           "\" effort=\"10\" velocity=\"1\"/>\n  </joint>\n";
      parent = child;
    }
    x += "  <link name=\"" + chain.tipLink + "\"/>\n";
    x += "  <joint name=\"" + arm.name + "_tool_joint\" type=\"fixed\">\n    <parent link=\"" + parent +
         "\"/>\n    <child link=\"" + chain.tipLink + "\"/>\n    " + originXml(chain.tip) + "\n  </joint>\n";
  }
  x += "</robot>\n";
  return x;
}

KinematicChain loadUrdfChain(const std::filesystem::path& path, const std::string& baseLink,
                             const std::string& tipLink, const std::map<std::string, double>& fixed) {
  return parseUrdfChain(readFile(path), path.string(), baseLink, tipLink, fixed);
}

}  // namespace arplace::io
