// infer/runtime/pipeline.h — the real-time chain of `stickbot infer`, one frame at a time:
//
//   validate -> [lift: 2D -> 3D] -> [rot: twists] -> filter / hold / gate -> retargeting IK
//   (warm-started, infer/retarget/retargeter.h) -> safety layer -> command
//
// Contract
//   * process(frame) takes one parsed frame (infer/runtime/input_frame.h) and returns the
//     command to emit, or nullptr (the frame was rejected — wrong dimension or keypoint count,
//     counted with its reason — or the retargeter is not calibrated yet). It never throws for
//     what a frame contains: bad values are counted and treated as missing keypoints.
//   * Validation: a keypoint is missing when a coordinate is NaN / infinite / beyond
//     max_abs_3d (m) or max_abs_2d (px), or its confidence is below min_confidence. An empty
//     frame (nobody in view) has every keypoint missing.
//   * Missing keypoints are held or extrapolated (infer/runtime/keypoint_tracker.h) for at most
//     hold_frames frames; then they are lost and the joints of their limbs
//     (infer/runtime/limb_groups.h) keep their last command. Losing the root keypoint holds the
//     whole pose. A lost keypoint that comes back restarts its filter; the IK and the safety
//     layer move the limb back at bounded speed: nothing jumps.
//   * Calibration (scaling, heading, floor) happens on the first frame whose keypoints are all
//     present; before it no command is emitted.
//   * Every command leaves through the safety layer (infer/runtime/safety_layer.h), and is then
//     checked against the limits once more (limit_violations / velocity_violations count what
//     that check finds: zero by construction). The command is also the next frame's warm start.
//   * With the filter off (FilterKind::None), complete frames and no models, the commands are
//     exactly `stickbot retarget`'s per-frame trajectory of the same clip: the same canonical
//     layout (infer/retarget/human_from_dataset.h) and the same Retargeter::step.
//   * hold(t, status) repeats the last safe pose (input silence); input_silence() forgets the
//     filters and model windows so the next frame starts fresh.
//   * Look-ahead (lookahead_s > 0, off by default): each frame waits L = ceil(lookahead_s x fps)
//     frames in a delay line, so the balance can shift weight off a foot before it lifts the way
//     `stickbot retarget` does with the whole clip (RetargetOptions::lift_lookahead_s; the same
//     contact rule and support ramp). Commands come out L frames (lookahead_s) late; drain()
//     empties the line at the end of the stream and before a silence is held. With the same
//     lookahead_s as retarget's per-frame mode (--lift-lookahead) and the filter off, the
//     trajectories are identical.
//   * Nothing in process() / hold() allocates (tests/infer/test_runtime_pipeline.cpp counts).
//   Construction throws std::invalid_argument for bad options (unknown set, a 2D stream
//   without a lifting model, a model for another keypoint set, a map the keypoints cannot drive).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "data/keypoint_set.h"
#include "infer/retarget/human_from_dataset.h"
#include "infer/retarget/retargeter.h"
#include "infer/runtime/command.h"
#include "infer/runtime/input_frame.h"
#include "infer/runtime/keypoint_tracker.h"
#include "infer/runtime/limb_groups.h"
#include "infer/runtime/lift_stage.h"
#include "infer/runtime/pipeline_counters.h"
#include "infer/runtime/pipeline_options.h"
#include "infer/runtime/rot_stage.h"
#include "infer/runtime/safety_layer.h"

namespace stickbot::infer {

class Pipeline {
 public:
  // `model` must outlive the pipeline; `map` is copied and bound to it.
  Pipeline(const RobotModel& model, const RetargetMap& map, const PipelineOptions& options);

  const Command* process(const InputFrame& frame);
  const Command* hold(double t, CommandStatus status);
  // With a look-ahead: the next command still in the delay line (nullptr when it is empty).
  // Call until nullptr at the end of the stream and before holding through a silence.
  const Command* drain();
  int lookahead_frames() const { return lookahead_; }
  void input_silence();
  // The models' weights back into cache ahead of a frame that is due (a paced stream idles
  // between frames and other work evicts them): call in the idle time; changes no state.
  void prefetch_models() const;
  // A line that did not parse: counted as a frame in and a rejection.
  void reject(const char* reason) {
    ++counters_.frames_in;
    counters_.reject(reason);
  }

  int keypoints() const { return set_.size(); }
  int dims() const { return options_.dims; }
  const data::KeypointSet& keypoint_set() const { return set_; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const CanonicalLayout& layout() const { return layout_; }
  const PipelineOptions& options() const { return options_; }
  const PipelineCounters& counters() const { return counters_; }
  PipelineCounters& counters() { return counters_; }
  bool calibrated() const { return calibrated_; }
  const RobotModel& model() const { return model_; }
  const SafetyLayer& safety() const { return safety_; }
  std::string describe() const;  // one line for the log

 private:
  const RobotModel& model_;
  RetargetMap map_;
  PipelineOptions options_;
  data::KeypointSet set_;
  CanonicalLayout layout_;
  std::unique_ptr<LiftStage> lift_;
  std::unique_ptr<RotStage> rot_;
  std::unique_ptr<Retargeter> retargeter_;
  std::unique_ptr<LimbGroups> limbs_;
  PointTracker points_, twists_;
  SafetyLayer safety_;
  std::vector<std::string> joint_names_;
  std::string camera_;
  int up_ = 2;
  double dt_;

  // per-frame buffers, sized once
  std::vector<double> world_, last2d_, last3d_, est_, twist_raw_, twist_est_;
  std::vector<uint8_t> valid_, valid3d_, seen2d_, seen3d_, twist_ok_, lost_, frozen_;
  std::vector<Eigen::Vector3d> est_points_, canon_;
  IkState state_, previous_;
  Command command_;
  bool calibrated_ = false;
  double last_t_ = NAN;
  long emitted_ = 0;
  PipelineCounters counters_;

  // the foot-lift look-ahead (PipelineOptions::lookahead_s): a delay line of frames
  struct Pending {
    double t = 0;
    bool hold = false;
    int held = 0;
    std::vector<Eigen::Vector3d> canon;
    std::vector<double> twists;
    std::vector<uint8_t> frozen;
    std::vector<char> contact;
  };
  int lookahead_ = 0;
  double window_ = 0;
  std::vector<Pending> ring_;
  size_t head_ = 0, pending_ = 0;
  std::vector<double> support_;
  std::vector<Eigen::Vector3d> prev_canon_;
  bool have_prev_canon_ = false;

  const Command* pop_pending();
  const Command* step_frame(double t, const Eigen::Vector3d* canon, const double* twists, const uint8_t* frozen_joints, int held,
                            const double* support);
  bool keypoint_valid(const InputFrame& f, int k) const;
  void run_models();
  const Command* finish(double t, CommandStatus status, int held, int frozen, double error);
  void check(bool had_previous, const IkState& previous, const IkState& now);
  double tracking_error() const;
};

}  // namespace stickbot::infer
