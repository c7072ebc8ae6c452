// `stickbot bench infer`: the real-time chain of `stickbot infer` (infer/runtime/pipeline.h), one
// frame at a time on one thread, with the paper-sized models: Martinez et al.'s lifting network
// (configs/martinez.json, 1024 wide, 2 residual blocks: ~4.3M weights) and the STONES rotation
// network (configs/stones.json), untrained (seeded random weights: a frame costs the same).
//
// Per frame the measured span is what the live loop does between a line arriving and its
// command being ready: parse the JSON line, validate, [lift], [rot], Kalman filter, warm-started
// IK, safety layer, format the command line. Cases (JSON lines of cli/bench_json.h, "case"):
//   <robot>_3d_ik                 3D keypoints -> filter -> IK -> safety
//   <robot>_2d_lift_rot_ik        2D pixels -> lift -> rot -> filter -> IK -> safety
//   <robot>_2d_lift_rot_ik_<H>hz  the same, frames released at H Hz (default 120) for --seconds;
//                                 latency from a frame's release to its command (queueing and
//                                 wake-up included), frames dropped when a newer one was already
//                                 waiting (as the UDP input does), frames_per_s = commands / s;
//                                 the wait mirrors stickbot infer's for a live input: asleep until
//                                 --wake-ahead-ms before the release, then the models' weights are
//                                 warmed and the release is awaited awake (infer/runtime/
//                                 stream_loop.h); --wake-ahead-ms 0: asleep until the release;
//                                 --spin: awake the whole period
// what: latency_us_p50, latency_us_p99, frames_per_s. The motion is a synthetic stick24 person
// swinging its arms and squatting; 2D frames are its pixels in an upright camera 3 m away, and
// the lifting model's output statistics put its lifted poses around that person, 2 cm apart
// from frame to frame, so the IK tracks real motion.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>
#include <time.h>
#include <unistd.h>

#include "cli/bench_json.h"
#include "cli/commands.h"
#include "infer/runtime/command_writer.h"
#include "infer/runtime/frame_parser.h"
#include "infer/runtime/latency_histogram.h"
#include "infer/runtime/model_files.h"
#include "infer/runtime/pipeline.h"
#include "infer/runtime/robot_setup.h"
#include "nn/gemm.h"

namespace stickbot::cli {

namespace {

using namespace stickbot::infer;
using clock_type = std::chrono::steady_clock;
namespace fs = std::filesystem;

struct BenchInferOptions {
  std::string robot = "g1", map, lift = "martinez", rot = "stones";
  double seconds = 3, hz = 120, wake_ahead_ms = 1.0;
  int threads = 1, frames = 600;
  bool json = false, auto_map = false, spin = false, float_weights = false;
};

// stick24 (models/keypoints/stick24.json order), z up, metres, 30 fps motion clock.
std::vector<Eigen::Vector3d> stick24_pose(double s) {
  const double a = 0.6 - 0.6 * std::cos(2.0 * s);
  const double dz = -0.08 * (0.5 - 0.5 * std::cos(1.3 * s));
  const double knee = 0.35 * (0.5 - 0.5 * std::cos(1.3 * s));
  auto arm = [&](double side, double len) { return Eigen::Vector3d(len * std::sin(a), side * 0.18, 1.40 + dz - len * std::cos(a)); };
  std::vector<Eigen::Vector3d> p(24);
  p[0] = {0, 0, 0.95 + dz};
  p[1] = {0, 0, 1.15 + dz};
  p[2] = {0, 0, 1.42 + dz};
  p[17] = {0, 0, 1.72 + dz};
  for (int side = 0; side < 2; ++side) {
    const double sg = side == 0 ? 1.0 : -1.0;
    const int o = side == 0 ? 3 : 7;
    p[size_t(o)] = {0, sg * 0.18, 1.40 + dz};
    p[size_t(o + 1)] = arm(sg, 0.28);
    p[size_t(o + 2)] = arm(sg, 0.53);
    p[size_t(o + 3)] = arm(sg, 0.61);
    p[side == 0 ? 18 : 20] = arm(sg, 0.68);
    p[side == 0 ? 19 : 21] = arm(sg, 0.58) + Eigen::Vector3d(0.04, 0, 0);
    const int h = side == 0 ? 11 : 14;
    p[size_t(h)] = {0, sg * 0.09, 0.90 + dz};
    p[size_t(h + 1)] = {0.01 + 0.2 * std::sin(knee), sg * 0.09, 0.50 + dz * 0.5};
    p[size_t(h + 2)] = {0, sg * 0.09, 0.08};
    p[side == 0 ? 22 : 23] = {0.14, sg * 0.09, 0.02};
  }
  return p;
}

// Pixels in an upright camera at x = -3 m, 1 m high, looking along +x (upright_camera()'s axes), f = 1000 px.
Eigen::Vector2d pixel(const Eigen::Vector3d& w) {
  const double depth = w.x() + 3.0;
  return {500 - 1000 * w.y() / depth, 500 - 1000 * (w.z() - 1.0) / depth};
}

std::vector<std::string> stream_lines(int frames, int dims, double fps) {
  std::vector<std::string> lines;
  for (int t = 0; t < frames; ++t) {
    nlohmann::json row = nlohmann::json::array();
    for (const auto& p : stick24_pose(t / 30.0)) {
      if (dims == 3) row.push_back({p.x(), p.y(), p.z()});
      else {
        const Eigen::Vector2d uv = pixel(p);
        row.push_back({uv.x(), uv.y(), 0.95});
      }
    }
    lines.push_back(nlohmann::json({{"t", t / fps}, {dims == 3 ? "keypoints3d" : "keypoints2d", row}}).dump());
  }
  return lines;
}

struct Chain {
  std::unique_ptr<Pipeline> pipeline;
  std::unique_ptr<FrameParser> parser;
  std::unique_ptr<CommandWriter> writer;
  InputFrame frame;
  long rejected_lines = 0;

  Chain(const RobotSetup& robot, const PipelineOptions& o) {
    pipeline = std::make_unique<Pipeline>(robot.model, robot.map, o);
    parser = std::make_unique<FrameParser>(InputFormat::JsonLines, pipeline->keypoint_set(), o.dims);
    writer = std::make_unique<CommandWriter>(CommandFormat::Json, robot.model.name, o.fps, pipeline->joint_names());
    frame.resize(pipeline->keypoints());
  }
  // One line through the whole chain; true when a command came out.
  bool run(const std::string& line) {
    const ParseResult r = parser->parse(line.data(), line.data() + line.size(), frame);
    if (r.status != ParseStatus::Ok) {
      ++rejected_lines;
      return false;
    }
    const Command* c = pipeline->process(frame);
    if (!c) return false;
    size_t n = 0;
    const char* text = writer->format(*c, n);
    return n > 0 && text[0] == '{';
  }
};

nlohmann::json chain_extra(const Chain& c, const RobotSetup& robot, const BenchInferOptions& o, bool models, long lift_params,
                           long rot_params) {
  const PipelineCounters& k = c.pipeline->counters();
  nlohmann::json e = {{"robot", robot.model.name},  {"joints", robot.model.nq()}, {"keypoints", "stick24"},
                      {"filter", "kalman"},         {"limit_violations", k.limit_violations},
                      {"velocity_violations", k.velocity_violations},
                      {"tracking_error_m_mean", k.tracking_frames ? k.tracking_error_sum / double(k.tracking_frames) : 0.0},
                      {"gemm", nn::gemm_backend_name()}};
  if (models) {
    e["lift_config"] = o.lift;
    e["lift_params"] = lift_params;
    e["rot_config"] = o.rot;
    e["rot_params"] = rot_params;
    e["weights_precision"] = o.float_weights ? "f32" : "f16";
    e["weights"] = "untrained";
  }
  return e;
}

double thread_cpu_us() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e6 + double(ts.tv_nsec) * 1e-3;
}

// As fast as frames can go: p50 / p99 of the per-frame span, frames per second. The thread's CPU
// time per frame rides along (cpu_us_p50 / p99): on a shared machine it shows what the chain
// costs without the time other processes held the core.
void bench_free(const std::string& name, Chain& chain, const std::vector<std::string>& lines, const RobotSetup& robot,
                const BenchInferOptions& o, bool models, long lp, long rp) {
  for (int i = 0; i < 30; ++i) chain.run(lines[size_t(i) % lines.size()]);  // calibration and warm-up
  LatencyHistogram h, cpu;
  const auto t0 = clock_type::now();
  long n = 0;
  double total = 0;
  do {
    const std::string& line = lines[size_t(n) % lines.size()];
    const auto a = clock_type::now();
    const double c0 = thread_cpu_us();
    chain.run(line);
    const double c1 = thread_cpu_us();
    const auto b = clock_type::now();
    h.add(std::chrono::duration<double, std::micro>(b - a).count());
    cpu.add(c1 - c0);
    ++n;
    total = std::chrono::duration<double>(b - t0).count();
  } while (total < o.seconds);
  const nlohmann::json extra = chain_extra(chain, robot, o, models, lp, rp);
  nlohmann::json e = extra;
  e["frames"] = n;
  e["latency_us_max"] = h.max();
  e["cpu_us_p50"] = cpu.percentile(50);
  e["cpu_us_p99"] = cpu.percentile(99);
  print_bench({"case", name, "latency_us_p50", 1, h.percentile(50), o.threads, e}, o.json);
  print_bench({"case", name, "latency_us_p99", 1, h.percentile(99), o.threads, e}, o.json);
  print_bench({"case", name, "frames_per_s", 1, double(n) / total, o.threads, e}, o.json);
}

// Frames released at o.hz: latency from release to command, drops when the chain falls behind.
void bench_paced(const std::string& name, Chain& chain, const std::vector<std::string>& lines, const RobotSetup& robot,
                 const BenchInferOptions& o, bool models, long lp, long rp) {
  for (int i = 0; i < 30; ++i) chain.run(lines[size_t(i) % lines.size()]);
  const long N = std::max(1L, long(std::lround(o.seconds * o.hz)));
  const double period = 1.0 / o.hz;
  LatencyHistogram h, cpu;
  long dropped = 0, out = 0;
  const auto t0 = clock_type::now() + std::chrono::milliseconds(5);
  auto release = [&](long i) { return t0 + std::chrono::duration_cast<clock_type::duration>(std::chrono::duration<double>(i * period)); };
  long i = 0;
  while (i < N) {
    const auto due = release(i);
    if (!o.spin && o.wake_ahead_ms > 0) {  // as the live loop: nap, warm, then wait awake
      std::this_thread::sleep_until(due - std::chrono::microseconds(long(std::lround(o.wake_ahead_ms * 1e3))));
      chain.pipeline->prefetch_models();
    }
    if (o.spin || o.wake_ahead_ms > 0) {
      while (clock_type::now() < due) {
      }
    } else {
      std::this_thread::sleep_until(due);
    }
    // every frame released by now is waiting: only the newest is processed (latest-only)
    const auto now = clock_type::now();
    long newest = i;
    while (newest + 1 < N && release(newest + 1) <= now) ++newest;
    dropped += newest - i;
    i = newest;
    const double c0 = thread_cpu_us();
    if (chain.run(lines[size_t(i) % lines.size()])) ++out;
    cpu.add(thread_cpu_us() - c0);
    h.add(std::chrono::duration<double, std::micro>(clock_type::now() - release(i)).count());
    ++i;
  }
  const double total = std::chrono::duration<double>(clock_type::now() - t0).count();
  nlohmann::json e = chain_extra(chain, robot, o, models, lp, rp);
  e["rate_hz"] = o.hz;
  e["frames_in"] = N;
  e["frames_dropped"] = dropped;
  e["latency_us_max"] = h.max();
  e["budget_us"] = 1e6 * period;
  e["wait"] = o.spin ? "spin" : o.wake_ahead_ms > 0 ? "wake_ahead" : "sleep";
  e["wake_ahead_ms"] = o.spin ? 0.0 : o.wake_ahead_ms;
  e["cpu_us_p50"] = cpu.percentile(50);
  e["cpu_us_p99"] = cpu.percentile(99);
  print_bench({"case", name, "latency_us_p50", 1, h.percentile(50), o.threads, e}, o.json);
  print_bench({"case", name, "latency_us_p99", 1, h.percentile(99), o.threads, e}, o.json);
  print_bench({"case", name, "frames_per_s", 1, double(out) / total, o.threads, e}, o.json);
}

void run(const BenchInferOptions& o) {
  nn::set_threads(o.threads);
  const RobotSetup robot = load_robot_setup(o.robot, o.map, o.auto_map);
  const std::string short_name = robot.model.name.rfind("g1", 0) == 0 ? "g1" : robot.model.name;
  const fs::path dir = fs::temp_directory_path() / ("stickbot-bench-infer-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  struct Cleanup {
    fs::path d;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(d, ec);
    }
  } cleanup{dir};

  PipelineOptions p;
  p.keypoints = "stick24";
  p.fps = o.hz;
  p.filter.kind = FilterKind::Kalman;
  p.half_weights = !o.float_weights;
  {  // 3D -> IK
    p.dims = 3;
    Chain chain(robot, p);
    bench_free(short_name + "_3d_ik", chain, stream_lines(o.frames, 3, o.hz), robot, o, false, 0, 0);
  }
  // the paper-sized models: the lifted pose sits around the person (root-relative camera frame)
  UntrainedModelSpec lift;
  lift.config = o.lift;
  lift.input_std = 300;  // pixels
  lift.output_std = 0.02;
  lift.mirror_cx = 500;  // pixel()'s principal point
  {
    const std::vector<Eigen::Vector3d> pose = stick24_pose(0);
    for (size_t k = 1; k < pose.size(); ++k) {  // root (SpineBase) left out, as the model outputs
      const Eigen::Vector3d r = pose[k] - pose[0];
      lift.output_mean.insert(lift.output_mean.end(), {-r.y(), -r.z(), r.x()});  // x right, y down, z forward
    }
  }
  UntrainedModelSpec rot;
  rot.config = o.rot;
  rot.input_std = 0.3;
  p.dims = 2;
  p.lift_model = (dir / "lift.h5").string();
  p.rot_model = (dir / "rot.h5").string();
  const long lift_params = write_untrained_model(p.lift_model, lift);
  const long rot_params = write_untrained_model(p.rot_model, rot);
  const std::vector<std::string> lines = stream_lines(o.frames, 2, o.hz);
  {
    Chain chain(robot, p);
    bench_free(short_name + "_2d_lift_rot_ik", chain, lines, robot, o, true, lift_params, rot_params);
  }
  {
    Chain chain(robot, p);
    bench_paced(short_name + "_2d_lift_rot_ik_" + std::to_string(long(std::lround(o.hz))) + "hz", chain, lines, robot, o, true,
                lift_params, rot_params);
  }
}

}  // namespace

void add_bench_infer(CLI::App& bench) {
  auto o = std::make_shared<BenchInferOptions>();
  auto* cmd = bench.add_subcommand("infer",
                                   "Real-time chain latency (stickbot infer per frame: parse, [lift], [rot], filter, IK, "
                                   "safety, format) with the paper-sized models, free-running and paced at --hz");
  cmd->add_option("--robot", o->robot, "URDF file or robot name (default g1)");
  cmd->add_option("--map", o->map, "retargeting map JSON (default: models/retarget/<robot>.map.json)");
  cmd->add_flag("--auto-map", o->auto_map, "derive the map from the robot's kinematic tree");
  cmd->add_option("--lift-config", o->lift, "lifting network recipe (configs/; default martinez, the paper's size)");
  cmd->add_option("--rot-config", o->rot, "rotation network recipe (configs/; default stones)");
  cmd->add_option("--seconds", o->seconds, "seconds per measurement (default 3)")->check(CLI::PositiveNumber);
  cmd->add_option("--hz", o->hz, "input rate of the paced case and the pipeline's fps (default 120)")->check(CLI::PositiveNumber);
  cmd->add_option("--frames", o->frames, "frames of the synthetic clip (cycled; default 600)")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", o->threads, "compute threads for the models (default 1)")->check(CLI::PositiveNumber);
  cmd->add_flag("--float-weights", o->float_weights,
                "run the models on their float weights instead of binary16 copies (as stickbot infer --float-weights)");
  cmd->add_option("--wake-ahead-ms", o->wake_ahead_ms,
                  "paced case: wake this long before each release and warm the models, as stickbot infer does "
                  "(default 1; 0 = sleep until the release)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--spin", o->spin, "paced case: wait for each frame by spinning instead of sleeping (a dedicated core)");
  cmd->add_flag("--json", o->json, "JSON lines like ../shared/bench peers");
  cmd->callback([o] { run(*o); });
}

}  // namespace stickbot::cli
