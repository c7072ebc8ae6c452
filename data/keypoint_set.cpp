#include "data/keypoint_set.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "data/error.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace stickbot::data {

const std::array<const char*, kLimbs> kLimbNames = {"upperarm_l", "upperarm_r", "forearm_l", "forearm_r",
                                                     "thigh_l",    "thigh_r",    "shank_l",   "shank_r"};

int KeypointSet::find(const std::string& n) const {
  for (int i = 0; i < size(); ++i)
    if (keypoints[i].name == n) return i;
  return -1;
}

std::vector<std::string> KeypointSet::names() const {
  std::vector<std::string> v;
  for (const auto& k : keypoints) v.push_back(k.name);
  return v;
}

const LandmarkRule* SkeletonMap::find(const std::string& l) const {
  for (const auto& [n, r] : landmarks)
    if (n == l) return &r;
  return nullptr;
}

std::string models_dir() {
  if (const char* e = std::getenv("STICKBOT_MODELS")) return e;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (fs::path d = exe.parent_path(); !d.empty() && d != d.root_path(); d = d.parent_path())
      if (fs::is_directory(d / "models" / "keypoints")) return (d / "models").string();
  }
#ifdef STICKBOT_SOURCE_MODELS
  return STICKBOT_SOURCE_MODELS;
#else
  return "models";
#endif
}

std::string find_model_file(const std::string& name, const std::string& subdir) {
  const bool is_path = name.find('/') != std::string::npos || (name.size() > 5 && name.substr(name.size() - 5) == ".json");
  const std::string path = is_path ? name : models_dir() + "/" + subdir + "/" + name + ".json";
  if (!fs::is_regular_file(path)) {
    std::string avail;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(models_dir() + "/" + subdir, ec))
      if (e.path().extension() == ".json") avail += (avail.empty() ? "" : ", ") + e.path().stem().string();
    fail("cannot find " + subdir + " '" + name + "' (" + path + ")" + (avail.empty() ? "" : "; available: " + avail));
  }
  return path;
}

namespace {

json parse_json(const std::string& source, const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    fail(source + ": byte " + std::to_string(e.byte) + ": expected valid JSON: " + e.what());
  }
}

std::string get_string(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_string()) fail(where + ": expected a string \"" + key + "\"");
  return j[key].get<std::string>();
}

}  // namespace

KeypointSet parse_keypoint_set(const std::string& source, const std::string& text) {
  const json j = parse_json(source, text);
  KeypointSet s;
  s.name = get_string(j, "name", source);
  if (j.contains("description") && j["description"].is_string()) s.description = j["description"];
  if (!j.contains("keypoints") || !j["keypoints"].is_array() || j["keypoints"].empty())
    fail(source + ": expected a non-empty array \"keypoints\"");
  for (const auto& k : j["keypoints"]) {
    Keypoint kp;
    kp.name = get_string(k, "name", source + ": keypoint");
    kp.landmark = k.contains("landmark") ? get_string(k, "landmark", source + ": keypoint " + kp.name) : kp.name;
    if (k.contains("index")) kp.index = k["index"].get<int>();
    if (s.find(kp.name) >= 0) fail(source + ": keypoint '" + kp.name + "' repeats");
    s.keypoints.push_back(kp);
  }
  auto idx = [&](const std::string& n, const std::string& what) {
    const int i = s.find(n);
    if (i < 0) fail(source + ": " + what + " names unknown keypoint '" + n + "'");
    return i;
  };
  if (j.contains("edges"))
    for (const auto& e : j["edges"]) {
      if (!e.is_array() || e.size() != 2) fail(source + ": expected edges as [from, to] pairs");
      s.edges.push_back({idx(e[0], "an edge"), idx(e[1], "an edge")});
    }
  s.mirror.resize(s.keypoints.size());
  for (int i = 0; i < s.size(); ++i) s.mirror[i] = i;
  if (j.contains("mirror"))
    for (const auto& [a, b] : j["mirror"].items()) {
      const int ia = idx(a, "mirror"), ib = idx(b.get<std::string>(), "mirror");
      s.mirror[ia] = ib;
      s.mirror[ib] = ia;
    }
  if (j.contains("frame")) {
    const json& f = j["frame"];
    if (f.contains("origin")) s.origin = idx(get_string(f, "origin", source + ": frame"), "frame.origin");
    s.left_hip = idx(get_string(f, "left", source + ": frame"), "frame.left");
    s.right_hip = idx(get_string(f, "right", source + ": frame"), "frame.right");
  }
  return s;
}

SkeletonMap parse_map(const std::string& source, const std::string& text) {
  const json j = parse_json(source, text);
  SkeletonMap m;
  m.source_file = source;
  m.name = get_string(j, "name", source);
  if (j.contains("description") && j["description"].is_string()) m.description = j["description"];
  if (!j.contains("landmarks") || !j["landmarks"].is_object()) fail(source + ": expected an object \"landmarks\"");
  for (const auto& [name, r] : j["landmarks"].items()) {
    const std::string where = source + ": landmark " + name;
    LandmarkRule rule;
    if (r.contains("joint")) {
      rule.sources = {get_string(r, "joint", where)};
      rule.weights = {1.0};
      if (r.contains("offset")) {
        if (!r["offset"].is_array() || r["offset"].size() != 3) fail(where + ": expected \"offset\": [x, y, z] in metres");
        rule.offset_joint = rule.sources[0];
        for (int i = 0; i < 3; ++i) rule.offset[i] = r["offset"][i].get<double>();
      }
    } else if (r.contains("between")) {
      if (!r["between"].is_array() || r["between"].size() != 2) fail(where + ": expected \"between\": [A, B]");
      const double t = r.value("t", 0.5);
      rule.sources = {r["between"][0].get<std::string>(), r["between"][1].get<std::string>()};
      rule.weights = {1 - t, t};
    } else if (r.contains("mean")) {
      if (!r["mean"].is_array() || r["mean"].empty()) fail(where + ": expected \"mean\": [A, B, ...]");
      for (const auto& n : r["mean"]) rule.sources.push_back(n.get<std::string>());
      rule.weights.assign(rule.sources.size(), 1.0 / double(rule.sources.size()));
    } else {
      fail(where + ": expected \"joint\", \"between\" or \"mean\"");
    }
    m.landmarks.push_back({name, rule});
  }
  if (j.contains("limbs")) {
    m.has_limbs = true;
    for (int l = 0; l < kLimbs; ++l) {
      const std::string where = source + ": limbs." + kLimbNames[l];
      if (!j["limbs"].contains(kLimbNames[l])) fail(source + ": expected limb \"" + kLimbNames[l] + "\" in \"limbs\"");
      const json& r = j["limbs"][kLimbNames[l]];
      LimbRule& lr = m.limbs[l];
      lr.segment = get_string(r, "segment", where);
      lr.parent = get_string(r, "parent", where);
      lr.from = get_string(r, "from", where);
      lr.to = get_string(r, "to", where);
      if (r.contains("reference")) {
        const json& ref = r["reference"];
        if (!ref.contains("axis") || !ref["axis"].is_array() || ref["axis"].size() != 3 || !ref.contains("angle_deg"))
          fail(where + ": expected \"reference\": {\"axis\": [x, y, z], \"angle_deg\": a}");
        for (int i = 0; i < 3; ++i) lr.reference_axis[i] = ref["axis"][i].get<double>();
        if (lr.reference_axis.norm() < 1e-9) fail(where + ": reference axis must not be zero");
        lr.reference_axis.normalize();
        lr.reference_angle = ref["angle_deg"].get<double>() * 3.14159265358979323846 / 180;
      }
    }
  }
  if (j.contains("lateral")) {
    m.lateral_from = get_string(j["lateral"], "from", source + ": lateral");
    m.lateral_to = get_string(j["lateral"], "to", source + ": lateral");
  }
  return m;
}

KeypointSet load_keypoint_set(const std::string& name) {
  const std::string path = find_model_file(name, "keypoints");
  return parse_keypoint_set(path, read_file(path));
}

SkeletonMap load_map(const std::string& name) {
  if (name == "none") {
    SkeletonMap m;
    m.name = "none";
    m.identity = true;
    return m;
  }
  const std::string path = find_model_file(name, "maps");
  return parse_map(path, read_file(path));
}

namespace {

template <class Lookup>
std::vector<KeypointRule> resolve(const KeypointSet& set, const SkeletonMap& map, Lookup&& lookup, bool allow_offsets) {
  std::vector<KeypointRule> rules;
  for (const auto& kp : set.keypoints) {
    KeypointRule r;
    if (map.identity) {
      r.src = {lookup(kp.name, "keypoint " + kp.name + " (--map none: labels must be the keypoint names)")};
      r.w = {1.0};
    } else {
      const LandmarkRule* lr = map.find(kp.landmark);
      if (!lr) {
        std::string avail;
        for (const auto& [n, _] : map.landmarks) avail += (avail.empty() ? "" : ", ") + n;
        fail(map.source_file + ": no landmark '" + kp.landmark + "' for keypoint " + kp.name + " of " + set.name +
             "; the map defines: " + avail);
      }
      const std::string where = map.source_file + " (landmark " + kp.landmark + ")";
      for (size_t i = 0; i < lr->sources.size(); ++i) {
        r.src.push_back(lookup(lr->sources[i], where));
        r.w.push_back(lr->weights[i]);
      }
      if (!lr->offset_joint.empty()) {
        if (!allow_offsets) fail(where + ": offsets need a skeleton; marker tables have no joint frames");
        r.offset_joint = lookup(lr->offset_joint, where);
        r.offset = lr->offset;
      }
    }
    rules.push_back(r);
  }
  return rules;
}

}  // namespace

std::vector<KeypointRule> resolve_keypoints(const KeypointSet& set, const SkeletonMap& map, const Skeleton& skel) {
  return resolve(set, map, [&](const std::string& n, const std::string& where) { return skel.require(n, where); }, true);
}

std::vector<KeypointRule> resolve_keypoints(const KeypointSet& set, const SkeletonMap& map, const MarkerTable& m) {
  return resolve(
      set, map,
      [&](const std::string& n, const std::string& where) {
        const int i = m.find(n);
        if (i >= 0) return i;
        std::string list;
        for (const auto& l : m.labels) list += (list.empty() ? "" : ", ") + l;
        fail("unknown marker '" + n + "' in " + where + "; " + m.source + " has: " + list);
      },
      false);
}

void keypoints_from_poses(const Poses& p, const std::vector<KeypointRule>& rules, std::vector<Eigen::Vector3d>& out) {
  const size_t K = rules.size();
  out.resize(size_t(p.frames) * K);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < p.frames; ++t)
    for (size_t k = 0; k < K; ++k) {
      const KeypointRule& r = rules[k];
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      for (size_t i = 0; i < r.src.size(); ++i) v += r.w[i] * p.pos(t, r.src[i]);
      if (r.offset_joint >= 0) v += p.rot(t, r.offset_joint) * r.offset;
      out[size_t(t) * K + k] = v;
    }
}

void keypoints_from_markers(const MarkerTable& m, const std::vector<KeypointRule>& rules, std::vector<Eigen::Vector3d>& out) {
  const size_t K = rules.size();
  out.resize(size_t(m.frames) * K);
  for (int t = 0; t < m.frames; ++t)
    for (size_t k = 0; k < K; ++k) {
      const KeypointRule& r = rules[k];
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      for (size_t i = 0; i < r.src.size(); ++i) v += r.w[i] * m.at(t, r.src[i]);
      out[size_t(t) * K + k] = v;  // NaN propagates from any missing marker
    }
}

}  // namespace stickbot::data
