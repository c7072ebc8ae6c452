// The per-frame chain (infer/runtime/pipeline.h): calibration, holding and extrapolating lost
// keypoints, freezing exactly their limbs, holding the whole pose, silences, replay equivalence
// with the offline retargeter, and no allocation per frame.
#include <gtest/gtest.h>

#include <cmath>

#include "infer/retarget/human_from_dataset.h"
#include "infer/retarget/retargeter.h"
#include "infer/robot/robot_library.h"
#include "infer/runtime/frame_network.h"
#include "infer/runtime/lift_stage.h"
#include "nn/builder.h"
#include "infer/runtime/pipeline.h"
#include "tests/common/alloc_counter.h"
#include "tests/common/temp_dir.h"
#include "tests/infer/runtime_fixtures.h"

using namespace stickbot::infer;
using stickbot::test::stick24_frame;
using stickbot::test::stick24_pose;

namespace {

struct G1 {
  RobotModel model = load_robot("g1", true);
  RetargetMap map;
  G1() {
    map = load_map_file(resolve_robot("g1").map);
    map.bind(model);
  }
};

const G1& g1() {
  static const G1 g;
  return g;
}

int joint(const RobotModel& m, const std::string& name) { return m.require_joint(name); }

void drop(InputFrame& f, int k) {
  for (int d = 0; d < 3; ++d) f.values[size_t(k) * 3 + d] = NAN;
}

constexpr int kWristLeft = 5, kSpineBase = 0;

}  // namespace

TEST(Pipeline, WaitsForACompleteFrameToCalibrate) {
  Pipeline p(g1().model, g1().map, PipelineOptions());
  InputFrame f = stick24_frame(0);
  drop(f, kWristLeft);
  EXPECT_EQ(p.process(f), nullptr);
  EXPECT_FALSE(p.calibrated());
  f.count = 0;  // nobody in view
  EXPECT_EQ(p.process(f), nullptr);
  const Command* c = p.process(stick24_frame(1));
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(p.calibrated());
  EXPECT_EQ(c->status, CommandStatus::Tracking);
  EXPECT_EQ(c->index, 0);
  EXPECT_EQ(p.counters().frames_waiting, 2);
  EXPECT_LT(c->tracking_error, 0.03);
}

TEST(Pipeline, AMissingWristIsHeldThenItsArmFreezesThenComesBackSmoothly) {
  const RobotModel& m = g1().model;
  PipelineOptions o;
  o.hold_frames = 3;
  Pipeline p(m, g1().map, o);
  for (int t = 0; t < 20; ++t) ASSERT_NE(p.process(stick24_frame(t)), nullptr);
  const std::vector<int> left_arm = {joint(m, "left_shoulder_pitch_joint"), joint(m, "left_elbow_joint"),
                                     joint(m, "left_wrist_roll_joint"), joint(m, "left_wrist_yaw_joint")};
  const int right_elbow = joint(m, "right_elbow_joint");
  Eigen::VectorXd frozen_q;
  for (int t = 20; t < 40; ++t) {
    InputFrame f = stick24_frame(t);
    drop(f, kWristLeft);
    const Command* c = p.process(f);
    ASSERT_NE(c, nullptr);
    if (t < 23) {
      EXPECT_EQ(c->status, CommandStatus::Holding) << t;
      EXPECT_EQ(c->keypoints_held, 1);
    } else {
      EXPECT_EQ(c->status, CommandStatus::Frozen) << t;
      if (t == 23) frozen_q = c->state.q;
      for (int j : left_arm) EXPECT_DOUBLE_EQ(c->state.q[j], frozen_q[j]) << "frozen arm moved at frame " << t;
    }
  }
  // the right arm kept moving meanwhile
  const Eigen::VectorXd during = p.safety().last().q;
  EXPECT_GT(std::abs(during[right_elbow] - frozen_q[right_elbow]), 1e-3);
  // the wrist returns: tracking again, and the arm moves (at bounded speed: the property test)
  const Command* c = nullptr;
  for (int t = 40; t < 60; ++t) c = p.process(stick24_frame(t));
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->status, CommandStatus::Tracking);
  EXPECT_GT((c->state.q - frozen_q).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(p.counters().frames_frozen, 17);
  EXPECT_EQ(p.counters().velocity_violations, 0);
}

TEST(Pipeline, LosingTheRootHoldsTheWholePose) {
  PipelineOptions o;
  o.hold_frames = 2;
  Pipeline p(g1().model, g1().map, o);
  for (int t = 0; t < 10; ++t) p.process(stick24_frame(t));
  Eigen::VectorXd held;
  for (int t = 10; t < 20; ++t) {
    InputFrame f = stick24_frame(t);
    drop(f, kSpineBase);
    const Command* c = p.process(f);
    ASSERT_NE(c, nullptr);
    if (t >= 12) {
      EXPECT_EQ(c->status, CommandStatus::Hold);
      if (held.size() == 0) held = c->state.q;
      EXPECT_EQ((c->state.q - held).cwiseAbs().maxCoeff(), 0.0);
    }
  }
  EXPECT_EQ(p.counters().frames_held, 8);
}

TEST(Pipeline, SilenceHoldsThenResumes) {
  Pipeline p(g1().model, g1().map, PipelineOptions());
  EXPECT_EQ(p.hold(0, CommandStatus::Timeout), nullptr);  // nothing to hold yet
  for (int t = 0; t < 10; ++t) p.process(stick24_frame(t));
  const Eigen::VectorXd last = p.safety().last().q;
  p.input_silence();
  for (int h = 0; h < 5; ++h) {
    const Command* c = p.hold(0.4 + h / 30.0, CommandStatus::Timeout);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->status, CommandStatus::Timeout);
    EXPECT_EQ((c->state.q - last).cwiseAbs().maxCoeff(), 0.0);
  }
  const Command* c = p.process(stick24_frame(80));  // far along the motion: it must not jump there
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->status, CommandStatus::Tracking);
  for (int j = 0; j < g1().model.nq(); ++j) EXPECT_LE(std::abs(c->state.q[j] - last[j]), p.safety().step_limit(j) + 1e-12);
  EXPECT_EQ(p.counters().frames_held, 5);
}

TEST(Pipeline, FiltersOffGiveTheRetargetersTrajectoryExactly) {
  // the same frames as a HumanMotion through retarget_sequence (stickbot retarget, per frame)
  PipelineOptions o;
  o.filter.kind = FilterKind::None;
  Pipeline p(g1().model, g1().map, o);
  const int T = 90;
  HumanMotion h;
  h.fps = 30;
  h.frames = T;
  const CanonicalLayout& layout = p.layout();
  h.names = layout.names;
  std::vector<Eigen::VectorXd> live;
  for (int t = 0; t < T; ++t) {
    const std::vector<Eigen::Vector3d> pose = stick24_pose(t);
    for (size_t i = 0; i < layout.names.size(); ++i) h.positions.push_back(layout.point(pose.data(), i));
    const Command* c = p.process(stick24_frame(t));
    ASSERT_NE(c, nullptr);
    live.push_back(c->state.q);
  }
  const RetargetResult offline = retarget_sequence(g1().model, g1().map, h, RetargetOptions());
  double diff = 0;
  for (int t = 0; t < T; ++t) diff = std::max(diff, (offline.trajectory.q.col(t) - live[size_t(t)]).cwiseAbs().maxCoeff());
  EXPECT_LE(diff, 1e-9);
  RecordProperty("max_joint_difference", std::to_string(diff));
  EXPECT_EQ(p.counters().safety_clamped, 0) << "the IK's own bounds keep the safety layer idle on clean motion";
}

// stick24 motion in which the left foot lifts 12 cm for half a second (frames 40-55).
std::vector<Eigen::Vector3d> stepping_pose(int t) {
  std::vector<Eigen::Vector3d> p = stick24_pose(t);
  const double up = t >= 40 && t < 55 ? 0.12 * std::sin(M_PI * (t - 39) / 16.0) : 0.0;
  for (int k : {13, 22}) p[size_t(k)].z() += up;  // AnkleLeft, FootLeft
  p[12].z() += 0.5 * up;                           // KneeLeft
  return p;
}

TEST(Pipeline, LookAheadMatchesTheRetargetersFootLiftSupportAndDrains) {
  // retarget_sequence (stickbot retarget --lift-lookahead 0.4, per frame) shifts weight off a
  // foot over the 0.4 s before it lifts, knowing the whole clip; the pipeline's delay line gives
  // the same.
  const int T = 90;
  HumanMotion h;
  h.fps = 30;
  h.frames = T;
  std::vector<std::vector<Eigen::Vector3d>> poses;
  for (int t = 0; t < T; ++t) poses.push_back(stepping_pose(t));
  const RetargetResult offline = [&] {
    PipelineOptions o;
    Pipeline probe(g1().model, g1().map, o);
    h.names = probe.layout().names;
    for (int t = 0; t < T; ++t)
      for (size_t i = 0; i < h.names.size(); ++i) h.positions.push_back(probe.layout().point(poses[size_t(t)].data(), i));
    RetargetOptions ro;
    ro.lift_lookahead_s = 0.4;
    return retarget_sequence(g1().model, g1().map, h, ro);
  }();
  auto run = [&](double lookahead, long* before_drain) {
    PipelineOptions o;
    o.filter.kind = FilterKind::None;
    o.lookahead_s = lookahead;
    Pipeline p(g1().model, g1().map, o);
    std::vector<Eigen::VectorXd> live;
    InputFrame f = stick24_frame(0);
    for (int t = 0; t < T; ++t) {
      stickbot::test::set_frame(poses[size_t(t)], t / 30.0, f);
      if (const Command* c = p.process(f)) {
        EXPECT_NEAR(c->t, double(live.size()) / 30.0, 1e-12) << "commands keep their frames' time stamps";
        live.push_back(c->state.q);
      }
    }
    *before_drain = long(live.size());
    while (const Command* c = p.drain()) live.push_back(c->state.q);
    EXPECT_EQ(p.drain(), nullptr);
    double diff = 0;
    EXPECT_EQ(live.size(), size_t(T));
    for (size_t t = 0; t < std::min(live.size(), size_t(T)); ++t)
      diff = std::max(diff, (offline.trajectory.q.col(long(t)) - live[t]).cwiseAbs().maxCoeff());
    return diff;
  };
  long before = 0;
  const double with = run(0.4, &before);
  EXPECT_EQ(before, T - 12) << "0.4 s at 30 fps: 12 frames in the delay line";
  EXPECT_LE(with, 1e-9);
  const double without = run(0.0, &before);
  EXPECT_EQ(before, T);
  EXPECT_GT(without, 1e-3) << "the foot lift must matter, or this test proves nothing";
  RecordProperty("max_joint_difference", std::to_string(with));
}

TEST(Pipeline, ProcessDoesNotAllocate) {
  stickbot::test::TempDir dir;
  for (int variant = 0; variant < 5; ++variant) {
    PipelineOptions o;
    o.filter.kind = variant == 1 ? FilterKind::OneEuro : FilterKind::Kalman;
    if (variant == 3) o.lookahead_s = 0.2;
    o.carry_state = variant == 4;  // the recurrent state carried from frame to frame
    o.safety.max_acceleration = 100;
    if (variant == 2 || variant == 4)  // with a (tiny, random) STONES-shaped rotation model
      o.rot_model = stickbot::test::write_model(
          dir, "rot.h5", "rot", "stick24", 2,
          R"({"type": "sequential", "layers": [{"type": "rnn", "in": 72, "hidden": 8, "nonlinearity": "softplus", "bias": "single", "return": "last"}, {"type": "linear", "out": 8}]})",
          72, 8, uint64_t(variant));
    Pipeline p(g1().model, g1().map, o);
    for (int t = 0; t < 5; ++t) p.process(stick24_frame(t));
    InputFrame f = stick24_frame(5);
    InputFrame broken = stick24_frame(6);
    drop(broken, kWristLeft);
    broken.values[30] = 1e300;
    if (!stickbot::test::AllocCounter::available()) GTEST_SKIP() << "allocation counting unavailable (sanitizer)";
    size_t allocations = 0;
    for (int t = 5; t < 40; ++t) {
      stickbot::test::set_frame(stick24_pose(t), t / 30.0, f);
      stickbot::test::AllocCounter counter;
      p.process(t % 7 == 0 ? broken : f);
      if (t % 11 == 0) {
        while (p.drain()) {
        }
        p.hold(t / 30.0, CommandStatus::Timeout);
      }
      allocations += counter.count();
    }
    EXPECT_EQ(allocations, 0u) << "variant " << variant;
  }
}

TEST(Pipeline, BadOptionsAreClearErrors) {
  PipelineOptions o;
  o.dims = 2;  // no lifting model
  EXPECT_THROW(Pipeline(g1().model, g1().map, o), std::invalid_argument);
  o = PipelineOptions();
  o.keypoints = "no_such_set";
  EXPECT_ANY_THROW(Pipeline(g1().model, g1().map, o));
  o = PipelineOptions();
  o.fps = 0;
  EXPECT_THROW(Pipeline(g1().model, g1().map, o), std::invalid_argument);
  o = PipelineOptions();
  o.keypoints = "coco17";  // no pelvis / chest of its own: derived from the hips and shoulders
  EXPECT_NO_THROW(Pipeline(g1().model, g1().map, o));
}

TEST(FrameNetwork, WindowModeRerunsTheTrainingWindowCarryModeKeepsTheWholeHistory) {
  const nlohmann::json arch = nlohmann::json::parse(
      R"({"type": "sequential", "layers": [{"type": "rnn", "in": 4, "hidden": 6, "nonlinearity": "tanh", "return": "last"}, {"type": "linear", "out": 3}]})");
  stickbot::nn::Network<float> a(arch, 7), b(arch, 7), ref(arch, 7);
  FrameNetwork window(a, 2, {false, false}), carry(b, 1, {true, false});
  stickbot::nn::Mat<float> X(4, 8);
  for (int i = 0; i < X.size(); ++i) X.data()[i] = float(std::sin(0.7 * i + 0.3));
  double window_vs_history = 0;
  for (int t = 0; t < 8; ++t) {
    const float* w = window.step(X.col(t).data());
    const Eigen::VectorXf yw = Eigen::Map<const Eigen::VectorXf>(w, 3);
    const float* c = carry.step(X.col(t).data());
    const Eigen::VectorXf yc = Eigen::Map<const Eigen::VectorXf>(c, 3);
    stickbot::nn::Mat<float> last2(4, 2);  // the training window; the first frame repeated at t = 0
    last2.col(0) = X.col(t > 0 ? t - 1 : 0);
    last2.col(1) = X.col(t);
    const Eigen::VectorXf rw = ref.forward(last2, stickbot::nn::Mode::Eval, 2).col(0);
    EXPECT_LE((yw - rw).cwiseAbs().maxCoeff(), 1e-5) << t;
    const stickbot::nn::Mat<float> history = X.leftCols(t + 1);
    const Eigen::VectorXf rc = ref.forward(history, stickbot::nn::Mode::Eval, t + 1).col(0);
    EXPECT_LE((yc - rc).cwiseAbs().maxCoeff(), 1e-5) << t;
    if (t >= 2) window_vs_history = std::max(window_vs_history, double((yw - yc).cwiseAbs().maxCoeff()));
  }
  EXPECT_GT(window_vs_history, 1e-4) << "the two modes must differ once the history is longer than the window";
  window.reset();
  const Eigen::VectorXf again = Eigen::Map<const Eigen::VectorXf>(window.step(X.col(5).data()), 3);
  stickbot::nn::Mat<float> twice(4, 2);
  twice.col(0) = X.col(5);
  twice.col(1) = X.col(5);
  EXPECT_LE((again - Eigen::VectorXf(ref.forward(twice, stickbot::nn::Mode::Eval, 2).col(0))).cwiseAbs().maxCoeff(), 1e-5);
}

// The paper-sized lifting network (4.3M weights) streamed on binary16 weight copies (the
// default of stickbot infer) lands its points within about a millimetre of the float weights
// (measured: mean 0.7 mm, max 2.8 mm), for outputs spread as a real model's (0.3 m): small
// next to a lifting model's own error (40-60 mm). The half path does run (the points differ).
TEST(LiftStage, HalfWeightsMoveThePaperSizedNetworksPointsByAboutAMillimetre) {
  stickbot::test::TempDir dir;
  // Martinez et al.'s network for 24 points without the max-norm clip, so that untrained
  // weights give outputs of a trained model's size
  const std::string arch = stickbot::nn::martinez_architecture({48, 69, 1024, 2, 0.5, true, 0.0}).dump();
  const std::string path = stickbot::test::write_model(dir, "lift.h5", "lift", "stick24", 1, arch, 48, 69, 3, 0.3);
  const stickbot::data::KeypointSet set = stickbot::data::load_keypoint_set("stick24");
  LiftStage half(path, set, upright_camera(), {false, true}), full(path, set, upright_camera(), {false, false});
  std::vector<double> pixels(48), a(72), b(72);
  double worst = 0, sum = 0, spread = 0;
  for (int t = 0; t < 20; ++t) {
    for (int i = 0; i < 48; ++i) pixels[size_t(i)] = 640 + 200 * std::sin(0.37 * i + 0.1 * t);
    ASSERT_TRUE(half.run(pixels.data(), a.data()));
    ASSERT_TRUE(full.run(pixels.data(), b.data()));
    for (int i = 0; i < 72; ++i) {
      worst = std::max(worst, std::abs(a[size_t(i)] - b[size_t(i)]));
      sum += std::abs(a[size_t(i)] - b[size_t(i)]);
      spread = std::max(spread, std::abs(b[size_t(i)] - b[size_t(i % 3)]));
    }
  }
  const double mean = sum / (20 * 72);
  EXPECT_GT(spread, 0.5) << "the outputs must spread like a person's points, or the bound means nothing";
  EXPECT_LT(mean, 1e-3) << "metres";
  EXPECT_LT(worst, 5e-3) << "metres";
  EXPECT_GT(worst, 1e-6) << "the half path did not run";
  RecordProperty("mean_point_difference_m", std::to_string(mean));
  RecordProperty("max_point_difference_m", std::to_string(worst));
}

// A test_flip lifting model runs each frame and its mirror image as two streams of one forward:
// a mirrored 2D stream (about the stored principal point) then gives exactly the mirrored
// world points (camera x is the upright world's -y). A model without test_flip does not.
TEST(LiftStage, TestFlipAnswersAMirroredStreamWithTheMirroredPose) {
  stickbot::test::TempDir dir;
  const std::string arch = R"({"type": "sequential", "layers": [{"type": "linear", "in": 48, "out": 32}, {"type": "relu"},
    {"type": "gru", "hidden": 16, "return": "last"}, {"type": "linear", "out": 69}]})";
  const stickbot::data::KeypointSet set = stickbot::data::load_keypoint_set("stick24");
  double asymmetry[2] = {0, 0}, spread = 0;
  for (int flip = 0; flip < 2; ++flip) {
    const std::string path = stickbot::test::write_model(dir, "lift" + std::to_string(flip) + ".h5", "lift", "stick24", 3,
                                                         arch, 48, 69, 3, 0.3, {{"test_flip", flip == 1}});
    LiftStage plain(path, set, upright_camera(), {false, false}), mirror(path, set, upright_camera(), {false, false});
    ASSERT_EQ(plain.model().test_flip(), flip == 1);
    std::vector<double> pixels(48), mirrored(48), a(72), b(72);
    for (int t = 0; t < 12; ++t) {
      for (int i = 0; i < 48; ++i) pixels[size_t(i)] = 640 + 200 * std::sin(0.37 * i + 0.1 * t);
      for (int k = 0; k < 24; ++k) {
        const int m = set.mirror[size_t(k)];
        mirrored[size_t(2 * k)] = 2 * 640.0 - pixels[size_t(2 * m)];
        mirrored[size_t(2 * k + 1)] = pixels[size_t(2 * m + 1)];
      }
      {
        stickbot::test::AllocCounter counter;
        ASSERT_TRUE(plain.run(pixels.data(), a.data()));
        ASSERT_TRUE(mirror.run(mirrored.data(), b.data()));
        if (stickbot::test::AllocCounter::available()) {
          EXPECT_EQ(counter.count(), 0u) << "frame " << t;
        }
      }
      for (int k = 0; k < 24; ++k) {
        const int m = set.mirror[size_t(k)];
        const Eigen::Vector3d want(a[size_t(3 * m)], -a[size_t(3 * m + 1)], a[size_t(3 * m + 2)]);
        const Eigen::Vector3d got(b[size_t(3 * k)], b[size_t(3 * k + 1)], b[size_t(3 * k + 2)]);
        asymmetry[flip] = std::max(asymmetry[flip], (want - got).cwiseAbs().maxCoeff());
        spread = std::max(spread, std::abs(a[size_t(3 * k + 1)]));
      }
    }
  }
  EXPECT_GT(spread, 0.05) << "metres: the points must spread sideways, or the mirror check means little";
  EXPECT_LT(asymmetry[1], 1e-5) << "metres";
  EXPECT_GT(asymmetry[0], 1e-3) << "without test_flip one pass is not mirror symmetric";
}
