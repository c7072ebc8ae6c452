#include "data/recording.h"

#include <filesystem>

#include "data/amc.h"
#include "data/asf.h"
#include "data/bvh.h"
#include "data/c3d.h"
#include "data/error.h"
#include "data/marker_tables.h"
#include "data/text_cursor.h"

namespace fs = std::filesystem;

namespace stickbot::data {

namespace {
double parse_length_unit_or_metres(const std::string& u) {
  const std::string l = lower(u);
  if (l == "mm" || l == "millimeters") return 0.001;
  if (l == "cm" || l == "centimeters") return 0.01;
  return 1.0;
}
}  // namespace

std::string recording_format(const std::string& path) {
  const std::string e = lower(fs::path(path).extension().string());
  if (e == ".amc" || e == ".bvh" || e == ".c3d" || e == ".trc" || e == ".csv") return e.substr(1);
  return "";
}

std::string find_asf_for_amc(const std::string& amc) {
  const fs::path p(amc);
  const std::string stem = p.stem().string();
  std::vector<fs::path> dirs{p.parent_path().empty() ? fs::path(".") : p.parent_path()};
  dirs.push_back(dirs[0] / "asf");
  dirs.push_back(dirs[0] / ".." / "asf");
  std::string best;
  size_t best_len = 0;
  for (const auto& d : dirs) {
    std::error_code ec;
    std::vector<fs::path> asfs;
    for (const auto& e : fs::directory_iterator(d, ec))
      if (lower(e.path().extension().string()) == ".asf") asfs.push_back(e.path());
    for (const auto& a : asfs) {
      const std::string s = a.stem().string();
      if (stem.compare(0, s.size(), s) == 0 && s.size() > best_len) {
        best = a.string();
        best_len = s.size();
      }
    }
    if (best.empty() && asfs.size() == 1 && d == dirs[0]) best = asfs[0].string();
    if (!best.empty()) return best;
  }
  fail(amc + ": cannot find its skeleton: no .asf whose name is a prefix of '" + stem + "' in " + dirs[0].string() +
       ", its asf/ or ../asf/ folder; give --asf FILE");
}

double fps_from_name(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  const size_t u = stem.rfind('_');
  if (u == std::string::npos || u + 1 >= stem.size()) return 0;
  double v;
  if (!parse_double(stem.substr(u + 1), v) || v <= 0 || v > 10000) return 0;
  return v;
}

Recording load_recording(const std::string& path, const RecordingOptions& o) {
  Recording r;
  r.path = path;
  r.format = recording_format(path);
  if (r.format.empty())
    fail(path + ": unsupported file type '" + fs::path(path).extension().string() + "' (expected .amc, .bvh, .c3d, .trc or .csv)");
  if (!fs::is_regular_file(path)) fail(path + ": no such file");
  if (r.format == "amc") {
    const std::string asf_path = o.asf.empty() ? find_asf_for_amc(path) : o.asf;
    const AcclaimSkeleton asf = read_asf(asf_path, o.metres_per_unit);
    double fps = o.source_fps > 0 ? o.source_fps : fps_from_name(path);
    if (!(fps > 0)) {
      fps = 120;
      r.warnings.push_back(path + ": AMC files carry no frame rate and the name has no _<fps> suffix; assuming 120 (CMU); set --source-fps");
    }
    r.skeletal = true;
    r.clip = read_amc(path, asf, fps);
    r.metres_per_unit = asf.metres_per_unit;
    r.fps = fps;
  } else if (r.format == "bvh") {
    BvhClip b = read_bvh(path, o.metres_per_unit);
    if (!b.warning.empty()) r.warnings.push_back(b.warning);
    r.metres_per_unit = b.metres_per_unit;
    r.skeletal = true;
    r.clip = bvh_to_clip(b);
    r.fps = r.clip.motion.fps;
    if (o.source_fps > 0) r.clip.motion.fps = r.fps = o.source_fps;
  } else {
    if (r.format == "c3d") {
      const C3dFile c = read_c3d(path, o.allow_truncated_c3d);
      if (!c.warning.empty()) r.warnings.push_back(c.warning);
      r.markers = c3d_markers(c);
      r.metres_per_unit = c.metres_per_unit;
    } else if (r.format == "trc") {
      r.markers = read_trc(path);
    } else {
      r.markers = read_motive_csv(path);
    }
    if (r.format != "c3d") r.metres_per_unit = parse_length_unit_or_metres(r.markers.source_units);
    if (o.source_fps > 0) r.markers.rate = o.source_fps;
    if (!(r.markers.rate > 0)) fail(path + ": no frame rate in the file; set --source-fps");
    r.fps = r.markers.rate;
    if (r.markers.frames == 0) fail(path + ": no frames");
  }
  r.up_axis = r.skeletal ? r.clip.up_axis : r.markers.up_axis;
  if (!o.up_axis.empty()) r.up_axis = r.clip.up_axis = r.markers.up_axis = o.up_axis;
  if (r.skeletal && r.clip.motion.frames == 0) fail(path + ": no frames");
  return r;
}

}  // namespace stickbot::data
