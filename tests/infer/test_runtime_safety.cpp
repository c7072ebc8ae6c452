// The safety layer's promise, checked on every command: inside the joint limits and within the
// velocity limits relative to the previous command — for >= 100,000 random and adversarial
// frames through the whole pipeline (NaN, infinities, huge values, teleporting keypoints and
// bodies, empty frames, wrong counts and dimensions, garbage time stamps and confidences, long
// dropouts, silences), on a 15-joint humanoid so the run stays fast, then on the G1.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "infer/robot/robot_library.h"
#include "infer/runtime/pipeline.h"
#include "infer/runtime/safety_layer.h"
#include "tests/common/temp_dir.h"
#include "tests/infer/runtime_fixtures.h"

using namespace stickbot::infer;
using stickbot::test::stick24_pose;

namespace {

struct Checker {
  const RobotModel& model;
  const SafetyLayer& safety;
  double velocity_scale = 1, default_velocity = 6;
  bool have = false;
  IkState prev;
  long commands = 0, limit = 0, velocity = 0, nonfinite = 0;
  double base_speed_max = 0;

  void operator()(const Command* c, double dt) {
    if (!c) return;
    ++commands;
    const IkState& s = c->state;
    if (!s.q.allFinite() || !s.base.p.allFinite() || !s.base.R.allFinite()) ++nonfinite;
    for (int j = 0; j < model.nq(); ++j) {
      const Joint& jt = model.joints[size_t(j)];
      if (jt.bounded && !(s.q[j] >= jt.lower - 1e-9 && s.q[j] <= jt.upper + 1e-9)) ++limit;
      // the velocity limit from the URDF itself (not the layer's own table): v * dt, or the
      // default joint speed where the URDF gives none
      const double v = jt.velocity > 0 ? velocity_scale * jt.velocity : default_velocity;
      if (have && !(std::abs(s.q[j] - prev.q[j]) <= v * dt + 1e-9)) ++velocity;
      if (have && commands == 2) {
        EXPECT_NEAR(safety.step_limit(j), v * dt, 1e-12);
      }
    }
    if (have) base_speed_max = std::max(base_speed_max, (s.base.p - prev.base.p).norm() / dt);
    prev = s;
    have = true;
  }
};

// One adversarial frame of the stream: mostly plausible motion, often broken in one of many ways.
void adversarial_frame(std::mt19937& rng, long i, int K, int dims, InputFrame& f, bool& silence) {
  std::uniform_real_distribution<double> u(0, 1);
  silence = false;
  std::vector<Eigen::Vector3d> pose = stick24_pose(int(i % 400));
  // whole-body jitter / walk
  const Eigen::Vector3d drift(0.3 * std::sin(i * 0.01), 0.2 * std::cos(i * 0.013), 0);
  for (auto& p : pose) p += drift + Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 0.02;
  stickbot::test::set_frame(pose, i / 30.0, f);
  if (dims == 2)  // pixels of an upright camera 3 m in front
    for (int k = 0; k < K; ++k) {
      const double x = f.values[size_t(k) * 3], y = f.values[size_t(k) * 3 + 1], z = f.values[size_t(k) * 3 + 2];
      f.values[size_t(k) * 3] = 500 - 1000 * y / (3 - x);
      f.values[size_t(k) * 3 + 1] = 500 - 1000 * (z - 1) / (3 - x);
      f.values[size_t(k) * 3 + 2] = NAN;
      f.confidence[size_t(k)] = 0.9;
    }
  f.dims = dims;
  const double r = u(rng);
  const double nasty[] = {NAN, INFINITY, -INFINITY, 1e300, -1e300, 1e6, -1e4, 5e2, 0.0};
  auto any_kp = [&] { return int(rng() % unsigned(K)); };
  if (r < 0.35) return;  // clean
  if (r < 0.45) {        // NaN / inf / huge coordinates
    for (int n = 0, m = 1 + int(rng() % 6); n < m; ++n) f.values[size_t(any_kp()) * 3 + rng() % 3] = nasty[rng() % 9];
  } else if (r < 0.52) {  // a teleporting keypoint
    for (int n = 0, m = 1 + int(rng() % 3); n < m; ++n)
      for (int d = 0; d < dims; ++d) f.values[size_t(any_kp()) * 3 + d] += (u(rng) - 0.5) * (dims == 2 ? 4000 : 8);
  } else if (r < 0.56) {  // the whole body teleports
    const Eigen::Vector3d jump((u(rng) - 0.5) * 20, (u(rng) - 0.5) * 20, (u(rng) - 0.5) * 4);
    for (int k = 0; k < K; ++k)
      for (int d = 0; d < dims; ++d) f.values[size_t(k) * 3 + d] += jump[d] * (dims == 2 ? 300 : 1);
  } else if (r < 0.60) {  // uniform garbage
    for (int k = 0; k < K; ++k)
      for (int d = 0; d < dims; ++d) f.values[size_t(k) * 3 + d] = (u(rng) - 0.5) * (dims == 2 ? 3000 : 20);
  } else if (r < 0.64) {  // empty frame: nobody in view
    f.count = 0;
    f.dims = 0;
  } else if (r < 0.67) {  // wrong keypoint count
    f.count = K + (rng() % 2 ? 1 : -1 - int(rng() % 5));
  } else if (r < 0.69) {  // wrong dimension
    f.dims = 5 - dims;
  } else if (r < 0.74) {  // confidences: zero, negative, NaN, huge
    for (int n = 0, m = 1 + int(rng() % 8); n < m; ++n) f.confidence[size_t(any_kp())] = nasty[rng() % 9] * (u(rng) - 0.5);
  } else if (r < 0.78) {  // time stamps: NaN, backwards, huge
    f.t = nasty[rng() % 9];
  } else if (r < 0.82) {  // the root or a limb missing for a while (long runs via the seed of i)
    const int k = (i / 50) % 3 == 0 ? 0 : 4 + int((i / 50) % 5);
    for (int d = 0; d < 3; ++d) f.values[size_t(k) * 3 + d] = NAN;
  } else if (r < 0.83) {
    silence = true;  // the input went quiet
  } else if (r < 0.86) {  // every keypoint collapsed onto one point (degenerate body)
    for (int k = 0; k < K; ++k)
      for (int d = 0; d < dims; ++d) f.values[size_t(k) * 3 + d] = f.values[d];
  } else if (r < 0.88) {  // mirrored: left and right swapped by a pose estimator
    for (int k = 0; k < K; ++k) f.values[size_t(k) * 3 + 1] *= -1;
  }
}

long run_adversarial(const RobotModel& model, const RetargetMap& map, PipelineOptions o, long frames, uint64_t seed) {
  Pipeline p(model, map, o);
  Checker check{model, p.safety(), o.safety.velocity_scale, o.safety.default_velocity, false, {}, 0, 0, 0, 0, 0};
  std::mt19937 rng{unsigned(seed)};
  InputFrame f;
  f.resize(p.keypoints());
  for (long i = 0; i < frames; ++i) {
    bool silence = false;
    adversarial_frame(rng, i, p.keypoints(), o.dims, f, silence);
    if (silence) {
      while (const Command* c = p.drain()) check(c, 1.0 / o.fps);  // a look-ahead's delay line first
      p.input_silence();
      for (int h = 0; h < 3; ++h) check(p.hold(i / 30.0, CommandStatus::Timeout), 1.0 / o.fps);
      continue;
    }
    check(p.process(f), 1.0 / o.fps);
  }
  while (const Command* c = p.drain()) check(c, 1.0 / o.fps);
  EXPECT_EQ(check.nonfinite, 0);
  EXPECT_EQ(check.limit, 0);
  EXPECT_EQ(check.velocity, 0);
  EXPECT_LE(check.base_speed_max, o.safety.max_base_speed + 1e-6);
  EXPECT_EQ(p.counters().limit_violations, 0);
  EXPECT_EQ(p.counters().velocity_violations, 0);
  EXPECT_GT(p.counters().lines_rejected, 0);
  EXPECT_GT(p.counters().frames_held, 0);
  EXPECT_GT(check.commands, frames / 2) << "most frames must still produce commands";
  return check.commands;
}

}  // namespace

TEST(SafetyLayer, ClampsPositionVelocityAccelerationAndNaN) {
  const RobotModel m = stickbot::test::toy_humanoid();
  SafetySettings s;
  s.max_acceleration = 50;
  const double dt = 1.0 / 30;
  SafetyLayer safety(m, s, dt);
  IkState a;
  a.q = Eigen::VectorXd::Zero(m.nq());
  a.q[0] = 5;  // beyond waist_yaw's upper limit 1
  IkState c;
  c.q = Eigen::VectorXd::Zero(m.nq());
  safety.apply(a, c);
  EXPECT_DOUBLE_EQ(c.q[0], 1.0);  // first command: only clamped into the limits
  a.q[0] = -1;
  EXPECT_GT(safety.apply(a, c), 0);
  EXPECT_NEAR(c.q[0], 1.0 - 3.0 * dt, 1e-12);  // velocity 3 rad/s
  a.q[0] = -1;
  safety.apply(a, c);  // accelerating further is capped at 50 rad/s^2 ... but velocity caps first
  EXPECT_NEAR(c.q[0], 1.0 - 2 * 3.0 * dt, 1e-12);
  a.q[0] = 1;  // reversing: |dv| <= a dt, so the joint keeps moving down first
  safety.apply(a, c);
  EXPECT_NEAR(c.q[0] - (1.0 - 2 * 3.0 * dt), -3.0 * dt + 50 * dt * dt, 1e-12);
  a.q.setConstant(NAN);
  a.base.p = Eigen::Vector3d(NAN, 0, 0);
  const Eigen::VectorXd before = c.q;
  safety.apply(a, c);
  EXPECT_TRUE(c.q.allFinite());
  EXPECT_TRUE(c.base.p.allFinite());
  // NaN holds the previous command, whose step continues only within the acceleration bound
  EXPECT_LE((c.q - before).cwiseAbs().maxCoeff(), 3.0 * dt + 1e-12);
}

TEST(SafetyLayer, BaseSpeedAndTurnRateAreBounded) {
  const RobotModel m = stickbot::test::toy_humanoid();
  SafetySettings s;
  s.max_base_speed = 1.0;
  s.max_base_rate = 3.0;
  SafetyLayer safety(m, s, 0.1);
  IkState a, c;
  a.q = Eigen::VectorXd::Zero(m.nq());
  c.q = a.q;
  safety.apply(a, c);
  a.base.p = Eigen::Vector3d(10, 0, 0);
  a.base.R = Eigen::AngleAxisd(3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  safety.apply(a, c);
  EXPECT_NEAR(c.base.p.norm(), 0.1, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(c.base.R).angle(), 0.3, 1e-9);
}

TEST(SafetyProperty, HundredThousandAdversarialFramesOnASmallHumanoid) {
  const RobotModel m = stickbot::test::toy_humanoid();
  const RetargetMap map = stickbot::test::toy_humanoid_map(m);
  long commands = 0;
  PipelineOptions o;
  o.fps = 30;
  o.hold_frames = 4;
  o.filter.kind = FilterKind::Kalman;
  commands += run_adversarial(m, map, o, 40000, 1);
  o.filter.kind = FilterKind::OneEuro;
  o.safety.max_acceleration = 80;
  commands += run_adversarial(m, map, o, 30000, 2);
  o.filter.kind = FilterKind::None;  // filters off: nothing smooths the garbage before the IK
  o.safety.max_acceleration = 0;
  o.fps = 120;
  o.lookahead_s = 0.1;  // through the look-ahead's delay line (12 frames)
  commands += run_adversarial(m, map, o, 35000, 3);
  EXPECT_GE(commands, 60000);
  RecordProperty("commands_checked", std::to_string(commands));
}

TEST(SafetyProperty, TwoDimensionalStreamThroughATinyLiftingModel) {
  // random weights: the lifted poses are nonsense, the commands must still be safe
  const RobotModel m = stickbot::test::toy_humanoid();
  const RetargetMap map = stickbot::test::toy_humanoid_map(m);
  stickbot::test::TempDir dir;
  PipelineOptions o;
  o.dims = 2;
  o.lift_model = stickbot::test::write_model(
      dir, "lift.h5", "lift", "stick24", 1,
      R"({"type": "sequential", "layers": [{"type": "linear", "in": 48, "out": 16}, {"type": "tanh"}, {"type": "linear", "out": 69}]})",
      48, 69, 5, 0.3);
  run_adversarial(m, map, o, 8000, 4);
}

TEST(SafetyProperty, AdversarialFramesOnTheG1) {
  const RobotModel m = load_robot("g1", true);
  RetargetMap map = load_map_file(resolve_robot("g1").map);
  map.bind(m);
  PipelineOptions o;
  o.safety.max_acceleration = 200;
  run_adversarial(m, map, o, 2500, 9);
}
