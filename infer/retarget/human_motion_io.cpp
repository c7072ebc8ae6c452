#include "infer/retarget/human_motion_io.h"

#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace stickbot::infer {

namespace {

double number_or_nan(const nlohmann::json& v, const std::string& where) {
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!v.is_number()) throw std::invalid_argument(where + ": expected a number or null");
  return v.get<double>();
}

}  // namespace

HumanMotion read_human_motion_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument(path + ": cannot open keypoint file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
  HumanMotion h;
  h.source = path;
  if (!j.is_object() || !j.contains("fps") || !j["fps"].is_number()) throw std::invalid_argument(path + ": expected \"fps\": number");
  h.fps = j["fps"].get<double>();
  if (!j.contains("names") || !j["names"].is_array()) throw std::invalid_argument(path + ": expected \"names\": [keypoint names]");
  for (const auto& n : j["names"]) {
    if (!n.is_string()) throw std::invalid_argument(path + ": names: expected strings");
    h.names.push_back(n.get<std::string>());
  }
  if (!j.contains("positions") || !j["positions"].is_array()) throw std::invalid_argument(path + ": expected \"positions\": [frames]");
  const auto& P = j["positions"];
  h.frames = int(P.size());
  for (size_t t = 0; t < P.size(); ++t) {
    const std::string w = path + ": positions[" + std::to_string(t) + "]";
    if (!P[t].is_array() || P[t].size() != h.names.size())
      throw std::invalid_argument(w + ": expected " + std::to_string(h.names.size()) + " points (one per name)");
    for (size_t k = 0; k < P[t].size(); ++k) {
      const auto& p = P[t][k];
      const std::string wk = w + "[" + std::to_string(k) + "]";
      if (!p.is_array() || p.size() != 3) throw std::invalid_argument(wk + ": expected [x, y, z]");
      h.positions.emplace_back(number_or_nan(p[0], wk), number_or_nan(p[1], wk), number_or_nan(p[2], wk));
    }
  }
  if (j.contains("twist_names")) {
    for (const auto& n : j["twist_names"]) h.twist_names.push_back(n.get<std::string>());
    const auto& T = j.at("twists");
    if (!T.is_array() || int(T.size()) != h.frames) throw std::invalid_argument(path + ": twists: expected one row per frame");
    for (size_t t = 0; t < T.size(); ++t) {
      if (!T[t].is_array() || T[t].size() != h.twist_names.size())
        throw std::invalid_argument(path + ": twists[" + std::to_string(t) + "]: expected one angle per twist name");
      for (const auto& v : T[t]) h.twists.push_back(number_or_nan(v, path + ": twists[" + std::to_string(t) + "]"));
    }
  }
  return h;
}

std::string human_motion_json(const HumanMotion& h) {
  nlohmann::json j;
  j["fps"] = h.fps;
  j["names"] = h.names;
  j["positions"] = nlohmann::json::array();
  for (int t = 0; t < h.frames; ++t) {
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0; k < h.num_keypoints(); ++k) row.push_back({h.at(t, k).x(), h.at(t, k).y(), h.at(t, k).z()});
    j["positions"].push_back(row);
  }
  if (!h.twist_names.empty()) {
    j["twist_names"] = h.twist_names;
    for (int t = 0; t < h.frames; ++t) {
      nlohmann::json row = nlohmann::json::array();
      for (size_t i = 0; i < h.twist_names.size(); ++i) row.push_back(h.twist(t, int(i)));
      j["twists"].push_back(row);
    }
  }
  return j.dump();
}

}  // namespace stickbot::infer
