// infer/runtime/pipeline_counters.h — what the runtime counts for --stats (docs/formats-stream.md).
// Rejection reasons are static strings: counting them allocates nothing.
#pragma once

#include <array>
#include <cstring>

namespace stickbot::infer {

struct PipelineCounters {
  long frames_in = 0;         // lines / documents / datagrams that reached the pipeline
  long frames_out = 0;        // commands emitted
  long frames_held = 0;       // commands that held the whole pose (status hold or timeout)
  long frames_frozen = 0;     // commands with at least one frozen limb
  long frames_waiting = 0;    // frames before calibration (no command)
  long frames_empty = 0;      // frames without keypoints (nobody in view)
  long frames_dropped = 0;    // frames skipped because newer ones were already waiting (UDP)
  long lines_rejected = 0;    // malformed or wrong-shaped lines (no command for them)
  long keypoints_invalid = 0; // keypoint-frames missing, NaN, huge or below the confidence threshold
  long keypoints_gated = 0;   // keypoint-frames the outlier gate refused
  long keypoints_held = 0;    // keypoint-frames held or extrapolated
  long model_failures = 0;    // frames whose model output was not finite (treated as missing)
  long safety_clamped = 0;    // commands the safety layer changed
  long limit_violations = 0;  // joint-commands outside the limits (an independent check: must be 0)
  long velocity_violations = 0;  // joint-steps above the velocity limit (must be 0)
  double tracking_error_sum = 0;
  long tracking_frames = 0;
  double tracking_error_max = 0;

  struct Reason {
    const char* text = nullptr;
    long count = 0;
  };
  std::array<Reason, 24> reasons{};
  const char* last_reason = nullptr;

  void reject(const char* why) {
    ++lines_rejected;
    last_reason = why;
    for (Reason& r : reasons) {
      if (r.text && std::strcmp(r.text, why) == 0) {
        ++r.count;
        return;
      }
      if (!r.text) {
        r.text = why;
        r.count = 1;
        return;
      }
    }
    ++reasons.back().count;  // table full: the last reason absorbs the rest
  }
};

}  // namespace stickbot::infer
