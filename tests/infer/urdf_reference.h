// tests/infer/urdf_reference.h — an independent forward kinematics for tests: reads joint
// origins (xyz, rpy), axes, types and mimic tags straight from the URDF XML with TinyXML and
// walks a link's chain to the root with plain 4x4 homogeneous matrices. Shares no code with
// infer/ (not urdfdom, not the loader, not forward_kinematics). Header-only: test_infer and
// test_cli both use it.
#pragma once

#include <tinyxml.h>

#include <Eigen/Core>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <map>
#include <string>
#include <vector>

namespace stickbot::test {

struct RefJoint {
  std::string name, type, parent, child, mimic;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitX();
  double multiplier = 1, offset = 0;
};

class UrdfReference {
 public:
  explicit UrdfReference(const std::string& xml);
  // World 4x4 pose of `link` for joint values by name (missing = 0; mimics follow masters);
  // the root is at `base`.
  Eigen::Matrix4d pose(const std::string& link, const std::map<std::string, double>& q,
                       const Eigen::Matrix4d& base = Eigen::Matrix4d::Identity()) const;
  std::vector<std::string> movable_in_order;  // non-mimic movable joints, document order
  std::vector<std::string> links;

 private:
  std::map<std::string, RefJoint> by_child_;
  std::map<std::string, RefJoint> by_name_;
};

std::string read_text(const std::string& path);



namespace urdf_reference_detail {

inline Eigen::Vector3d vec3(const char* s, const Eigen::Vector3d& dflt) {
  if (!s) return dflt;
  std::istringstream in(s);
  Eigen::Vector3d v;
  in >> v.x() >> v.y() >> v.z();
  return v;
}

inline Eigen::Matrix4d translation(const Eigen::Vector3d& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 3) = t;
  return m;
}

// Rotation by angle a about unit axis u (Rodrigues), as a 4x4 matrix.
inline Eigen::Matrix4d rotation(const Eigen::Vector3d& axis, double a) {
  const Eigen::Vector3d u = axis.normalized();
  Eigen::Matrix3d K;
  K << 0, -u.z(), u.y(), u.z(), 0, -u.x(), -u.y(), u.x(), 0;
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity() + std::sin(a) * K + (1 - std::cos(a)) * K * K;
  return m;
}

}  // namespace urdf_reference_detail
using namespace urdf_reference_detail;

inline std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

inline UrdfReference::UrdfReference(const std::string& xml) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) throw std::runtime_error("reference: bad XML");
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link"))
    links.push_back(l->Attribute("name"));
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    RefJoint r;
    r.name = j->Attribute("name");
    r.type = j->Attribute("type");
    r.parent = j->FirstChildElement("parent")->Attribute("link");
    r.child = j->FirstChildElement("child")->Attribute("link");
    if (const TiXmlElement* o = j->FirstChildElement("origin")) {
      r.xyz = vec3(o->Attribute("xyz"), r.xyz);
      r.rpy = vec3(o->Attribute("rpy"), r.rpy);
    }
    if (const TiXmlElement* a = j->FirstChildElement("axis")) r.axis = vec3(a->Attribute("xyz"), r.axis);
    if (const TiXmlElement* m = j->FirstChildElement("mimic")) {
      r.mimic = m->Attribute("joint");
      if (m->Attribute("multiplier")) r.multiplier = std::stod(m->Attribute("multiplier"));
      if (m->Attribute("offset")) r.offset = std::stod(m->Attribute("offset"));
    }
    const bool movable = r.type == "revolute" || r.type == "continuous" || r.type == "prismatic";
    if (movable && r.mimic.empty()) movable_in_order.push_back(r.name);
    by_child_[r.child] = r;
    by_name_[r.name] = r;
  }
}

inline Eigen::Matrix4d UrdfReference::pose(const std::string& link, const std::map<std::string, double>& q,
                                    const Eigen::Matrix4d& base) const {
  auto value = [&](const RefJoint& j) {
    const RefJoint* k = &j;
    double mult = 1, off = 0;
    while (!k->mimic.empty()) {
      off += mult * k->offset;
      mult *= k->multiplier;
      k = &by_name_.at(k->mimic);
    }
    auto it = q.find(k->name);
    return mult * (it == q.end() ? 0.0 : it->second) + off;
  };
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  std::string cur = link;
  for (auto it = by_child_.find(cur); it != by_child_.end(); it = by_child_.find(cur)) {
    const RefJoint& j = it->second;
    // URDF rpy: fixed-axis roll about x, then pitch about y, then yaw about z => Rz * Ry * Rx.
    Eigen::Matrix4d local = translation(j.xyz) * rotation(Eigen::Vector3d::UnitZ(), j.rpy.z()) *
                            rotation(Eigen::Vector3d::UnitY(), j.rpy.y()) * rotation(Eigen::Vector3d::UnitX(), j.rpy.x());
    if (j.type == "revolute" || j.type == "continuous") local = local * rotation(j.axis, value(j));
    if (j.type == "prismatic") local = local * translation(j.axis.normalized() * value(j));
    T = local * T;
    cur = j.parent;
  }
  return base * T;
}

}  // namespace stickbot::test
