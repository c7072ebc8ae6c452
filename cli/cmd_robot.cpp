// `stickbot robot info|fk`: inspect a robot (URDF path or a name from models/robots).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.h"
#include "infer/kinematics/center_of_mass.h"
#include "infer/kinematics/forward_kinematics.h"
#include "infer/retarget/auto_map.h"
#include "infer/robot/configuration_csv.h"
#include "infer/robot/robot_library.h"

namespace stickbot::cli {

namespace {

using nlohmann::json;
using namespace stickbot::infer;

json limb_json(const RobotModel& m, const Limb& l) {
  if (!l.found) return nullptr;
  json j = {{"start", m.links[l.start].name}, {"middle", m.links[l.middle].name}, {"end", m.links[l.end].name},
            {"length_m", l.length}};
  for (int k : l.links) j["joints"].push_back(m.links[k].joint_name);
  return j;
}

json robot_info(const RobotModel& m) {
  json j;
  j["name"] = m.name;
  j["source"] = m.source;
  j["dof"] = m.nq();
  j["total_mass_kg"] = m.total_mass();
  for (int i = 0; i < m.nq(); ++i) {
    const Joint& jt = m.joints[i];
    const Link& l = m.links[jt.link];
    json e = {{"index", i},
              {"name", jt.name},
              {"type", joint_type_name(jt.type)},
              {"axis", {l.axis.x(), l.axis.y(), l.axis.z()}},
              {"parent", m.links[l.parent].name},
              {"child", l.name},
              {"velocity", jt.velocity},
              {"effort", jt.effort}};
    if (jt.bounded) e["lower"] = jt.lower, e["upper"] = jt.upper;
    j["joints"].push_back(e);
  }
  j["mimic_joints"] = json::array();
  for (const auto& mj : m.mimics)
    j["mimic_joints"].push_back({{"name", mj.name}, {"master", mj.master}, {"multiplier", mj.multiplier}, {"offset", mj.offset}});
  for (const Link& l : m.links)
    j["links"].push_back({{"name", l.name}, {"parent", l.parent < 0 ? std::string() : m.links[l.parent].name},
                          {"joint", l.joint_name}, {"mass_kg", l.mass}});
  const LimbDetection lb = detect_limbs(m);
  j["limbs"] = {{"pelvis", m.links[lb.pelvis].name},
                {"torso", lb.torso < 0 ? json(nullptr) : json(m.links[lb.torso].name)},
                {"head", lb.head < 0 ? json(nullptr) : json(m.links[lb.head].name)},
                {"left_arm", limb_json(m, lb.left_arm)},
                {"right_arm", limb_json(m, lb.right_arm)},
                {"left_leg", limb_json(m, lb.left_leg)},
                {"right_leg", limb_json(m, lb.right_leg)}};
  return j;
}

void print_info_text(const json& j) {
  std::printf("robot %s (%s): %d DoF, %.3f kg\n", j["name"].get<std::string>().c_str(),
              j["source"].get<std::string>().c_str(), j["dof"].get<int>(), j["total_mass_kg"].get<double>());
  for (const auto& e : j["joints"]) {
    std::printf("  %2d %-32s %-10s", e["index"].get<int>(), e["name"].get<std::string>().c_str(),
                e["type"].get<std::string>().c_str());
    if (e.contains("lower")) std::printf(" [%9.5f, %9.5f]", e["lower"].get<double>(), e["upper"].get<double>());
    else std::printf(" %22s", "unbounded");
    std::printf(" v %7.3f  effort %7.3f\n", e["velocity"].get<double>(), e["effort"].get<double>());
  }
  for (const auto& mj : j["mimic_joints"])
    std::printf("  mimic %s = %g * %s + %g\n", mj["name"].get<std::string>().c_str(), mj["multiplier"].get<double>(),
                mj["master"].get<std::string>().c_str(), mj["offset"].get<double>());
  std::printf("limbs: %s\n", j["limbs"].dump().c_str());
}

}  // namespace

void add_robot_command(CLI::App& app) {
  auto* robot = app.add_subcommand("robot", "Inspect a robot: joints, limits, masses, limbs, forward kinematics");
  robot->require_subcommand(1);

  struct InfoOpts {
    std::string robot;
    bool json = false;
  };
  auto io = std::make_shared<InfoOpts>();
  auto* info = robot->add_subcommand("info", "Joints in order (type, axis, limits), links and masses, mimics, limbs");
  info->add_option("robot", io->robot, "URDF file or robot name (g1, g1_23dof, h1, nao, pepper)")->required();
  info->add_flag("--json", io->json, "one JSON object on stdout");
  info->callback([io] {
    const RobotModel m = load_robot(io->robot, false);
    const json j = robot_info(m);
    if (io->json) std::printf("%s\n", j.dump().c_str());
    else print_info_text(j);
  });

  struct FkOpts {
    std::string robot, q, links;
  };
  auto fo = std::make_shared<FkOpts>();
  auto* fk = robot->add_subcommand("fk", "World positions of links for each row of a joint CSV (prints: row link x y z)");
  fk->add_option("robot", fo->robot, "URDF file or robot name")->required();
  fk->add_option("--q", fo->q, "CSV with a header of joint names (missing = 0; optional root x,y,z,qx,qy,qz,qw)")->required();
  fk->add_option("--links", fo->links, "comma-separated link names")->required();
  fk->callback([fo] {
    const RobotModel m = load_robot(fo->robot, false);
    std::vector<int> links;
    std::vector<std::string> names;
    std::stringstream ss(fo->links);
    std::string n;
    while (std::getline(ss, n, ','))
      if (!n.empty()) names.push_back(n), links.push_back(m.require_link(n));
    if (links.empty()) throw std::invalid_argument("--links: expected at least one link name");
    std::vector<std::string> ignored;
    const auto rows = read_configuration_csv(fo->q, m, &ignored);
    for (const auto& c : ignored) std::cerr << "stickbot robot fk: " << fo->q << ": column '" << c << "' is not a joint of " << m.name << "; ignored\n";
    RobotData d(m);
    for (size_t r = 0; r < rows.size(); ++r) {
      forward_kinematics(m, d, rows[r].base, rows[r].q);
      for (size_t k = 0; k < links.size(); ++k) {
        const Eigen::Vector3d& p = d.link_pose[links[k]].p;
        std::printf("%zu %s %.9f %.9f %.9f\n", r, names[k].c_str(), p.x(), p.y(), p.z());
      }
    }
  });
}

}  // namespace stickbot::cli
