#include "infer/render/render_inputs.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "data/dataset.h"
#include "data/error.h"
#include "data/recording.h"
#include "infer/render/trajectory_reader.h"
#include "infer/retarget/human_motion_io.h"

namespace stickbot::infer::render {

namespace {

std::string extension(const std::string& p) {
  std::string e = std::filesystem::path(p).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// A JSON file's top-level keys decide between a trajectory and a keypoint clip.
bool json_has_key(const std::string& path, const char* key) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument(path + ": cannot open");
  try {
    const nlohmann::json j = nlohmann::json::parse(f);
    return j.is_object() && j.contains(key);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
}

HumanFrames from_clip_file(const std::string& path, const HumanInputOptions& o) {
  data::RecordingOptions ro;
  ro.asf = o.asf;
  ro.source_fps = o.amc_fps;
  const data::Recording rec = data::load_recording(path, ro);
  if (!rec.skeletal) throw std::invalid_argument(path + ": not a skeletal clip");
  const data::KeypointSet set = data::load_keypoint_set(o.keypoints);
  std::vector<std::string> maps;
  if (o.map != "auto") maps = {o.map};
  else if (rec.format == "amc") maps = {"acclaim"};
  else maps = {"acclaim", "bandai"};
  std::string why;
  for (const auto& m : maps) {
    try {
      HumanFrames h = human_frames_from_clip(rec.clip, set, data::load_map(m));
      h.label = std::filesystem::path(path).stem().string();
      return h;
    } catch (const data::DataError& e) {
      why += (why.empty() ? "" : "; ") + m + ": " + e.what();
      if (maps.size() == 1) throw;
    }
  }
  throw std::invalid_argument(path + ": no skeleton map fits this skeleton (pass --map; " + why + ")");
}

HumanFrames from_dataset(const std::string& path, const HumanInputOptions& o) {
  if (o.sequence.empty()) throw std::invalid_argument(path + ": a dataset input needs --sequence NAME");
  const std::vector<std::string> names = data::list_sequences(path);
  if (std::find(names.begin(), names.end(), o.sequence) == names.end()) {
    std::string list;
    for (size_t i = 0; i < names.size() && i < 20; ++i) list += (i ? ", " : "") + names[i];
    throw std::invalid_argument(path + ": no sequence '" + o.sequence + "' (it has: " + list +
                                (names.size() > 20 ? ", ..." : "") + ")");
  }
  const data::DatasetAttrs attrs = data::read_dataset_attrs(path);
  const data::Sequence s = data::read_sequence(path, o.sequence, false, false);
  const data::KeypointSet set = data::load_keypoint_set(s.keypoint_set.empty() ? attrs.keypoint_set : s.keypoint_set);
  HumanFrames h = human_frames_from_sequence(s, set);
  h.label = o.sequence;
  return h;
}

}  // namespace

InputKind classify_input(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw std::invalid_argument(path + ": no such file");
  const std::string ext = extension(path);
  if (ext == ".bvh" || ext == ".amc") return InputKind::Human;
  if (ext == ".csv") return InputKind::Trajectory;
  if (ext == ".h5" || ext == ".hdf5") return is_trajectory_h5(path) ? InputKind::Trajectory : InputKind::Human;
  if (ext == ".json") return json_has_key(path, "joint_pos") ? InputKind::Trajectory : InputKind::Human;
  throw std::invalid_argument(path + ": unknown input type (expected a clip: .bvh, .amc, dataset .h5 with --sequence, "
                              "keypoint .json; or a trajectory from stickbot retarget: .csv, .json, .h5)");
}

HumanFrames load_human_frames(const std::string& path, const HumanInputOptions& o) {
  const std::string ext = extension(path);
  if (ext == ".bvh" || ext == ".amc") return from_clip_file(path, o);
  if (ext == ".h5" || ext == ".hdf5") return from_dataset(path, o);
  if (ext == ".json") {
    HumanFrames h = human_frames_from_motion(read_human_motion_json(path));
    h.label = std::filesystem::path(path).stem().string();
    return h;
  }
  throw std::invalid_argument(path + ": not a human clip (expected .bvh, .amc, dataset .h5 or keypoint .json)");
}

}  // namespace stickbot::infer::render
