// `stickbot retarget`: human motion (ASF/AMC, BVH, keypoint JSON) -> robot joint trajectory.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "data/amc.h"
#include "data/asf.h"
#include "data/atomic_file.h"
#include "data/bvh.h"
#include "infer/retarget/auto_map.h"
#include "infer/retarget/human_from_clip.h"
#include "infer/retarget/human_from_dataset.h"
#include "infer/retarget/human_motion_io.h"
#include "infer/retarget/metrics.h"
#include "infer/retarget/retargeter.h"
#include "infer/retarget/trajectory_io.h"
#include "infer/robot/robot_library.h"

namespace stickbot::cli {

namespace {

using namespace stickbot::infer;

struct RetargetCliOptions {
  std::string input, asf, sequence, robot, map, out, format = "unitree-csv", metrics, scaling;
  bool auto_map = false, offline = false, json = false, no_balance = false;
  double fps = 30, input_fps = 120, balance_weight = -1, lift_lookahead = -1, base_speed = -1, base_turn_rate = -1;
  int calib_frame = 0;
  RetargetOptions offline_defaults;  // the --offline-* values
};

std::string extension(const std::string& p) {
  std::string e = std::filesystem::path(p).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

HumanMotion load_input(const RetargetCliOptions& o) {
  const std::string ext = extension(o.input);
  if (ext == ".amc") {
    if (o.asf.empty()) throw std::invalid_argument(o.input + ": an AMC clip needs its skeleton: --asf FILE.asf");
    const data::AcclaimSkeleton asf = data::read_asf(o.asf);
    return human_motion_from_clip(data::read_amc(o.input, asf, o.input_fps));
  }
  if (ext == ".bvh") return human_motion_from_clip(data::bvh_to_clip(data::read_bvh(o.input)));
  if (ext == ".json") return read_human_motion_json(o.input);
  if (ext == ".h5") return human_motion_from_dataset(o.input, o.sequence);
  throw std::invalid_argument(o.input + ": unknown input type (expected .amc with --asf, .bvh, .h5 with --sequence, or .json keypoints)");
}

void run(const RetargetCliOptions& o) {
  const RobotSpec spec = resolve_robot(o.robot);
  RetargetMap map;
  RobotModel model;
  if (o.auto_map) {
    if (!o.map.empty()) throw std::invalid_argument("--map and --auto-map exclude each other");
    const RobotModel probe = load_urdf_file(spec.urdf, {false});
    map = auto_map(probe, detect_limbs(probe));
  } else {
    const std::string path = o.map.empty() ? spec.map : o.map;
    if (path.empty())
      throw std::invalid_argument("robot '" + o.robot + "' has no default map in models/retarget: pass --map FILE or --auto-map");
    map = load_map_file(path);
  }
  if (!o.scaling.empty()) map.scaling = parse_scaling(o.scaling);
  if (o.no_balance) map.balance = false;
  if (o.balance_weight >= 0) map.balance_weight = o.balance_weight;
  if (o.base_speed >= 0) map.base_speed = o.base_speed;
  if (o.base_turn_rate >= 0) map.base_turn_rate = o.base_turn_rate;
  model = load_urdf_file(spec.urdf, {map.floating_base});
  map.bind(model);
  const TrajectoryFormat format = parse_trajectory_format(o.format);

  HumanMotion motion = load_input(o);
  std::cerr << "stickbot retarget: " << motion.frames << " frames at " << motion.fps << " fps, " << motion.num_keypoints()
            << " keypoints -> " << model.name << " (" << model.nq() << " DoF" << (model.floating_base ? " + floating base" : "")
            << "), " << scaling_name(map.scaling) << " scaling" << (o.offline ? ", offline" : "") << "\n";
  RetargetOptions ro;
  ro.fps = o.fps;
  ro.calibration_frame = o.calib_frame;
  ro.offline = o.offline;
  ro.offline_iterations = o.offline_defaults.offline_iterations;
  ro.offline_velocity_weight = o.offline_defaults.offline_velocity_weight;
  ro.offline_acceleration_weight = o.offline_defaults.offline_acceleration_weight;
  ro.offline_jerk_weight = o.offline_defaults.offline_jerk_weight;
  ro.offline_velocity_limit_weight = o.offline_defaults.offline_velocity_limit_weight;
  if (o.lift_lookahead >= 0) ro.lift_lookahead_s = o.lift_lookahead;
  const RetargetResult res = retarget_sequence(model, map, motion, ro);
  // the task layout for metrics (same as the solver's)
  Retargeter layout(model, map, motion.names, motion.twist_names, o.fps);
  nlohmann::json metrics = compute_metrics(model, layout.tasks(), res.record, res.trajectory, res.seconds);
  metrics["robot"] = model.name;
  metrics["input"] = o.input;
  metrics["offline"] = o.offline;
  metrics["scaling"] = scaling_name(map.scaling);
  metrics["map"] = o.auto_map ? std::string("auto") : (o.map.empty() ? spec.map : o.map);
  if (!o.out.empty()) write_trajectory(o.out, res.trajectory, format);
  if (!o.metrics.empty()) data::write_file_atomic(o.metrics, metrics.dump(2) + "\n");
  if (o.json) std::printf("%s\n", metrics.dump().c_str());
  std::cerr << "stickbot retarget: keypoint error " << metrics["keypoint_err_m_mean"].get<double>() * 100 << " cm mean, hand "
            << metrics["hand_err_m_mean"].get<double>() * 100 << " cm, " << metrics["limit_violations"].get<long>()
            << " limit / " << metrics["velocity_violations"].get<long>() << " velocity violations, "
            << metrics["frames_per_s"].get<double>() << " frames/s\n";
}

}  // namespace

void add_retarget_command(CLI::App& app) {
  auto o = std::make_shared<RetargetCliOptions>();
  auto* cmd = app.add_subcommand("retarget", "Human motion -> robot joint trajectory (whole-body IK with limits and balance)");
  cmd->add_option("--input", o->input, "clip.amc (with --asf), clip.bvh, ds.h5 (with --sequence), or keypoints.json")->required();
  cmd->add_option("--asf", o->asf, "ASF skeleton for an AMC clip");
  cmd->add_option("--sequence", o->sequence, "sequence name inside a dataset (.h5)");
  cmd->add_option("--robot", o->robot, "URDF file or robot name (g1, g1_23dof, h1, nao, pepper)")->required();
  cmd->add_option("--map", o->map, "retargeting map JSON (default: models/retarget/<robot>.map.json)");
  cmd->add_flag("--auto-map", o->auto_map, "derive the map from the robot's kinematic tree");
  cmd->add_flag("--offline", o->offline, "refine the whole sequence at once (smoother; CHOLMOD)");
  RetargetOptions& od = o->offline_defaults;
  cmd->add_option("--offline-iterations", od.offline_iterations, "Gauss-Newton iterations of --offline")
      ->check(CLI::PositiveNumber)->capture_default_str();
  struct Weight {
    const char* flag;
    double RetargetOptions::*field;
    const char* help;
  };
  const Weight weights[] = {
      {"--offline-velocity-weight", &RetargetOptions::offline_velocity_weight,
       "--offline cost weight of |x_t - x_{t-1}|^2, per (rad/frame)^2"},
      {"--offline-acceleration-weight", &RetargetOptions::offline_acceleration_weight,
       "--offline cost weight of the second difference squared, per (rad/frame^2)^2"},
      {"--offline-jerk-weight", &RetargetOptions::offline_jerk_weight,
       "--offline cost weight of the third difference (jerk) squared, per (rad/frame^3)^2"},
      {"--offline-velocity-limit-weight", &RetargetOptions::offline_velocity_limit_weight,
       "--offline penalty weight of a joint step beyond its velocity limit, per (rad/frame)^2 (the result is clipped to "
       "the limits anyway)"}};
  for (const Weight& w : weights) cmd->add_option(w.flag, od.*w.field, w.help)->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--fps", o->fps, "output frame rate")->check(CLI::PositiveNumber);
  cmd->add_option("--input-fps", o->input_fps, "frame rate of AMC clips (HDM05: 120)")->check(CLI::PositiveNumber);
  cmd->add_option("--calib-frame", o->calib_frame, "frame (at --fps) used for scaling calibration");
  cmd->add_option("--scaling", o->scaling, "override the map: per_limb | height | shoulder_width | none");
  cmd->add_flag("--no-balance", o->no_balance, "disable the CoM support-polygon correction");
  cmd->add_option("--balance-weight", o->balance_weight, "override the map's CoM correction weight");
  cmd->add_option("--lift-lookahead", o->lift_lookahead, "seconds over which weight shifts off a foot before it lifts (0: off)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--base-speed", o->base_speed,
                  "override the map: floating-base speed bound per world axis, m/s (0: unbounded; the metrics report base_speed_m_s_max)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--base-turn-rate", o->base_turn_rate, "override the map: floating-base turn-rate bound per world axis, rad/s (0: unbounded)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", o->out, "trajectory file (written whole or not at all)");
  cmd->add_option("--format", o->format, "unitree-csv | csv | json | h5")
      ->check(CLI::IsMember({"unitree-csv", "csv", "json", "h5"}));
  cmd->add_option("--metrics", o->metrics, "metrics JSON file");
  cmd->add_flag("--json", o->json, "print the metrics summary on stdout");
  cmd->callback([o] { run(*o); });
}

}  // namespace stickbot::cli
