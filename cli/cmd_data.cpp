// `stickbot data build|info|export`: the data layer on the command line. The work is in data/;
// this file only turns flags into options (see data/build.h, data/info.h, data/export.h).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>

#include "cli/commands.h"
#include "data/build.h"
#include "data/bvh.h"
#include "data/camera.h"
#include "data/dataset.h"
#include "data/error.h"
#include "data/export.h"
#include "data/info.h"
#include "data/keypoint_set.h"
#include "data/recording.h"
#include "data/rotation.h"
#include "data/savgol.h"

namespace stickbot::cli {

namespace {

namespace fs = std::filesystem;
using data::DataError;

struct RecordingFlags {
  std::string asf, units, up;
  double source_fps = 0;
  data::RecordingOptions options() const {
    data::RecordingOptions o;
    o.asf = asf;
    o.source_fps = source_fps;
    o.up_axis = up;
    if (!units.empty()) o.metres_per_unit = data::parse_length_unit(units);
    return o;
  }
};

void add_recording_flags(CLI::App* cmd, RecordingFlags& f) {
  cmd->add_option("--asf", f.asf, "ASF skeleton for .amc inputs (default: found beside the AMC)");
  cmd->add_option("--source-fps", f.source_fps, "frame rate of the inputs (AMC: default from a _<fps> name suffix, else 120)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--units", f.units, "length unit of BVH/ASF inputs: m, cm, mm, in or metres per unit (default: guessed / :units)");
  cmd->add_option("--up", f.up, "vertical axis of the inputs: x, y or z (default: y for BVH/ASF/TRC/CSV, z for C3D)")
      ->check(CLI::IsMember({"x", "y", "z"}));
}

struct BuildFlags {
  std::vector<std::string> inputs;
  std::string out, map = "auto", keypoints = "stick24", camera_file, subject_from, action_from, manifest, twist = "swing";
  int cameras = 4, max_gap = 12, smooth_window = 0, smooth_order = 2, threads = 0;
  double fps = 0, noise_px = 0, dropout = 0, max_twist_speed = 1500;
  std::vector<double> distance{3.0, 5.0}, height{0.8, 1.8};
  unsigned long long seed = 0;
  bool no_repair = false, scale = false, no_motion = false, quiet = false, allow_truncated = false;
  RecordingFlags rec;
};

void run_build(const BuildFlags& f) {
  if (f.distance.size() != 2 || f.height.size() != 2) throw std::invalid_argument("--camera-distance/--camera-height take MIN,MAX");
  const std::vector<std::string> files = data::expand_inputs(f.inputs);
  data::BuildOptions o;
  o.recording = f.rec.options();
  o.recording.allow_truncated_c3d = f.allow_truncated;
  data::SequenceOptions& s = o.sequence;
  s.set = data::load_keypoint_set(f.keypoints);
  s.map = data::load_map(f.map == "auto" ? data::default_map_name(files) : f.map);
  s.fps = f.fps;
  s.max_gap = f.max_gap;
  s.savgol_window = f.smooth_window;
  s.savgol_order = f.smooth_order;
  s.twist = f.twist == "stones" ? data::TwistMethod::StonesProjection : data::TwistMethod::SwingTwist;
  s.jumps.max_speed = f.max_twist_speed * data::kDeg;
  s.jumps.repair = !f.no_repair;
  s.virtual_cameras.count = f.cameras;
  s.virtual_cameras.distance_min = f.distance[0];
  s.virtual_cameras.distance_max = f.distance[1];
  s.virtual_cameras.height_min = f.height[0];
  s.virtual_cameras.height_max = f.height[1];
  if (!f.camera_file.empty()) {
    s.real_cameras = data::load_cameras(f.camera_file);
    s.camera_metres_per_unit = 0;  // T is in the recording's unit: converted per file
  }
  s.noise_px = f.noise_px;
  s.dropout = f.dropout;
  s.scale_normalise = f.scale;
  s.store_motion = !f.no_motion;
  s.seed = f.seed;
  o.subject_regex = f.subject_from;
  o.action_regex = f.action_from;
  o.manifest = f.manifest;
  o.progress = !f.quiet;
  o.threads = f.threads;
  if (s.savgol_window > 0) data::savgol_weights(s.savgol_window, s.savgol_order);  // validate before the work
  const data::BuildReport r = data::build_dataset(files, f.out, o, [](const std::string& w) {
    std::cerr << "stickbot: warning: " << w << "\n";
  });
  std::fprintf(stderr, "wrote %s: %d sequences, %ld frames in %.1f s\n", f.out.c_str(), r.sequences, r.frames, r.seconds);
}

}  // namespace

void add_data_command(CLI::App& app) {
  auto* data_cmd = app.add_subcommand("data", "Mocap data: build datasets, describe files, export");
  data_cmd->require_subcommand(1);

  auto b = std::make_shared<BuildFlags>();
  auto* build = data_cmd->add_subcommand("build", "Recordings (.amc .bvh .c3d .trc .csv, or folders) -> one HDF5 dataset");
  build->add_option("inputs", b->inputs, "files or folders")->required();
  build->add_option("--out,-o", b->out, "output dataset (.h5)")->required();
  build->add_option("--map", b->map, "skeleton map: acclaim, bandai, none (marker labels = keypoint names), a JSON path, or auto");
  build->add_option("--keypoints", b->keypoints, "keypoint set: stick24, h36m17, coco17, blazepose33 or a JSON path");
  build->add_option("--cameras", b->cameras, "virtual cameras per sequence")->check(CLI::Range(0, 64));
  build->add_option("--camera-file", b->camera_file, "real cameras (JSON: R, T, f, c, k, p) instead of virtual ones");
  build->add_option("--camera-distance", b->distance, "virtual camera distance range MIN,MAX in metres")->delimiter(',');
  build->add_option("--camera-height", b->height, "virtual camera height range MIN,MAX in metres above the floor")->delimiter(',');
  build->add_option("--fps", b->fps, "target frame rate (default: keep the source rate)")->check(CLI::PositiveNumber);
  build->add_option("--subject-from", b->subject_from, "regex on the file name; its first group is the subject");
  build->add_option("--action-from", b->action_from, "regex on the file name; its first group is the action");
  build->add_option("--manifest", b->manifest, "CSV with columns file, subject (or actor), action (or motion_class)");
  build->add_option("--max-gap", b->max_gap, "longest gap (source frames) filled by cubic interpolation")->check(CLI::NonNegativeNumber);
  build->add_option("--smooth-window", b->smooth_window, "Savitzky-Golay window (odd, source frames; 0 = off)");
  build->add_option("--smooth-order", b->smooth_order, "Savitzky-Golay polynomial order");
  build->add_option("--twist", b->twist, "twist label method: swing (swing-twist) or stones (STONES projection)")
      ->check(CLI::IsMember({"swing", "stones"}));
  build->add_option("--max-twist-speed", b->max_twist_speed, "deg/s above which a label step is a discontinuity")->check(CLI::PositiveNumber);
  build->add_flag("--no-repair", b->no_repair, "detect and mask label discontinuities but do not repair branch flips");
  build->add_option("--noise-px", b->noise_px, "Gaussian noise (pixels) added to the 2D keypoints")->check(CLI::NonNegativeNumber);
  build->add_option("--dropout", b->dropout, "probability of dropping a 2D keypoint (NaN)")->check(CLI::Range(0.0, 1.0));
  build->add_option("--seed", b->seed, "seed for virtual cameras and noise");
  build->add_flag("--scale-normalise", b->scale, "also divide the normalised keypoints by the subject's size");
  build->add_flag("--no-motion", b->no_motion, "do not store the skeleton motion (no BVH export from the dataset)");
  build->add_flag("--allow-truncated", b->allow_truncated, "read the complete frames of C3D files that end early");
  build->add_option("--threads", b->threads, "worker threads (default: all cores)");
  build->add_flag("--quiet,-q", b->quiet, "no progress bar");
  add_recording_flags(build, b->rec);
  build->callback([b] { run_build(*b); });

  struct InfoFlags {
    std::string input;
    bool json = false;
    RecordingFlags rec;
  };
  auto i = std::make_shared<InfoFlags>();
  auto* info = data_cmd->add_subcommand("info", "Describe a dataset (.h5) or one recording (.c3d .bvh .amc .trc .csv)");
  info->add_option("input", i->input, "dataset or recording")->required();
  info->add_flag("--json", i->json, "one JSON object on stdout");
  add_recording_flags(info, i->rec);
  info->callback([i] {
    if (!fs::is_regular_file(i->input)) throw DataError(i->input + ": no such file");
    const nlohmann::json j = data::is_hdf5(i->input) ? data::dataset_info(i->input)
                             : !data::recording_format(i->input).empty()
                                 ? data::recording_info(i->input, i->rec.options())
                                 : throw DataError(i->input + ": not a dataset (.h5) nor a supported recording (.c3d .bvh .amc .trc .csv)");
    if (j.contains("warnings"))
      for (const auto& w : j["warnings"]) std::cerr << "stickbot: warning: " << w.get<std::string>() << "\n";
    if (j.contains("warning")) std::cerr << "stickbot: warning: " << j["warning"].get<std::string>() << "\n";
    if (i->json) std::printf("%s\n", j.dump().c_str());
    else std::printf("%s", data::format_info_text(j).c_str());
  });

  struct ExportFlags {
    std::string input, out, format, units = "m", order = "ZXY";
    std::vector<std::string> subjects, sequences;
    double fps = 0;
    RecordingFlags rec;
  };
  auto e = std::make_shared<ExportFlags>();
  auto* exp = data_cmd->add_subcommand("export", "Dataset or recording -> bvh, csv or npz (numpy)");
  exp->add_option("input", e->input, "dataset (.h5) or recording")->required();
  exp->add_option("--format", e->format, "bvh, csv or npz")->required()->check(CLI::IsMember({"bvh", "csv", "npz"}));
  exp->add_option("--out,-o", e->out, "output file")->required();
  exp->add_option("--subjects", e->subjects, "dataset: only these subjects (comma-separated)")->delimiter(',');
  exp->add_option("--sequence", e->sequences, "dataset: only these sequences (repeat or comma-separate)")->delimiter(',');
  exp->add_option("--bvh-units", e->units, "BVH length unit: m, cm, mm, in");
  exp->add_option("--fps", e->fps, "recording: resample to this rate first")->check(CLI::PositiveNumber);
  exp->add_option("--rotation-order", e->order, "BVH Euler channel order, e.g. ZXY");
  add_recording_flags(exp, e->rec);
  exp->callback([e] {
    data::ExportOptions o;
    o.format = e->format;
    o.subjects = e->subjects;
    o.sequences = e->sequences;
    o.metres_per_unit = data::parse_length_unit(e->units);
    o.fps = e->fps;
    o.rotation_order = e->order;
    o.recording = e->rec.options();
    if (!fs::is_regular_file(e->input)) throw DataError(e->input + ": no such file");
    std::fprintf(stderr, "%s\n", data::export_data(e->input, e->out, o).c_str());
  });
}

}  // namespace stickbot::cli
