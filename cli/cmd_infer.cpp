// `stickbot infer`: keypoints stream in, robot joint commands out, frame by frame
// (infer/runtime/; the stream formats are in docs/formats-stream.md).
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "nn/gemm.h"
#include "infer/runtime/command_writer.h"
#include "infer/runtime/output_channel.h"
#include "infer/runtime/pipeline.h"
#include "infer/runtime/robot_setup.h"
#include "infer/runtime/run_stats.h"
#include "infer/runtime/stop_signal.h"
#include "infer/runtime/stream_loop.h"
#include "infer/runtime/stream_source.h"

namespace stickbot::cli {

namespace {

using namespace stickbot::infer;

struct InferCli {
  PipelineOptions p;
  std::string input = "-", input_format = "jsonl", robot, map, out = "-", format = "json", record, filter = "kalman";
  bool auto_map = false, pace = false, keep_all = false, stats = false, json = false, quiet = false;
  int dims = 0, threads = 1;
  double timeout = 0.5, wake_ahead_ms = 1.0;
};

void run(InferCli& o) {
  install_stop_handlers();
  nn::set_threads(o.threads);
  o.p.filter.kind = parse_filter_kind(o.filter);
  const InputFormat in_format = parse_input_format(o.input_format);
  o.p.dims = o.dims ? o.dims : (in_format == InputFormat::OpenPose || !o.p.lift_model.empty()) ? 2 : 3;
  if (in_format == InputFormat::OpenPose && o.p.dims != 2) throw std::invalid_argument("OpenPose keypoints are 2D: --dims 2");
  const CommandFormat out_format = parse_command_format(o.format);

  const RobotSetup robot = load_robot_setup(o.robot, o.map, o.auto_map);
  Pipeline pipeline(robot.model, robot.map, o.p);
  std::unique_ptr<StreamSource> source = open_stream_source(o.input, !o.keep_all);
  std::unique_ptr<OutputChannel> out = open_output_channel(o.out);
  std::unique_ptr<OutputChannel> record;
  std::unique_ptr<CommandWriter> record_writer;
  if (!o.record.empty()) {
    record = open_output_channel(o.record);
    record_writer = std::make_unique<CommandWriter>(CommandFormat::UnitreeCsv, robot.model.name, o.p.fps, pipeline.joint_names());
  }
  CommandWriter writer(out_format, robot.model.name, o.p.fps, pipeline.joint_names());
  if (!o.quiet)
    std::cerr << "stickbot infer: " << source->describe() << " (" << o.input_format << ", " << pipeline.describe() << ") -> "
              << out->describe() << " (" << o.format << ")" << (record ? ", recording " + o.record : std::string()) << "\n";
  const std::string header = writer.header();
  out->write(header.data(), header.size());

  LoopOptions lo;
  lo.format = in_format;
  lo.timeout_s = o.timeout;
  lo.pace = o.pace;
  lo.quiet = o.quiet;
  lo.wake_ahead_s = o.wake_ahead_ms * 1e-3;
  const LoopResult res = run_stream_loop(pipeline, *source, *out, writer, record.get(), record_writer.get(), lo);
  if (res.signal && !o.quiet) std::cerr << "stickbot infer: stopped by signal " << res.signal << "\n";
  if (res.output_closed && !o.quiet) std::cerr << "stickbot infer: the output closed; stopping\n";
  if (o.stats) {
    if (o.json) std::fprintf(stderr, "%s\n", stats_json(pipeline.counters(), res).dump().c_str());
    else std::fprintf(stderr, "%s\n", stats_text(pipeline.counters(), res).c_str());
  }
}

}  // namespace

void add_infer_command(CLI::App& app) {
  auto o = std::make_shared<InferCli>();
  auto* cmd = app.add_subcommand(
      "infer",
      "Real time: a keypoints stream (stdin, file, OpenPose folder or UDP) -> [lifting model] -> [rotation model] -> "
      "filter -> warm-started retargeting IK -> safety layer -> joint commands (stdout, file or UDP). Formats: "
      "docs/formats-stream.md");
  cmd->add_option("--input", o->input, "'-' (stdin, default), FILE, an OpenPose --write_json FOLDER, or udp://127.0.0.1:PORT");
  cmd->add_option("--input-format", o->input_format, "jsonl (default) | csv | openpose (BODY_25)")
      ->check(CLI::IsMember({"jsonl", "json", "csv", "openpose"}));
  cmd->add_option("--keypoints", o->p.keypoints, "the stream's keypoint set: coco17 | h36m17 | stick24 | blazepose33 | FILE.json")
      ->required();
  cmd->add_option("--dims", o->dims, "3: world keypoints in metres; 2: pixels (needs --lift-model). Default: 2 with a lifting "
                                     "model or OpenPose, else 3")
      ->check(CLI::IsMember({2, 3}));
  cmd->add_option("--up", o->p.up, "vertical axis of 3D keypoints (x, y, z; default z)")->check(CLI::IsMember({"x", "y", "z"}));
  cmd->add_option("--fps", o->p.fps, "input and command rate in Hz (the IK's and the velocity limits' time step; default 30)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--robot", o->robot, "URDF file or robot name (g1, g1_23dof, h1, nao, pepper)")->required();
  cmd->add_option("--map", o->map, "retargeting map JSON (default: models/retarget/<robot>.map.json)");
  cmd->add_flag("--auto-map", o->auto_map, "derive the map from the robot's kinematic tree");
  cmd->add_option("--lift-model", o->p.lift_model, "lifting model.h5 (stickbot train, task lift): 2D -> 3D");
  cmd->add_option("--rot-model", o->p.rot_model, "rotation model.h5 (task rot or rot2d): limb twists that turn the palms");
  cmd->add_option("--camera", o->p.camera_file,
                  "camera JSON (data/camera.h) of the 2D stream, for lifted poses; default: an upright camera looking "
                  "horizontally");
  cmd->add_option("--camera-index", o->p.camera_index, "which camera of --camera (default 0)");
  cmd->add_option("--camera-up", o->p.camera_up, "vertical axis of the --camera file's world (default y)")
      ->check(CLI::IsMember({"x", "y", "z"}));
  cmd->add_flag("--carry-state", o->p.carry_state,
                "carry recurrent state across frames instead of re-running the model's training window");
  cmd->add_flag("--float-weights", [o](int64_t) { o->p.half_weights = false; },
                "run the models on their float weights; by default they read binary16 copies (half the bytes per frame, "
                "outputs within ~1e-3 relative)");
  cmd->add_option("--filter", o->filter, "kalman (default) | one-euro | none")
      ->check(CLI::IsMember({"kalman", "one-euro", "none", "off"}));
  cmd->add_option("--kalman-accel", o->p.filter.kalman_acceleration, "Kalman process noise: acceleration std (m/s^2, 30)");
  cmd->add_option("--kalman-noise", o->p.filter.kalman_measurement, "Kalman measurement std (m, 0.02)");
  cmd->add_option("--one-euro-min-cutoff", o->p.filter.one_euro_min_cutoff, "One-Euro minimum cutoff (Hz, 1.5)");
  cmd->add_option("--one-euro-beta", o->p.filter.one_euro_beta, "One-Euro speed coefficient (0.5)");
  cmd->add_option("--gate-speed", o->p.filter.gate_speed, "outlier gate (m/s, 15; 0 = off; not applied with --filter none)");
  cmd->add_option("--min-confidence", o->p.min_confidence, "keypoints below this confidence are missing (0.3)");
  cmd->add_option("--hold-frames", o->p.hold_frames,
                  "hold / extrapolate a missing keypoint at most this many frames, then freeze its limbs (6)");
  cmd->add_option("--lookahead", o->p.lookahead_s,
                  "foot-lift look-ahead in seconds (0 = off, default): commands come this much later, and the balance "
                  "shifts weight off a foot before it lifts as `stickbot retarget --lift-lookahead` does")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-accel", o->p.safety.max_acceleration, "joint acceleration clamp (rad/s^2; 0 = off, default)");
  cmd->add_option("--velocity-scale", o->p.safety.velocity_scale, "fraction of the URDF velocity limits allowed (1)");
  cmd->add_option("--default-joint-speed", o->p.safety.default_velocity, "limit for joints without a URDF velocity (rad/s, 6)");
  cmd->add_option("--max-base-speed", o->p.safety.max_base_speed, "floating base speed clamp (m/s, 5)");
  cmd->add_option("--max-base-rate", o->p.safety.max_base_rate, "floating base turn-rate clamp (rad/s, 12)");
  cmd->add_option("--out", o->out, "'-' (stdout, default), FILE, or udp://HOST:PORT (a datagram per command)");
  cmd->add_option("--format", o->format, "json (JSON Lines, default) | csv | unitree-csv")
      ->check(CLI::IsMember({"json", "jsonl", "csv", "unitree-csv"}));
  cmd->add_option("--record", o->record, "also write every command to FILE in the unitree-csv layout");
  cmd->add_option("--timeout", o->timeout,
                  "seconds of input silence before holding the last safe pose (live inputs; 0.5; 0 = never)");
  cmd->add_option("--wake-ahead-ms", o->wake_ahead_ms,
                  "live inputs: wake this long before the next frame is due (1/fps after the last), warm the models "
                  "and poll until it comes, so it is not delayed by waking up (default 1; 0 = always sleep)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--pace", o->pace, "release file frames at their time stamps (replay in real time)");
  cmd->add_flag("--keep-all", o->keep_all, "UDP: process every datagram, even when newer ones are waiting");
  cmd->add_flag("--stats", o->stats, "at exit, print latency p50/p99/max, frames in/out/held/dropped, rejections to stderr");
  cmd->add_flag("--json", o->json, "--stats as one JSON object");
  cmd->add_option("--threads", o->threads, "compute threads for the models (default 1)")->check(CLI::PositiveNumber);
  cmd->add_flag("-q,--quiet", o->quiet, "no log lines on stderr (the --stats report still prints)");
  cmd->callback([o] { run(*o); });
}

}  // namespace stickbot::cli
