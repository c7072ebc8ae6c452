// `stickbot render`: a clip, a robot trajectory, or both side by side -> MP4 + contact-sheet PNG
// (infer/render/render.h).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/commands.h"
#include "infer/render/render.h"
#include "infer/render/render_inputs.h"
#include "infer/render/trajectory_reader.h"
#include "infer/robot/robot_library.h"

namespace stickbot::cli {

namespace {

using namespace stickbot::infer;
using namespace stickbot::infer::render;

struct RenderCliOptions {
  std::vector<std::string> inputs;
  std::string out, png, robot, title;
  HumanInputOptions human;
  RenderOptions render;
  double trajectory_fps = 30;
  bool json = false, quiet = false;
};

std::string file_size(const std::string& path) {
  std::error_code ec;
  const double mb = double(std::filesystem::file_size(path, ec)) / 1e6;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f MB", ec ? 0.0 : mb);
  return buf;
}

void run(RenderCliOptions o) {
  if (o.out.empty() && o.png.empty()) throw std::invalid_argument("render: give --out x.mp4 and/or --png sheet.png");
  std::string human_path, trajectory_path;
  for (const auto& in : o.inputs) {
    std::string& slot = classify_input(in) == InputKind::Human ? human_path : trajectory_path;
    if (!slot.empty())
      throw std::invalid_argument(in + ": two " + std::string(&slot == &human_path ? "clips" : "trajectories") +
                                  " given (" + slot + "); render takes one clip and/or one trajectory");
    slot = in;
  }
  if (!trajectory_path.empty() && o.robot.empty())
    throw std::invalid_argument(trajectory_path + ": a trajectory needs its robot: --robot NAME|URDF");
  if (trajectory_path.empty() && !o.robot.empty())
    throw std::invalid_argument("--robot " + o.robot + ": no trajectory given (write one with stickbot retarget --out traj.csv)");
  // Check the outputs before the (slow) loading.
  render::validate_options(o.render, o.out, o.png);

  std::optional<HumanFrames> human;
  if (!human_path.empty()) human = load_human_frames(human_path, o.human);
  RobotModel model;
  Trajectory trajectory;
  if (!trajectory_path.empty()) {
    model = load_urdf_file(resolve_robot(o.robot).urdf, {false});
    trajectory = read_trajectory(trajectory_path, model, o.trajectory_fps);
  }
  RenderOptions ro = o.render;
  ro.progress = !o.quiet;
  if (ro.title.empty()) ro.title = o.title;
  if (ro.title.empty()) {
    if (human) ro.title = human->label;
    if (!trajectory_path.empty()) ro.title += (human ? " -> " : "") + model.name;
  }
  if (!o.quiet) {
    if (human) std::cerr << "stickbot render: " << human_path << " (" << human->label << "): " << human->frames << " frames at " << human->fps << " fps, "
                         << human->num_keypoints() << " keypoints\n";
    if (!trajectory_path.empty())
      std::cerr << "stickbot render: " << trajectory_path << ": " << trajectory.frames() << " frames at " << trajectory.fps
                << " fps, " << model.name << " (" << model.nq() << " joints)\n";
  }
  RenderSummary s;
  if (human && !trajectory_path.empty()) s = render_side_by_side(*human, model, trajectory, ro, o.out, o.png);
  else if (human) s = render_human(*human, ro, o.out, o.png);
  else s = render_robot(model, trajectory, ro, o.out, o.png);

  if (!o.quiet) {
    std::cerr << "stickbot render: " << s.frames << " frames " << s.width << "x" << s.height << " at " << s.fps << " fps in "
              << s.seconds << " s";
    if (!o.out.empty()) std::cerr << "; " << s.video << " (" << s.codec << ", " << file_size(s.video) << ")";
    if (!o.png.empty()) std::cerr << "; " << o.png << " (" << s.sheet_width << "x" << s.sheet_height << ", " << file_size(o.png) << ")";
    std::cerr << "\n";
  }
  if (o.json) {
    nlohmann::json j = {{"frames", s.frames}, {"width", s.width}, {"height", s.height}, {"fps", s.fps},
                        {"codec", s.codec},   {"seconds", s.seconds}};
    if (!o.out.empty()) j["mp4"] = s.video;  // x.avi when the build could only write Motion JPEG
    if (!o.png.empty()) j["png"] = o.png, j["sheet_width"] = s.sheet_width, j["sheet_height"] = s.sheet_height;
    std::printf("%s\n", j.dump().c_str());
  }
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderCliOptions>();
  auto* cmd = app.add_subcommand("render", "Draw a clip and/or a robot trajectory side by side: MP4 + contact-sheet PNG");
  cmd->add_option("inputs", o->inputs,
                  "a clip (.bvh, .amc with --asf, dataset .h5 with --sequence, keypoint .json) and/or a trajectory "
                  "from stickbot retarget (.csv, .json, .h5; needs --robot)")
      ->required()
      ->expected(1, 2);
  cmd->add_option("--out,-o", o->out, "video file (.mp4, H.264; Motion JPEG .avi beside it if this OpenCV cannot encode MP4)");
  cmd->add_option("--png", o->png, "contact sheet: evenly spaced frames in a grid (.png)");
  cmd->add_option("--robot", o->robot, "robot of the trajectory: URDF file or name (g1, g1_23dof, h1, nao, pepper)");
  cmd->add_option("--asf", o->human.asf, "ASF skeleton for an AMC clip (default: found beside it)");
  cmd->add_option("--sequence", o->human.sequence, "sequence name inside a dataset (.h5)");
  cmd->add_option("--keypoints", o->human.keypoints, "keypoint set drawn for BVH/AMC clips (stick24, h36m17, coco17, blazepose33)");
  cmd->add_option("--map", o->human.map, "skeleton map for BVH/AMC clips: acclaim, bandai, a JSON path, or auto");
  cmd->add_option("--input-fps", o->human.amc_fps, "frame rate of AMC clips (default: the name's _<fps>, else 120)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--trajectory-fps", o->trajectory_fps, "frame rate of a unitree-csv trajectory (it stores none)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--fps", o->render.fps, "video frame rate")->check(CLI::Range(1.0, 240.0));
  cmd->add_option("--width", o->render.width, "frame width in pixels (even)")->check(CLI::Range(64, 7680));
  cmd->add_option("--height", o->render.height, "frame height in pixels (even)")->check(CLI::Range(64, 4320));
  cmd->add_option("--title", o->title, "title on every frame (default: clip -> robot)");
  cmd->add_option("--sheet-frames", o->render.sheet_frames, "frames on the contact sheet")->check(CLI::Range(1, 400));
  cmd->add_option("--sheet-columns", o->render.sheet_columns, "columns of the contact sheet")->check(CLI::Range(1, 40));
  cmd->add_option("--azimuth", o->render.view.azimuth_deg, "view direction, degrees from the figures' front (+ = towards the robot)");
  cmd->add_option("--elevation", o->render.view.elevation_deg, "view elevation, degrees")->check(CLI::Range(-30.0, 80.0));
  cmd->add_flag("--json", o->json, "print a summary (frames, size, codec, files) on stdout");
  cmd->add_flag("--quiet,-q", o->quiet, "no progress or summary on stderr");
  cmd->callback([o] { run(*o); });
}

}  // namespace stickbot::cli
