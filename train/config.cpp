#include "train/config.h"

#include "train/limb_features.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "data/keypoint_set.h"
#include "nn/builder.h"

namespace stickbot::train {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad(const std::string& origin, const std::string& what) {
  throw std::invalid_argument(origin + ": " + what);
}

void only_keys(const json& j, const std::string& origin, const std::string& where, const std::set<std::string>& keys) {
  if (!j.is_object()) bad(origin, where + " must be an object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!keys.count(it.key())) {
      std::string valid;
      for (const auto& k : keys) valid += (valid.empty() ? "" : ", ") + k;
      bad(origin, "unknown key '" + it.key() + "' in " + where + " (valid: " + valid + ")");
    }
}

template <class V>
V get(const json& j, const char* key, V fallback, const std::string& origin) {
  if (!j.contains(key)) return fallback;
  try {
    return j.at(key).get<V>();
  } catch (const json::exception&) {
    bad(origin, std::string("'") + key + "' has the wrong type");
  }
}

}  // namespace

std::string task_name(Task t) { return t == Task::Rot ? "rot" : t == Task::Rot2d ? "rot2d" : "lift"; }
bool task_uses_cameras(Task t) { return t != Task::Rot; }
long features_per_frame(long dim, bool velocities, bool limb_frames) {
  return (velocities ? 2 * dim : dim) + (limb_frames ? kLimbFeatures : 0);
}
long features_per_frame(const RunConfig& c, long dim) { return features_per_frame(dim, c.velocities, c.limb_frames); }

RunConfig parse_run_config(const json& j, const std::string& origin) {
  only_keys(j, origin, "the config",
            {"description", "task", "window", "lag", "test_flip", "angles", "inputs", "mask", "augment", "network", "loss", "optimizer",
             "schedule", "clip_grad_norm", "ema", "batch", "epochs", "early_stopping", "normalise_outputs"});
  RunConfig c;
  c.source = j;
  c.description = get<std::string>(j, "description", "", origin);
  if (!j.contains("task")) bad(origin, "needs \"task\" (rot, rot2d or lift)");
  const std::string task = get<std::string>(j, "task", "", origin);
  if (task == "rot") c.task = Task::Rot;
  else if (task == "rot2d") c.task = Task::Rot2d;
  else if (task == "lift") c.task = Task::Lift;
  else bad(origin, "task '" + task + "' is not one of rot, rot2d, lift");
  c.window = get<int>(j, "window", 1, origin);
  if (c.window < 1 || c.window > 1000) bad(origin, "window must be 1..1000 frames");
  c.lag = get<int>(j, "lag", 0, origin);
  if (c.lag < 0 || c.lag >= c.window) bad(origin, "lag must be 0..window-1 frames");
  c.test_flip = get<bool>(j, "test_flip", false, origin);
  if (c.test_flip && c.task != Task::Lift) bad(origin, "test_flip is for lift models (2D -> 3D keypoints)");
  const std::string angles = get<std::string>(j, "angles", "wrapped", origin);
  if (angles != "wrapped" && angles != "sincos") bad(origin, "angles must be 'wrapped' or 'sincos'");
  c.sincos = angles == "sincos";
  if (j.contains("inputs")) {
    const json& in = j.at("inputs");
    only_keys(in, origin, "inputs", {"velocities", "root_relative_2d", "scale", "limb_frames"});
    c.velocities = get<bool>(in, "velocities", false, origin);
    c.root_relative_2d = get<bool>(in, "root_relative_2d", false, origin);
    c.scale = get<std::string>(in, "scale", "none", origin);
    if (c.scale != "none" && c.scale != "torso") bad(origin, "inputs.scale must be 'none' or 'torso'");
    c.limb_frames = get<bool>(in, "limb_frames", false, origin);
    if (c.limb_frames && c.task != Task::Rot) bad(origin, "inputs.limb_frames needs 3D keypoints (task rot)");
  }
  if (j.contains("mask")) {
    const json& m = j.at("mask");
    only_keys(m, origin, "mask", {"jumps", "singular", "missing", "straight_total"});
    c.mask_jumps = get<bool>(m, "jumps", true, origin);
    c.mask_singular = get<bool>(m, "singular", false, origin);
    c.mask_missing = get<bool>(m, "missing", true, origin);
    c.straight_total = get<bool>(m, "straight_total", false, origin);
    if (c.straight_total && (!c.mask_singular || c.task == Task::Lift))
      bad(origin, "mask.straight_total needs mask.singular and a rot or rot2d task");
  }
  if (j.contains("augment")) {
    const json& a = j.at("augment");
    only_keys(a, origin, "augment", {"mirror", "scale", "noise", "yaw_deg", "twist_deg", "twist_p", "view_deg", "bone_scale"});
    c.mirror = get<bool>(a, "mirror", false, origin);
    if (a.contains("scale")) {
      const auto s = get<std::vector<double>>(a, "scale", {}, origin);
      if (s.size() != 2 || !(s[0] > 0) || s[1] < s[0]) bad(origin, "augment.scale must be [min, max] with 0 < min <= max");
      c.scale_min = s[0];
      c.scale_max = s[1];
    }
    c.noise = get<double>(a, "noise", 0.0, origin);
    c.yaw_deg = get<double>(a, "yaw_deg", 0.0, origin);
    if (c.noise < 0 || c.yaw_deg < 0) bad(origin, "augment.noise and augment.yaw_deg must be >= 0");
    c.twist_deg = get<double>(a, "twist_deg", 0.0, origin);
    c.twist_p = get<double>(a, "twist_p", 0.5, origin);
    if (!(c.twist_deg >= 0 && c.twist_deg <= 180)) bad(origin, "augment.twist_deg must be in [0, 180]");
    if (!(c.twist_p >= 0 && c.twist_p <= 1)) bad(origin, "augment.twist_p must be in [0, 1]");
    if (c.twist_deg > 0 && c.task != Task::Rot) bad(origin, "augment.twist_deg needs 3D keypoints (task rot)");
    c.view_deg = get<double>(a, "view_deg", 0.0, origin);
    if (!(c.view_deg >= 0 && c.view_deg <= 180)) bad(origin, "augment.view_deg must be in [0, 180]");
    if (c.view_deg > 0 && c.task == Task::Rot) bad(origin, "augment.view_deg needs camera views (task rot2d or lift)");
    c.bone_scale = get<double>(a, "bone_scale", 0.0, origin);
    if (!(c.bone_scale >= 0 && c.bone_scale < 0.5)) bad(origin, "augment.bone_scale must be in [0, 0.5)");
    if (c.bone_scale > 0 && c.task == Task::Rot) bad(origin, "augment.bone_scale needs camera views (task rot2d or lift)");
  }
  if (!j.contains("network")) bad(origin, "needs \"network\"");
  c.network = j.at("network");
  const bool wrapped = (c.task != Task::Lift) && !c.sincos;
  c.loss = get<std::string>(j, "loss", wrapped ? "angular_mse" : "mse", origin);
  if (c.loss != "mse" && c.loss != "l1" && c.loss != "angular_mse" && c.loss != "mpjpe")
    bad(origin, "loss '" + c.loss + "' is not one of mse, l1, angular_mse, mpjpe");
  if (c.loss == "angular_mse" && !wrapped) bad(origin, "angular_mse is for wrapped angle targets");
  try {
    c.optim = nn::optim_config_from_json(j.value("optimizer", json::object()));
    c.schedule = j.value("schedule", json::object());
    (void)nn::schedule_from_json(c.schedule, c.optim.lr);  // validates
  } catch (const std::invalid_argument& e) {
    bad(origin, e.what());
  }
  c.clip_grad_norm = get<double>(j, "clip_grad_norm", 0.0, origin);
  c.ema = get<double>(j, "ema", 0.0, origin);
  if (!(c.ema >= 0 && c.ema < 1)) bad(origin, "ema must be in [0, 1) (the weight average's decay; 0 = off)");
  c.batch = get<int>(j, "batch", 256, origin);
  c.epochs = get<int>(j, "epochs", 200, origin);
  if (c.batch < 2) bad(origin, "batch must be >= 2");
  if (c.epochs < 1) bad(origin, "epochs must be >= 1");
  if (j.contains("early_stopping")) {
    const json& e = j.at("early_stopping");
    only_keys(e, origin, "early_stopping", {"patience", "min_delta"});
    c.patience = get<int>(e, "patience", 10, origin);
    c.min_delta = get<double>(e, "min_delta", 0.0, origin);
  }
  c.normalise_outputs = get<bool>(j, "normalise_outputs", c.task == Task::Lift, origin);
  if (c.straight_total && c.normalise_outputs) bad(origin, "mask.straight_total works on raw angle outputs (normalise_outputs false)");
  // The network must build (sizes are placeholders here; resolve_network fills the real ones,
  // so the placeholder input is the first layer's own "in" when it has one).
  try {
    long in = 4;
    const json* first = &c.network;
    while (first->is_object() && first->contains("layers") && (*first)["layers"].is_array() && !(*first)["layers"].empty())
      first = &(*first)["layers"][0];
    if (first->is_object() && first->contains("in") && (*first)["in"].is_number_integer()) in = (*first)["in"].get<long>();
    (void)nn::build_module<float>(resolve_network(c, in, 4));
  } catch (const std::invalid_argument& e) {
    bad(origin, std::string("network: ") + e.what());
  }
  return c;
}

RunConfig load_run_config(const std::string& name) {
  std::string path = name;
  if (!fs::is_regular_file(path)) {
    const fs::path configs = fs::path(data::models_dir()).parent_path() / "configs";
    const fs::path candidate = configs / (name + ".json");
    if (fs::is_regular_file(candidate)) path = candidate.string();
    else {
      std::string avail;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(configs, ec))
        if (e.path().extension() == ".json") avail += (avail.empty() ? "" : ", ") + e.path().stem().string();
      throw std::invalid_argument("cannot find config '" + name + "'" + (avail.empty() ? "" : " (named configs: " + avail + ")"));
    }
  }
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(path + ": byte " + std::to_string(e.byte) + ": expected valid JSON");
  }
  return parse_run_config(j, path);
}

json to_json(const RunConfig& c) { return c.source; }

namespace {
// Replaces "out": "auto" in the last layer that has it.
bool fill_auto_out(json& j, long out) {
  if (j.is_object()) {
    if (j.contains("layers") && j["layers"].is_array()) {
      for (auto it = j["layers"].rbegin(); it != j["layers"].rend(); ++it)
        if (fill_auto_out(*it, out)) return true;
      return false;
    }
    if (j.contains("body") && fill_auto_out(j["body"], out)) return true;
    if (j.contains("out") && j["out"].is_string() && j["out"] == "auto") {
      j["out"] = out;
      return true;
    }
  }
  return false;
}
}  // namespace

json resolve_network(const RunConfig& c, long in, long out) {
  if (c.network.is_object() && c.network.contains("martinez")) {
    const json& m = c.network.at("martinez");
    nn::MartinezSpec s;
    s.in = in;
    s.out = out;
    s.width = m.value("width", 1024L);
    s.blocks = m.value("blocks", 2L);
    s.dropout = m.value("dropout", 0.5);
    s.batchnorm = m.value("batchnorm", true);
    s.max_norm = m.value("max_norm", 1.0);
    return nn::martinez_architecture(s);
  }
  json net = c.network;
  if (!net.is_object()) throw std::invalid_argument("network must be an object");
  fill_auto_out(net, out);
  // The outermost "in": on the first layer of a sequential, else on the layer itself.
  json* first = &net;
  while (first->is_object() && first->contains("layers") && (*first)["layers"].is_array() && !(*first)["layers"].empty())
    first = &(*first)["layers"][0];
  if (first->is_object()) {
    const char* key = first->contains("features") ? "features" : "in";
    if (!first->contains(key)) (*first)[key] = in;
    else if ((*first)[key].is_number_integer() && (*first)[key].get<long>() != in)
      throw std::invalid_argument("the network's first layer takes " + std::to_string((*first)[key].get<long>()) +
                                  " inputs but the task gives " + std::to_string(in) +
                                  " features per frame (keypoints x coordinates, doubled with velocities, plus limb-frame features); "
                                  "remove \"" + key + "\" to take the data's size");
  }
  return net;
}

}  // namespace stickbot::train
