// infer/runtime/run_stats.h — the --stats report of `stickbot infer` (stderr at exit): one line
// of text, or with --json one JSON object (keys in docs/formats-stream.md: frames_in,
// frames_out, frames_held, frames_dropped, lines_rejected, latency_us_p50 / p99 / max,
// cpu_us_p50 / p99 / max, limit_violations, velocity_violations, ...).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "infer/runtime/pipeline_counters.h"
#include "infer/runtime/stream_loop.h"

namespace stickbot::infer {

nlohmann::json stats_json(const PipelineCounters& c, const LoopResult& loop);
std::string stats_text(const PipelineCounters& c, const LoopResult& loop);

}  // namespace stickbot::infer
