// infer/runtime/stream_loop.h — the real-time loop of `stickbot infer`: read a frame, parse,
// run the pipeline, write the command (and the recording), measure; until the input ends, the
// output closes or SIGINT / SIGTERM (infer/runtime/stop_signal.h) asks to stop.
//
// With a look-ahead (Pipeline::lookahead_frames), the delay line is drained at the end of the
// input and when a silence begins.
// Silence: when a live source gives nothing for `timeout_s`, the loop says so on stderr once,
// forgets the filters (Pipeline::input_silence) and emits the last safe pose with status
// "timeout" at the command rate until frames come back ("input resumed" on stderr).
// Latency per frame = wall time from the frame's arrival (its read completing) to its command
// written; CPU time of the thread over the same span. Rejected lines are logged for the first
// `log_rejections` and counted always. pace = true (files): frames are released at their time
// stamps (t) instead of as fast as they can be read.
// Waking ahead (live sources, wake_ahead_s > 0): frames of a live stream come at the pipeline's
// fps, so the next one is due 1/fps after the last arrived. From wake_ahead_s before that until
// wake_ahead_s after it the loop brings the models' weights back into cache once
// (Pipeline::prefetch_models) and then polls the input without sleeping: a frame due then finds
// the loop awake (no scheduler wake-up, ~0.1-0.5 ms on a VM) and its weights warm. Outside that
// window, and for a stream that does not keep its rate, the loop blocks as usual. Cost: up to
// 2 * wake_ahead_s of one core per frame.
#pragma once

#include <string>

#include "infer/runtime/command_writer.h"
#include "infer/runtime/frame_parser.h"
#include "infer/runtime/latency_histogram.h"
#include "infer/runtime/output_channel.h"
#include "infer/runtime/pipeline.h"
#include "infer/runtime/stream_source.h"

namespace stickbot::infer {

struct LoopOptions {
  InputFormat format = InputFormat::JsonLines;
  double timeout_s = 0.5;
  bool pace = false;
  int log_rejections = 10;
  bool quiet = false;
  double wake_ahead_s = 0.001;  // 0 = always block until input
};

struct LoopResult {
  LatencyHistogram wall_us, cpu_us;
  double seconds = 0;
  bool output_closed = false;
  int signal = 0;
  long timeouts = 0;
};

LoopResult run_stream_loop(Pipeline& pipeline, StreamSource& source, OutputChannel& out, CommandWriter& writer,
                           OutputChannel* record, CommandWriter* record_writer, const LoopOptions& options);

}  // namespace stickbot::infer
