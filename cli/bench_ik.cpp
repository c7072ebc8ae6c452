// `stickbot bench ik`: whole-body retargeting IK speed (frames/s, per-frame latency) on a
// synthetic 15-task case and on the realistic one — the full G1 map (18 positions, 8 directions,
// two foot contacts, balance) driven by HDM05 clips from ../shared (or --shared DIR; skipped
// when absent) — and a single-chain pose IK comparable with ../shared/bench/kdl_peer.cpp ikbench.
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <thread>
#include <time.h>

#include "cli/bench_json.h"
#include "cli/commands.h"
#include "cli/shared_dir.h"
#include "infer/ik/ik_solver.h"
#include "infer/kinematics/forward_kinematics.h"
#include "data/amc.h"
#include "data/asf.h"
#include "infer/retarget/human_from_clip.h"
#include "infer/retarget/retargeter.h"
#include "infer/robot/robot_library.h"
#include "infer/robot/urdf_loader.h"

namespace stickbot::cli {

namespace {

using namespace stickbot::infer;
using clock_type = std::chrono::steady_clock;

struct BenchIkOptions {
  std::string robot = "g1", shared;
  int threads = 2, frames = 300, chain_solves = 2000;
  double seconds = 3;
  bool json = false;
};

const char* kTaskLinks[] = {"pelvis", "torso_link", "left_shoulder_roll_link", "right_shoulder_roll_link",
                            "left_elbow_link", "right_elbow_link", "left_wrist_yaw_link", "right_wrist_yaw_link",
                            "left_hip_roll_link", "right_hip_roll_link", "left_knee_link", "right_knee_link",
                            "left_ankle_roll_link", "right_ankle_roll_link", "left_wrist_roll_link"};

// A smooth whole-body motion in joint space (within limits) and its FK targets per frame.
struct Sequence {
  std::vector<std::vector<Eigen::Vector3d>> targets;
};

Sequence make_sequence(const RobotModel& m, const IkTasks& tasks, int frames, uint64_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 2 * M_PI);
  std::vector<double> phase(m.nq()), freq(m.nq());
  for (int i = 0; i < m.nq(); ++i) phase[i] = u(rng), freq[i] = 0.2 + 0.1 * (i % 5);
  RobotData d(m);
  Sequence s;
  for (int f = 0; f < frames; ++f) {
    const double t = f / 30.0;
    Eigen::VectorXd q(m.nq());
    for (int i = 0; i < m.nq(); ++i) {
      const Joint& j = m.joints[i];
      const double mid = j.bounded ? std::clamp(0.0, j.lower, j.upper) : 0.0;
      const double amp = j.bounded ? 0.25 * (j.upper - j.lower) : 0.5;
      double v = mid + amp * std::sin(2 * M_PI * freq[i] * t + phase[i]);
      if (j.bounded) v = std::clamp(v, j.lower, j.upper);
      q[i] = v;
    }
    Pose base;
    base.p = Eigen::Vector3d(0.1 * std::sin(0.5 * t), 0.05 * std::sin(0.3 * t), 0.7 + 0.03 * std::sin(t));
    base.R = Eigen::AngleAxisd(0.2 * std::sin(0.4 * t), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    forward_kinematics(m, d, base, q);
    std::vector<Eigen::Vector3d> tg;
    for (const auto& p : tasks.positions) tg.push_back(d.link_pose[p.link].act(p.local));
    s.targets.push_back(tg);
  }
  return s;
}

IkTasks wholebody_tasks(const RobotModel& m) {
  IkTasks t;
  for (const char* n : kTaskLinks) {
    PositionTask p;
    p.name = n;
    p.link = m.require_link(n);
    t.positions.push_back(p);
  }
  t.posture = m.neutral_configuration();
  t.posture_weight = Eigen::VectorXd::Constant(m.nq(), 1e-3);
  return t;
}

struct RunStats {
  long long frames = 0;
  double seconds = 0, err = 0;
  std::vector<double> frame_us, frame_cpu_us;
};

// CPU time of this thread (excludes time the OS ran other processes: the machine is shared).
double thread_cpu_us() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

RunStats run_sequence(const RobotModel& m, const Sequence& seq, double seconds, bool record) {
  IkSettings s;
  IkSolver ik(m, s);
  IkTasks tasks = wholebody_tasks(m);
  IkState st{Pose{}, m.neutral_configuration()};
  st.base.p.z() = 0.7;
  RunStats r;
  RobotData d(m);
  const auto t0 = clock_type::now();
  do {
    ik.reset();
    for (size_t f = 0; f < seq.targets.size(); ++f) {
      for (size_t k = 0; k < tasks.positions.size(); ++k) tasks.positions[k].target = seq.targets[f][k];
      const auto a = clock_type::now();
      const double c = record ? thread_cpu_us() : 0.0;
      ik.solve(tasks, st);
      if (record) {
        r.frame_us.push_back(std::chrono::duration<double, std::micro>(clock_type::now() - a).count());
        r.frame_cpu_us.push_back(thread_cpu_us() - c);
      }
      ++r.frames;
    }
    r.seconds = std::chrono::duration<double>(clock_type::now() - t0).count();
  } while (r.seconds < seconds);
  // tracking error of the last pass (the motion is reachable: near zero when converged)
  forward_kinematics(m, d, st.base, st.q);
  for (size_t k = 0; k < tasks.positions.size(); ++k)
    r.err = std::max(r.err, (d.link_pose[tasks.positions[k].link].p - seq.targets.back()[k]).norm());
  return r;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[size_t(p * double(v.size() - 1))];
}

void bench_wholebody(const BenchIkOptions& o) {
  const RobotModel m = load_robot(o.robot, true);
  const IkTasks layout = wholebody_tasks(m);
  nlohmann::json extra = {{"robot", m.name}, {"dof", m.nq()}, {"floating_base", true}, {"tasks", layout.positions.size()}};
  {
    const Sequence seq = make_sequence(m, layout, o.frames, 1);
    const RunStats r = run_sequence(m, seq, o.seconds, true);
    nlohmann::json e = extra;
    e["max_err_m"] = r.err;
    print_bench({"case", "g1_wholebody", "frames_per_s", 1, double(r.frames) / r.seconds, 1, e}, o.json);
    print_bench({"case", "g1_wholebody", "frame_us_p50", 1, percentile(r.frame_us, 0.5), 1, e}, o.json);
    print_bench({"case", "g1_wholebody", "frame_us_p99", 1, percentile(r.frame_us, 0.99), 1, e}, o.json);
    print_bench({"case", "g1_wholebody", "frame_cpu_us_p50", 1, percentile(r.frame_cpu_us, 0.5), 1, e}, o.json);
    print_bench({"case", "g1_wholebody", "frame_cpu_us_p99", 1, percentile(r.frame_cpu_us, 0.99), 1, e}, o.json);
    print_bench({"case", "g1_wholebody", "frame_cpu_us_max", 1, percentile(r.frame_cpu_us, 1.0), 1, e}, o.json);
  }
  if (o.threads > 1) {
    // independent clips on independent solvers (one RobotData per thread, shared RobotModel)
    std::vector<Sequence> seqs;
    for (int k = 0; k < o.threads; ++k) seqs.push_back(make_sequence(m, layout, o.frames, 10 + k));
    std::vector<RunStats> stats(o.threads);
    std::vector<std::thread> pool;
    const auto t0 = clock_type::now();
    for (int k = 0; k < o.threads; ++k) pool.emplace_back([&, k] { stats[k] = run_sequence(m, seqs[k], o.seconds, false); });
    for (auto& t : pool) t.join();
    const double wall = std::chrono::duration<double>(clock_type::now() - t0).count();
    long long frames = 0;
    for (const auto& s : stats) frames += s.frames;
    print_bench({"case", "g1_wholebody", "frames_per_s", 1, double(frames) / wall, o.threads, extra}, o.json);
  }
}


// The realistic case: Retargeter::step with the G1 map on HDM05 clips at 30 fps, one thread.
// Each pass recalibrates (the solver restarts from the rest pose); CPU time per frame.
void bench_fullmap(const BenchIkOptions& o) {
  const std::string shared = find_shared(o.shared);
  const std::string hdm = shared + "/data/hdm05";
  const char* clips[][2] = {{"HDM_bd_throwBasketball_001_120.amc", "HDM_bd.asf"},
                            {"HDM_bd_squat1Reps_001_120.amc", "HDM_bd.asf"},
                            {"HDM_bd_kickLFront1Reps_001_120.amc", "HDM_bd.asf"}};
  if (shared.empty() || !std::filesystem::exists(hdm + "/amc/" + clips[0][0])) {
    std::fprintf(stderr, "stickbot bench ik: ../shared/data/hdm05 not found (give --shared DIR); full-map case skipped\n");
    return;
  }
  const RobotSpec spec = resolve_robot("g1");
  RetargetMap map = load_map_file(spec.map);
  const RobotModel m = load_urdf_file(spec.urdf, {map.floating_base});
  map.bind(m);
  std::vector<HumanMotion> motions;
  for (const auto& c : clips) {
    const data::AcclaimSkeleton asf = data::read_asf(hdm + "/asf/" + c[1]);
    motions.push_back(human_motion_from_clip(data::read_amc(hdm + "/amc/" + c[0], asf, 120)).resampled(30));
  }
  std::vector<double> wall_us, cpu_us;
  long long frames = 0;
  double busy = 0;
  const auto t0 = clock_type::now();
  int tasks = 0;
  do {
    for (const HumanMotion& h : motions) {
      Retargeter r(m, map, h.names, h.twist_names, 30);
      tasks = int(r.tasks().positions.size() + r.tasks().directions.size() + r.tasks().contacts.size());
      r.calibrate(&h.at(0, 0));
      IkState st = r.initial_state();
      for (int f = 0; f < h.frames; ++f) {
        const auto a = clock_type::now();
        const double c = thread_cpu_us();
        r.step(&h.at(f, 0), nullptr, st);
        cpu_us.push_back(thread_cpu_us() - c);
        wall_us.push_back(std::chrono::duration<double, std::micro>(clock_type::now() - a).count());
        busy += wall_us.back() * 1e-6;
        ++frames;
      }
    }
  } while (std::chrono::duration<double>(clock_type::now() - t0).count() < o.seconds);
  const nlohmann::json e = {{"robot", m.name},
                            {"map", "models/retarget/g1_29dof.map.json"},
                            {"tasks", tasks},
                            {"positions", map.positions.size() + 1},
                            {"directions", map.directions.size()},
                            {"contacts", map.contacts.size()},
                            {"balance", map.balance},
                            {"clips", "HDM05 bd throwBasketball_001, squat1Reps_001, kickLFront1Reps_001 at 30 fps"}};
  print_bench({"case", "g1_fullmap_hdm05", "frames_per_s", 1, double(frames) / busy, 1, e}, o.json);
  print_bench({"case", "g1_fullmap_hdm05", "frame_us_p50", 1, percentile(wall_us, 0.5), 1, e}, o.json);
  print_bench({"case", "g1_fullmap_hdm05", "frame_us_p99", 1, percentile(wall_us, 0.99), 1, e}, o.json);
  print_bench({"case", "g1_fullmap_hdm05", "frame_cpu_us_p50", 1, percentile(cpu_us, 0.5), 1, e}, o.json);
  print_bench({"case", "g1_fullmap_hdm05", "frame_cpu_us_p99", 1, percentile(cpu_us, 0.99), 1, e}, o.json);
  print_bench({"case", "g1_fullmap_hdm05", "frame_cpu_us_max", 1, percentile(cpu_us, 1.0), 1, e}, o.json);
}

// One chain, full pose (position + two axes), solved to convergence from a seed 0.1 rad away:
// the same problem as kdl_peer ikbench (ChainIkSolverPos_LMA, weights 1,1,1,0.1,0.1,0.1).
void bench_chain(const BenchIkOptions& o) {
  const RobotModel full = load_robot(o.robot, false);
  // keep only the pelvis -> left wrist chain free: lock every other joint at 0
  const int tip = full.require_link("left_wrist_yaw_link");
  std::vector<char> in_chain(full.nq(), 0);
  for (const int* s = full.support_begin(tip); s != full.support_end(tip); ++s) in_chain[full.links[*s].q_index] = 1;
  IkSettings s;
  s.max_iterations = 100;
  s.step_tolerance = 1e-10;
  s.damping = 1e-6;
  s.enforce_velocity = false;
  s.temporal_weight = 0;
  IkSolver ik(full, s);
  IkTasks t;
  t.positions.push_back({"tip", tip, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1.0, true});
  t.directions.push_back({"x", tip, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), 0.01, true});
  t.directions.push_back({"y", tip, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(), 0.01, true});
  t.posture = Eigen::VectorXd::Zero(full.nq());
  t.posture_weight = Eigen::VectorXd::Zero(full.nq());
  t.locked.assign(full.nq(), 0);
  int chain_joints = 0;
  for (int i = 0; i < full.nq(); ++i) t.locked[i] = !in_chain[i], chain_joints += in_chain[i];
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  RobotData d(full);
  const int N = o.chain_solves;
  std::vector<Eigen::VectorXd> seeds;
  std::vector<Pose> targets;
  for (int n = 0; n < N; ++n) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(full.nq()), seed = q;
    for (int i = 0; i < full.nq(); ++i) {
      if (!in_chain[i]) continue;
      const Joint& j = full.joints[i];
      q[i] = std::clamp(u(rng), j.lower, j.upper);
      seed[i] = std::clamp(q[i] + 0.1 * u(rng), j.lower, j.upper);
    }
    forward_kinematics(full, d, Pose{}, q);
    targets.push_back(d.link_pose[tip]);
    seeds.push_back(seed);
  }
  double err = 0;
  int ok = 0;
  const auto t0 = clock_type::now();
  for (int n = 0; n < N; ++n) {
    t.positions[0].target = targets[n].p;
    t.directions[0].target = targets[n].R.col(0);
    t.directions[1].target = targets[n].R.col(1);
    IkState st{Pose{}, seeds[n]};
    ik.reset();
    ik.solve(t, st);
    forward_kinematics(full, d, Pose{}, st.q);
    const double e = (d.link_pose[tip].p - targets[n].p).norm();
    err += e;
    ok += e < 1e-5;
  }
  const double dt = std::chrono::duration<double>(clock_type::now() - t0).count();
  const nlohmann::json extra = {{"robot", full.name}, {"joints", chain_joints}, {"success_rate", double(ok) / N},
                                {"mean_pos_err_m", err / N}, {"peer", "kdl_peer ikbench (ChainIkSolverPos_LMA)"}};
  print_bench({"case", "g1_arm_chain_pose_ik", "solves_per_s", 1, N / dt, 1, extra}, o.json);
}

}  // namespace

void add_bench_ik(CLI::App& bench) {
  auto o = std::make_shared<BenchIkOptions>();
  auto* cmd = bench.add_subcommand("ik", "Whole-body retargeting IK frames/s and latency; chain IK vs KDL");
  cmd->add_option("--robot", o->robot, "URDF file or robot name with the G1 link names (default g1)");
  cmd->add_option("--threads", o->threads, "threads for the throughput line (independent clips)")->check(CLI::PositiveNumber);
  cmd->add_option("--frames", o->frames, "frames per synthetic clip")->check(CLI::PositiveNumber);
  cmd->add_option("--seconds", o->seconds, "seconds per measurement")->check(CLI::PositiveNumber);
  cmd->add_option("--chain-solves", o->chain_solves, "random targets for the chain case")->check(CLI::PositiveNumber);
  cmd->add_option("--shared", o->shared, "folder with data/hdm05 for the full-map case (default: ../shared)");
  cmd->add_flag("--json", o->json, "JSON lines like ../shared/bench peers");
  cmd->callback([o] {
    bench_wholebody(*o);
    bench_fullmap(*o);
    bench_chain(*o);
  });
}

}  // namespace stickbot::cli
