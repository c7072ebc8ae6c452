#include "data/info.h"

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "data/c3d.h"
#include "data/dataset.h"
#include "data/error.h"
#include "data/keypoint_set.h"
#include "data/labels.h"

using nlohmann::json;

namespace stickbot::data {

namespace {

struct Stats {
  double sum = 0, sum2 = 0, mn = INFINITY, mx = -INFINITY;
  long n = 0;
  void add(double v) {
    if (!std::isfinite(v)) return;
    sum += v, sum2 += v * v, ++n;
    mn = std::min(mn, v), mx = std::max(mx, v);
  }
  json to_json() const {
    if (n == 0) return {{"frames", 0}};
    const double mean = sum / n, var = std::max(0.0, sum2 / n - mean * mean);
    // a target that never moves (HDM05 shank twist: the knee is a hinge) is reported as such
    return {{"mean", mean}, {"std", std::sqrt(var)}, {"min", mn}, {"max", mx}, {"constant", mx - mn < 1e-4}, {"frames", n}};
  }
};

}  // namespace

json dataset_info(const std::string& path) {
  const DatasetAttrs a = read_dataset_attrs(path);
  const auto names = list_sequences(path);
  json j;
  j["path"] = path;
  j["keypoint_set"] = a.keypoint_set;
  j["keypoints"] = a.keypoint_names.size();
  j["keypoint_names"] = a.keypoint_names;
  j["map"] = a.map;
  j["twist_method"] = a.twist_method;
  j["sequences"] = names.size();
  long frames = 0;
  std::set<double> fps;
  std::map<std::string, std::pair<long, long>> subjects, actions;
  std::array<Stats, kLimbs> twist;
  std::array<std::array<long, 4>, kLimbs> masked{};
  std::array<Stats, 4> flex;
  std::array<Stats, 2> total;
  json disc = json::object();
  int cameras = -1;
  for (const auto& n : names) {
    const Sequence s = read_sequence(path, n, false, false);
    frames += s.frames;
    fps.insert(s.fps);
    auto& su = subjects[s.meta.subject];
    su.first++, su.second += s.frames;
    auto& ac = actions[s.meta.action];
    ac.first++, ac.second += s.frames;
    if (!s.has_labels) continue;
    for (int t = 0; t < s.frames; ++t) {
      for (int l = 0; l < kLimbs; ++l) {
        twist[l].add(s.twist[size_t(t) * kLimbs + l]);
        const uint8_t m = s.twist_mask[size_t(t) * kLimbs + l];
        for (int b = 0; b < 4; ++b) masked[l][b] += (m >> b) & 1;
      }
      for (int i = 0; i < 4; ++i) flex[i].add(s.flexion[size_t(t) * 4 + i]);
      for (int i = 0; i < 2; ++i) total[i].add(s.arm_total_twist[size_t(t) * 2 + i]);
    }
    if (s.jumps.total_jumps() > 0) {
      json d = json::object();
      for (int l = 0; l < kLimbs; ++l) {
        const LimbJumps& J = s.jumps.limbs[l];
        if (J.jumps) d[kLimbNames[l]] = {{"jumps", J.jumps}, {"repaired", J.flips_repaired}, {"masked_frames", J.masked}};
      }
      disc[n] = d;
    }
  }
  {
    const Sequence first = names.empty() ? Sequence{} : read_sequence(path, names[0], true, false);
    cameras = int(first.cameras.size());
  }
  j["frames"] = frames;
  if (fps.size() == 1) j["fps"] = *fps.begin();
  else j["fps"] = std::vector<double>(fps.begin(), fps.end());
  j["cameras_per_sequence"] = cameras;
  json js = json::object(), ja = json::object();
  for (const auto& [k, v] : subjects) js[k] = {{"sequences", v.first}, {"frames", v.second}};
  for (const auto& [k, v] : actions) ja[k] = {{"sequences", v.first}, {"frames", v.second}};
  j["subjects"] = js;
  j["actions"] = ja;
  json labels = json::object();
  for (int l = 0; l < kLimbs; ++l) {
    json x = twist[l].to_json();
    x["masked"] = {{"jump", masked[l][0]}, {"repaired", masked[l][1]}, {"missing", masked[l][2]}, {"singular", masked[l][3]}};
    labels[kLimbNames[l]] = x;
  }
  j["labels"] = labels;
  const char* fn[4] = {"elbow_l", "elbow_r", "knee_l", "knee_r"};
  json fj = json::object();
  for (int i = 0; i < 4; ++i) fj[fn[i]] = flex[i].to_json();
  j["flexion"] = fj;
  j["arm_total_twist"] = {{"left", total[0].to_json()}, {"right", total[1].to_json()}};
  j["discontinuities"] = disc;
  return j;
}

json recording_info(const std::string& path, const RecordingOptions& o) {
  const std::string fmt = recording_format(path);
  json j;
  j["path"] = path;
  j["format"] = fmt;
  if (fmt == "c3d") {
    const C3dFile c = read_c3d(path, true);
    j["processor"] = processor_name(c.processor);
    j["storage"] = c.float_data ? "float" : "scaled_integer";
    j["points"] = c.points;
    j["labels"] = c.labels;
    j["frames"] = c.frames;
    j["frames_in_file"] = c.frames_in_file;
    j["first_frame"] = c.first_frame;
    j["last_frame"] = c.last_frame;
    j["rate"] = c.point_rate;
    j["point_scale"] = c.point_scale;
    j["point_units"] = c.point_units;
    j["analogs"] = c.analog_channels;
    j["analog_labels"] = c.analog_labels;
    j["analog_rate"] = c.analog_rate;
    j["analog_samples_per_frame"] = c.analog_samples;
    long invalid = 0;
    for (const auto& p : c.point_data) invalid += !p.allFinite();
    j["invalid_point_samples"] = invalid;
    json groups = json::object();
    for (const auto& p : c.parameters) groups[p.group].push_back(p.name);
    j["parameters"] = groups;
    if (!c.warning.empty()) j["warning"] = c.warning;
    return j;
  }
  const Recording r = load_recording(path, o);
  if (r.skeletal) {
    j["joints"] = r.clip.skeleton.size();
    j["joint_names"] = r.clip.skeleton.names();
    j["frames"] = r.clip.motion.frames;
    j["fps"] = r.fps;
    j["metres_per_unit"] = r.metres_per_unit;
  } else {
    j["markers"] = r.markers.markers();
    j["labels"] = r.markers.labels;
    j["frames"] = r.markers.frames;
    j["rate"] = r.markers.rate;
    j["fps"] = r.markers.rate;
    j["missing_fraction"] = r.markers.missing_fraction();
  }
  j["up_axis"] = r.up_axis;
  if (!r.warnings.empty()) j["warnings"] = r.warnings;
  return j;
}

std::string format_info_text(const json& j) {
  std::ostringstream o;
  auto list = [](const json& a, size_t max) {
    std::string s;
    for (size_t i = 0; i < a.size() && i < max; ++i) s += (i ? ", " : "") + a[i].get<std::string>();
    if (a.size() > max) s += ", ... (" + std::to_string(a.size()) + ")";
    return s;
  };
  if (j.contains("subjects")) {
    o << j["path"].get<std::string>() << ": " << j["sequences"] << " sequences, " << j["frames"] << " frames at " << j["fps"].dump()
      << " fps, keypoints " << j["keypoint_set"].get<std::string>() << " (" << j["keypoints"] << "), twist " << j["twist_method"].get<std::string>() << "\n";
    o << "subjects:";
    for (const auto& [k, v] : j["subjects"].items()) o << " " << k << " (" << v["sequences"] << " seq, " << v["frames"] << " fr)";
    o << "\nactions:";
    for (const auto& [k, v] : j["actions"].items()) o << " " << k << " (" << v["sequences"] << ")";
    o << "\nlabels (degrees)        mean     std      min      max   jump-masked repaired singular\n";
    for (const char* limb : kLimbNames) {
      const std::string k = limb;
      if (!j["labels"].contains(k)) continue;
      const json& v = j["labels"][k];
      if (!v.contains("mean")) {
        o << "  " << k << ": none\n";
        continue;
      }
      char buf[200];
      std::snprintf(buf, sizeof buf, "  %-12s %9.2f %8.2f %8.2f %8.2f %10ld %8ld %8ld%s\n", k.c_str(), v["mean"].get<double>() * 57.29578,
                    v["std"].get<double>() * 57.29578, v["min"].get<double>() * 57.29578, v["max"].get<double>() * 57.29578,
                    v["masked"]["jump"].get<long>(), v["masked"]["repaired"].get<long>(), v["masked"]["singular"].get<long>(),
                    v["constant"].get<bool>() ? "  (constant target)" : "");
      o << buf;
    }
    o << "discontinuities: " << j["discontinuities"].size() << " sequences with jumps";
    int shown = 0;
    for (const auto& [seq, d] : j["discontinuities"].items()) {
      if (shown++ >= 20) {
        o << "\n  ... (--json lists all)";
        break;
      }
      o << "\n  " << seq << ":";
      for (const auto& [limb, x] : d.items()) o << " " << limb << " " << x["jumps"] << " (" << x["repaired"] << " repaired)";
    }
    o << "\n";
    return o.str();
  }
  o << j["path"].get<std::string>() << " (" << j["format"].get<std::string>() << ")\n";
  for (const auto& [k, v] : j.items()) {
    if (k == "path" || k == "format" || k == "parameters") continue;
    if (v.is_array() && !v.empty() && v[0].is_string()) o << "  " << k << ": " << list(v, 12) << "\n";
    else o << "  " << k << ": " << v.dump() << "\n";
  }
  return o.str();
}

}  // namespace stickbot::data
