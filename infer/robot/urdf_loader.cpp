#include "infer/robot/urdf_loader.h"

#include <tinyxml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <urdf_parser/urdf_parser.h>

namespace stickbot::infer {

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::invalid_argument(source + ": " + what);
}

Pose to_pose(const urdf::Pose& u) {
  Pose p;
  const Eigen::Quaterniond q(u.rotation.w, u.rotation.x, u.rotation.y, u.rotation.z);
  p.R = q.normalized().toRotationMatrix();
  p.p = Eigen::Vector3d(u.position.x, u.position.y, u.position.z);
  return p;
}

// Joint names in document order, plus a well-formedness check with line numbers.
std::vector<std::string> joint_document_order(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    std::ostringstream m;
    m << "malformed XML at line " << doc.ErrorRow() << ", column " << doc.ErrorCol() << ": " << doc.ErrorDesc();
    fail(source, m.str());
  }
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) fail(source, "no <robot> element (expected a URDF file)");
  std::vector<std::string> order;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* n = j->Attribute("name");
    if (n) order.emplace_back(n);
  }
  return order;
}

bool movable(int urdf_type) {
  return urdf_type == urdf::Joint::REVOLUTE || urdf_type == urdf::Joint::CONTINUOUS ||
         urdf_type == urdf::Joint::PRISMATIC;
}

}  // namespace

RobotModel load_urdf_string(const std::string& xml, const std::string& source, const LoadOptions& options) {
  const std::vector<std::string> order = joint_document_order(xml, source);
  urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(xml);
  if (!u) fail(source, "urdfdom rejected the URDF (see its message above: missing link, bad joint or cycle)");
  if (!u->getRoot()) fail(source, "URDF has no root link");

  RobotModel m;
  m.name = u->getName();
  m.source = source;
  m.floating_base = options.floating_base;

  // q order: independent movable joints in document order.
  std::map<std::string, int> q_of;
  for (const std::string& n : order) {
    urdf::JointConstSharedPtr j = u->getJoint(n);
    if (j && j->mimic && !u->getJoint(j->mimic->joint_name))
      fail(source, "joint '" + n + "' mimics '" + j->mimic->joint_name + "', which is not a joint of this URDF");
  }
  for (const std::string& n : order) {
    urdf::JointConstSharedPtr j = u->getJoint(n);
    if (!j || !movable(j->type) || j->mimic) continue;
    Joint jt;
    jt.name = n;
    jt.type = j->type == urdf::Joint::PRISMATIC    ? JointType::Prismatic
              : j->type == urdf::Joint::CONTINUOUS ? JointType::Continuous
                                                   : JointType::Revolute;
    jt.bounded = j->type != urdf::Joint::CONTINUOUS && j->limits;
    if (j->limits) {
      jt.lower = j->limits->lower;
      jt.upper = j->limits->upper;
      jt.velocity = j->limits->velocity;
      jt.effort = j->limits->effort;
      if (jt.bounded && !(jt.lower <= jt.upper))
        fail(source, "joint '" + n + "' has lower limit above upper limit");
    }
    q_of[n] = int(m.joints.size());
    m.joints.push_back(jt);
  }
  if (m.joints.empty()) fail(source, "URDF has no movable joints (expected revolute, continuous or prismatic)");

  // Resolve mimic chains to an independent master.
  auto resolve_mimic = [&](urdf::JointConstSharedPtr j, double& mult, double& off) -> int {
    mult = 1;
    off = 0;
    for (int depth = 0; depth < 64; ++depth) {
      if (!j->mimic) {
        auto it = q_of.find(j->name);
        return it == q_of.end() ? -1 : it->second;
      }
      off += mult * j->mimic->offset;  // value = mult * master + off, composed down the chain
      mult *= j->mimic->multiplier;
      urdf::JointConstSharedPtr master = u->getJoint(j->mimic->joint_name);
      if (!master || !movable(master->type))
        fail(source, "joint '" + j->name + "' mimics '" + j->mimic->joint_name + "', which is not a movable joint");
      j = master;
    }
    fail(source, "mimic joints form a cycle");
  };

  // Breadth-first over the tree: parents before children.
  std::vector<urdf::LinkConstSharedPtr> queue{u->getRoot()};
  std::vector<int> parent_of{-1};
  for (size_t k = 0; k < queue.size(); ++k) {
    const urdf::LinkConstSharedPtr& ul = queue[k];
    Link l;
    l.name = ul->name;
    l.parent = parent_of[k];
    if (ul->inertial) {
      const Pose ip = to_pose(ul->inertial->origin);
      l.mass = ul->inertial->mass;
      l.com = ip.p;
      Eigen::Matrix3d I;
      const auto& in = *ul->inertial;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      l.inertia = ip.R * I * ip.R.transpose();
      if (!(l.mass >= 0) || !std::isfinite(l.mass)) fail(source, "link '" + l.name + "' has a bad mass");
    }
    if (urdf::JointConstSharedPtr j = ul->parent_joint) {
      l.joint_name = j->name;
      l.origin = to_pose(j->parent_to_joint_origin_transform);
      l.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
      switch (j->type) {
        case urdf::Joint::FIXED: l.type = JointType::Fixed; break;
        case urdf::Joint::REVOLUTE: l.type = JointType::Revolute; break;
        case urdf::Joint::CONTINUOUS: l.type = JointType::Continuous; break;
        case urdf::Joint::PRISMATIC: l.type = JointType::Prismatic; break;
        default: fail(source, "joint '" + j->name + "' has an unsupported type (floating/planar inside the tree)");
      }
      if (l.type != JointType::Fixed) {
        if (l.axis.norm() < 1e-12) fail(source, "joint '" + j->name + "' has a zero axis");
        l.axis.normalize();
        if (j->mimic) {
          l.mimic = true;
          l.q_index = resolve_mimic(j, l.multiplier, l.offset);
          if (l.q_index < 0) fail(source, "joint '" + j->name + "' mimics an unknown joint");
          m.mimics.push_back({j->name, m.joints[l.q_index].name, l.multiplier, l.offset});
        } else {
          l.q_index = q_of.at(j->name);
          m.joints[l.q_index].link = int(m.links.size());
        }
      }
    }
    const int me = int(m.links.size());
    m.links.push_back(l);
    for (const urdf::LinkSharedPtr& c : ul->child_links) {
      queue.push_back(c);
      parent_of.push_back(me);
    }
  }
  m.finalize();
  return m;
}

RobotModel load_urdf_file(const std::string& path, const LoadOptions& options) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::invalid_argument(path + ": cannot open URDF file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return load_urdf_string(ss.str(), path, options);
}

}  // namespace stickbot::infer
