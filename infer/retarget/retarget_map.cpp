#include "infer/retarget/retarget_map.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace stickbot::infer {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& where, const std::string& what) {
  throw std::invalid_argument(source + ": " + where + ": " + what);
}

Eigen::Vector3d vec3(const json& j, const std::string& source, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    fail(source, where, "expected an array of 3 numbers");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

std::string str(const json& o, const char* key, const std::string& source, const std::string& where, bool required,
                const std::string& dflt = "") {
  if (!o.contains(key)) {
    if (required) fail(source, where, std::string("missing \"") + key + "\"");
    return dflt;
  }
  if (!o[key].is_string()) fail(source, where + "." + key, "expected a string");
  return o[key].get<std::string>();
}

double num(const json& o, const char* key, double dflt, const std::string& source, const std::string& where) {
  if (!o.contains(key)) return dflt;
  if (!o[key].is_number()) fail(source, where + "." + key, "expected a number");
  return o[key].get<double>();
}

bool flag(const json& o, const char* key, bool dflt, const std::string& source, const std::string& where) {
  if (!o.contains(key)) return dflt;
  if (!o[key].is_boolean()) fail(source, where + "." + key, "expected true or false");
  return o[key].get<bool>();
}

std::pair<std::string, std::string> pair_of(const json& j, const std::string& source, const std::string& where) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_string() || !j[1].is_string())
    fail(source, where, "expected [\"from_keypoint\", \"to_keypoint\"]");
  return {j[0].get<std::string>(), j[1].get<std::string>()};
}

}  // namespace

Scaling parse_scaling(const std::string& s) {
  if (s == "per_limb") return Scaling::PerLimb;
  if (s == "height") return Scaling::Height;
  if (s == "shoulder_width") return Scaling::ShoulderWidth;
  if (s == "none") return Scaling::None;
  throw std::invalid_argument("scaling '" + s + "': expected per_limb, height, shoulder_width or none");
}

const char* scaling_name(Scaling s) {
  switch (s) {
    case Scaling::PerLimb: return "per_limb";
    case Scaling::Height: return "height";
    case Scaling::ShoulderWidth: return "shoulder_width";
    case Scaling::None: return "none";
  }
  return "?";
}

std::string canonical_parent(const std::string& k) {
  static const std::map<std::string, std::string> parent = {
      {"spine", "pelvis"},        {"chest", "spine"},         {"neck", "chest"},         {"head", "neck"},
      {"head_top", "head"},       {"l_shoulder", "chest"},    {"r_shoulder", "chest"},   {"l_elbow", "l_shoulder"},
      {"r_elbow", "r_shoulder"},  {"l_wrist", "l_elbow"},     {"r_wrist", "r_elbow"},    {"l_hand", "l_wrist"},
      {"r_hand", "r_wrist"},      {"l_thumb", "l_hand"},      {"r_thumb", "r_hand"},     {"l_hip", "pelvis"},
      {"r_hip", "pelvis"},        {"l_knee", "l_hip"},        {"r_knee", "r_hip"},       {"l_ankle", "l_knee"},
      {"r_ankle", "r_knee"},      {"l_toe", "l_ankle"},       {"r_toe", "r_ankle"},
  };
  auto it = parent.find(k);
  return it == parent.end() ? std::string() : it->second;
}

RetargetMap parse_map(const json& j, const std::string& source) {
  if (!j.is_object()) fail(source, "top level", "expected a JSON object");
  RetargetMap m;
  m.source = source;
  m.robot = str(j, "robot", source, "top level", false);
  m.floating_base = flag(j, "floating_base", true, source, "top level");
  m.calibrate_feet = flag(j, "calibrate_feet", true, source, "top level");
  if (j.contains("scaling")) {
    if (!j["scaling"].is_string()) fail(source, "scaling", "expected a string");
    try {
      m.scaling = parse_scaling(j["scaling"].get<std::string>());
    } catch (const std::invalid_argument& e) {
      fail(source, "scaling", e.what());
    }
  }
  if (!j.contains("root") || !j["root"].is_object()) fail(source, "root", "expected an object {\"human\", \"link\"}");
  m.root_human = str(j["root"], "human", source, "root", true);
  m.root_link = str(j["root"], "link", source, "root", true);
  if (j["root"].contains("offset")) m.root_offset = vec3(j["root"]["offset"], source, "root.offset");
  m.root_weight = num(j["root"], "weight", 1.0, source, "root");

  if (!j.contains("positions") || !j["positions"].is_array() || j["positions"].empty())
    fail(source, "positions", "expected a non-empty array");
  for (size_t i = 0; i < j["positions"].size(); ++i) {
    const json& p = j["positions"][i];
    const std::string w = "positions[" + std::to_string(i) + "]";
    if (!p.is_object()) fail(source, w, "expected an object");
    MapPosition mp;
    mp.human = str(p, "human", source, w, true);
    mp.link = str(p, "link", source, w, true);
    mp.parent = str(p, "parent", source, w, false);
    if (p.contains("offset")) mp.offset = vec3(p["offset"], source, w + ".offset");
    mp.weight = num(p, "weight", 1.0, source, w);
    mp.optional = flag(p, "optional", false, source, w);
    mp.rigid = str(p, "rigid", source, w, false);
    if (!mp.rigid.empty() && mp.rigid != "pelvis" && mp.rigid != "chest")
      fail(source, w + ".rigid", "expected \"pelvis\" or \"chest\"");
    if (mp.weight < 0) fail(source, w + ".weight", "must be >= 0");
    m.positions.push_back(mp);
  }
  if (j.contains("directions")) {
    if (!j["directions"].is_array()) fail(source, "directions", "expected an array");
    for (size_t i = 0; i < j["directions"].size(); ++i) {
      const json& d = j["directions"][i];
      const std::string w = "directions[" + std::to_string(i) + "]";
      if (!d.is_object()) fail(source, w, "expected an object");
      MapDirection md;
      md.link = str(d, "link", source, w, true);
      md.name = str(d, "name", source, w, false, md.link);
      if (!d.contains("human")) fail(source, w, "missing \"human\"");
      std::tie(md.from, md.to) = pair_of(d["human"], source, w + ".human");
      if (d.contains("orthogonal_to")) std::tie(md.ortho_from, md.ortho_to) = pair_of(d["orthogonal_to"], source, w + ".orthogonal_to");
      md.twist = str(d, "twist", source, w, false);
      if (!d.contains("axis")) fail(source, w, "missing \"axis\" (the link-frame axis that follows the human vector)");
      md.axis = vec3(d["axis"], source, w + ".axis");
      if (md.axis.norm() < 1e-9) fail(source, w + ".axis", "must not be zero");
      md.axis.normalize();
      md.weight = num(d, "weight", 1.0, source, w);
      md.optional = flag(d, "optional", false, source, w);
      m.directions.push_back(md);
    }
  }
  if (j.contains("contacts")) {
    if (!j["contacts"].is_array()) fail(source, "contacts", "expected an array");
    for (size_t i = 0; i < j["contacts"].size(); ++i) {
      const json& c = j["contacts"][i];
      const std::string w = "contacts[" + std::to_string(i) + "]";
      if (!c.is_object()) fail(source, w, "expected an object");
      MapContact mc;
      mc.link = str(c, "link", source, w, true);
      if (!c.contains("human") || !c["human"].is_array() || c["human"].empty())
        fail(source, w + ".human", "expected an array of keypoint names");
      for (const json& h : c["human"]) {
        if (!h.is_string()) fail(source, w + ".human", "expected keypoint names");
        mc.human.push_back(h.get<std::string>());
      }
      if (!c.contains("sole") || !c["sole"].is_array() || c["sole"].empty())
        fail(source, w + ".sole", "expected an array of [x, y, z] sole corners (link frame, m)");
      for (size_t k = 0; k < c["sole"].size(); ++k)
        mc.sole.push_back(vec3(c["sole"][k], source, w + ".sole[" + std::to_string(k) + "]"));
      m.contacts.push_back(mc);
    }
  }
  if (j.contains("locked")) {
    if (!j["locked"].is_array()) fail(source, "locked", "expected an array of joint names");
    for (const json& l : j["locked"]) {
      if (!l.is_string()) fail(source, "locked", "expected joint names");
      m.locked.push_back(l.get<std::string>());
    }
  }
  if (j.contains("posture")) {
    const json& p = j["posture"];
    if (!p.is_object()) fail(source, "posture", "expected an object {\"weight\", \"joints\"}");
    m.posture_weight = num(p, "weight", m.posture_weight, source, "posture");
    if (p.contains("joints")) {
      if (!p["joints"].is_object()) fail(source, "posture.joints", "expected {\"joint\": value}");
      for (auto it = p["joints"].begin(); it != p["joints"].end(); ++it) {
        if (!it.value().is_number()) fail(source, "posture.joints." + it.key(), "expected a number");
        m.posture[it.key()] = it.value().get<double>();
      }
    }
  }
  if (j.contains("balance")) {
    const json& b = j["balance"];
    if (!b.is_object()) fail(source, "balance", "expected an object");
    m.balance = flag(b, "enabled", true, source, "balance");
    m.inscribed_circle = flag(b, "inscribed_circle", false, source, "balance");
    m.balance_margin = num(b, "margin", m.balance_margin, source, "balance");
    m.balance_weight = num(b, "weight", m.balance_weight, source, "balance");
    m.contact_height = num(b, "contact_height", m.contact_height, source, "balance");
    m.contact_speed = num(b, "contact_speed", m.contact_speed, source, "balance");
    m.touchdown_distance = num(b, "touchdown_distance", m.touchdown_distance, source, "balance");
    m.lift_debounce_s = num(b, "lift_debounce_s", m.lift_debounce_s, source, "balance");
  }
  if (j.contains("ik")) {
    const json& k = j["ik"];
    if (!k.is_object()) fail(source, "ik", "expected an object");
    m.temporal_weight = num(k, "temporal_weight", m.temporal_weight, source, "ik");
    m.damping = num(k, "damping", m.damping, source, "ik");
    m.iterations = int(num(k, "iterations", m.iterations, source, "ik"));
    if (m.iterations < 1 || m.iterations > 1000) fail(source, "ik.iterations", "expected 1..1000");
    m.base_speed = num(k, "base_speed", m.base_speed, source, "ik");
    m.base_turn_rate = num(k, "base_turn_rate", m.base_turn_rate, source, "ik");
    if (!(m.base_speed >= 0) || !(m.base_turn_rate >= 0)) fail(source, "ik", "base_speed and base_turn_rate must be >= 0 (0: unbounded)");
  }
  return m;
}

RetargetMap load_map_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument(path + ": cannot open retargeting map");
  json j;
  try {
    j = json::parse(f);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
  return parse_map(j, path);
}

void RetargetMap::bind(const RobotModel& model) {
  auto link = [&](const std::string& name, const std::string& where) {
    const int i = model.link_index(name);
    if (i < 0) fail(source, where, "'" + name + "' is not a link of robot '" + model.name + "' (" + model.source + ")");
    return i;
  };
  root_link_index = link(root_link, "root.link");
  for (size_t i = 0; i < positions.size(); ++i)
    positions[i].link_index = link(positions[i].link, "positions[" + std::to_string(i) + "].link");
  for (size_t i = 0; i < directions.size(); ++i)
    directions[i].link_index = link(directions[i].link, "directions[" + std::to_string(i) + "].link");
  for (size_t i = 0; i < contacts.size(); ++i)
    contacts[i].link_index = link(contacts[i].link, "contacts[" + std::to_string(i) + "].link");
  for (const std::string& l : locked)
    if (model.joint_index(l) < 0) fail(source, "locked", "'" + l + "' is not an independent joint of robot '" + model.name + "'");
  for (const auto& [name, v] : posture)
    if (model.joint_index(name) < 0) fail(source, "posture.joints", "'" + name + "' is not a joint of robot '" + model.name + "'");
  if (floating_base != model.floating_base)
    fail(source, "floating_base", "the robot was loaded with a different base type than the map asks");
}

nlohmann::json RetargetMap::to_json() const {
  json j;
  j["robot"] = robot;
  j["floating_base"] = floating_base;
  j["calibrate_feet"] = calibrate_feet;
  j["scaling"] = scaling_name(scaling);
  j["root"] = {{"human", root_human}, {"link", root_link}, {"offset", {root_offset.x(), root_offset.y(), root_offset.z()}},
               {"weight", root_weight}};
  for (const auto& p : positions) {
    json e = {{"human", p.human}, {"link", p.link}, {"offset", {p.offset.x(), p.offset.y(), p.offset.z()}}, {"weight", p.weight}};
    if (!p.parent.empty()) e["parent"] = p.parent;
    if (p.optional) e["optional"] = true;
    if (!p.rigid.empty()) e["rigid"] = p.rigid;
    j["positions"].push_back(e);
  }
  for (const auto& d : directions) {
    json e = {{"name", d.name}, {"link", d.link}, {"human", {d.from, d.to}}, {"axis", {d.axis.x(), d.axis.y(), d.axis.z()}},
              {"weight", d.weight}};
    if (!d.ortho_from.empty()) e["orthogonal_to"] = {d.ortho_from, d.ortho_to};
    if (!d.twist.empty()) e["twist"] = d.twist;
    if (d.optional) e["optional"] = true;
    j["directions"].push_back(e);
  }
  for (const auto& c : contacts) {
    json e = {{"link", c.link}, {"human", c.human}};
    for (const auto& s : c.sole) e["sole"].push_back({s.x(), s.y(), s.z()});
    j["contacts"].push_back(e);
  }
  j["locked"] = locked;
  j["posture"] = {{"weight", posture_weight}, {"joints", posture}};
  j["balance"] = {{"enabled", balance}, {"inscribed_circle", inscribed_circle}, {"margin", balance_margin}, {"weight", balance_weight},
                  {"contact_height", contact_height}, {"contact_speed", contact_speed}, {"touchdown_distance", touchdown_distance},
                  {"lift_debounce_s", lift_debounce_s}};
  j["ik"] = {{"temporal_weight", temporal_weight}, {"damping", damping}, {"iterations", iterations},
             {"base_speed", base_speed}, {"base_turn_rate", base_turn_rate}};
  return j;
}

}  // namespace stickbot::infer
