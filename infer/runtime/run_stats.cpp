#include "infer/runtime/run_stats.h"

#include <cstdio>

namespace stickbot::infer {

nlohmann::json stats_json(const PipelineCounters& c, const LoopResult& loop) {
  nlohmann::json reasons = nlohmann::json::object();
  for (const auto& r : c.reasons)
    if (r.text) reasons[r.text] = r.count;
  return {{"frames_in", c.frames_in},
          {"frames_out", c.frames_out},
          {"frames_held", c.frames_held},
          {"frames_frozen", c.frames_frozen},
          {"frames_waiting", c.frames_waiting},
          {"frames_empty", c.frames_empty},
          {"frames_dropped", c.frames_dropped},
          {"lines_rejected", c.lines_rejected},
          {"rejected", reasons},
          {"keypoints_invalid", c.keypoints_invalid},
          {"keypoints_gated", c.keypoints_gated},
          {"keypoints_held", c.keypoints_held},
          {"model_failures", c.model_failures},
          {"safety_clamped", c.safety_clamped},
          {"limit_violations", c.limit_violations},
          {"velocity_violations", c.velocity_violations},
          {"timeouts", loop.timeouts},
          {"latency_us_p50", loop.wall_us.percentile(50)},
          {"latency_us_p99", loop.wall_us.percentile(99)},
          {"latency_us_max", loop.wall_us.max()},
          {"cpu_us_p50", loop.cpu_us.percentile(50)},
          {"cpu_us_p99", loop.cpu_us.percentile(99)},
          {"cpu_us_max", loop.cpu_us.max()},
          {"tracking_error_m_mean", c.tracking_frames ? c.tracking_error_sum / double(c.tracking_frames) : 0.0},
          {"tracking_error_m_max", c.tracking_error_max},
          {"seconds", loop.seconds}};
}

std::string stats_text(const PipelineCounters& c, const LoopResult& loop) {
  char b[1024];
  std::snprintf(b, sizeof b,
                "stickbot infer: %ld frames in, %ld commands out (%ld held, %ld with frozen limbs, %ld dropped, %ld before "
                "calibration), %ld lines rejected; latency p50 %.0f us, p99 %.0f us, max %.0f us (CPU p50 %.0f us, p99 %.0f "
                "us); %ld limit / %ld velocity violations; tracking error %.1f cm mean",
                c.frames_in, c.frames_out, c.frames_held, c.frames_frozen, c.frames_dropped, c.frames_waiting,
                c.lines_rejected, loop.wall_us.percentile(50), loop.wall_us.percentile(99), loop.wall_us.max(),
                loop.cpu_us.percentile(50), loop.cpu_us.percentile(99), c.limit_violations, c.velocity_violations,
                100 * (c.tracking_frames ? c.tracking_error_sum / double(c.tracking_frames) : 0.0));
  return b;
}

}  // namespace stickbot::infer
