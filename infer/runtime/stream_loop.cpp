#include "infer/runtime/stream_loop.h"

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "infer/runtime/stop_signal.h"

namespace stickbot::infer {

namespace {

using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point a) { return std::chrono::duration<double>(clock_type::now() - a).count(); }

double thread_cpu_us() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e6 + double(ts.tv_nsec) * 1e-3;
}

}  // namespace

LoopResult run_stream_loop(Pipeline& pipeline, StreamSource& source, OutputChannel& out, CommandWriter& writer,
                           OutputChannel* record, CommandWriter* record_writer, const LoopOptions& o) {
  LoopResult res;
  FrameParser parser(o.format, pipeline.keypoint_set(), pipeline.dims());
  InputFrame frame;
  frame.resize(pipeline.keypoints());
  const double period = 1.0 / pipeline.options().fps;
  const auto start = clock_type::now();
  auto last_input = start, last_heartbeat = start;
  bool silent = false;
  double last_t = 0, pace_t0 = NAN;
  auto next_due = start;  // when the next live frame should come (the last arrival + period)
  bool rate_known = false, warmed = false;
  long logged = 0, line = 0;
  auto emit = [&](const Command* c) {
    if (!c) return true;
    size_t n = 0;
    const char* text = writer.format(*c, n);
    if (!out.write(text, n)) return false;
    if (record) {
      const char* r = record_writer->format(*c, n);
      record->write(r, n);
    }
    return true;
  };
  for (;;) {
    if (stop_requested()) {
      res.signal = stop_signal();
      break;
    }
    double wait = -1;
    if (source.live() && o.timeout_s > 0) {
      const double quiet_for = seconds_since(last_input);
      wait = silent ? std::max(0.0, period - seconds_since(last_heartbeat)) : std::max(0.0, o.timeout_s - quiet_for);
    }
    if (source.live() && o.wake_ahead_s > 0 && rate_known && !silent) {
      const double to_due = std::chrono::duration<double>(next_due - clock_type::now()).count();
      if (to_due > o.wake_ahead_s) {  // nap until the window opens
        const double nap = to_due - o.wake_ahead_s;
        wait = wait < 0 ? nap : std::min(wait, nap);
      } else if (to_due > -o.wake_ahead_s) {  // in the window: warm the weights once, then poll
        if (!warmed) pipeline.prefetch_models();
        warmed = true;
        wait = 0;
      }
    }
    const char *b = nullptr, *e = nullptr;
    const ReadStatus st = source.next(wait, b, e);
    if (st == ReadStatus::End) {
      while (const Command* c = pipeline.drain()) {  // the look-ahead's delay line
        last_t = c->t;
        if (!emit(c)) {
          res.output_closed = true;
          break;
        }
      }
      break;
    }
    if (st == ReadStatus::Interrupted) continue;
    if (st == ReadStatus::Timeout) {
      if (!source.live() || o.timeout_s <= 0) continue;
      if (!silent && seconds_since(last_input) >= o.timeout_s) {
        silent = true;
        ++res.timeouts;
        while (const Command* c = pipeline.drain()) {  // what the look-ahead still holds goes first
          last_t = c->t;
          if (!emit(c)) {
            res.output_closed = true;
            break;
          }
        }
        if (res.output_closed) break;
        pipeline.input_silence();
        if (!o.quiet)
          std::fprintf(stderr, "stickbot infer: no input for %.2f s: holding the last safe pose\n", seconds_since(last_input));
      }
      if (silent && seconds_since(last_heartbeat) >= period - 1e-4) {
        last_heartbeat = clock_type::now();
        last_t += period;
        if (!emit(pipeline.hold(last_t, CommandStatus::Timeout))) {
          res.output_closed = true;
          break;
        }
      }
      continue;
    }
    // a frame arrived
    const auto arrived = clock_type::now();
    const double cpu0 = thread_cpu_us();
    ++line;
    if (silent && !o.quiet) std::fprintf(stderr, "stickbot infer: input resumed\n");
    silent = false;
    last_input = arrived;
    next_due = arrived + std::chrono::duration_cast<clock_type::duration>(std::chrono::duration<double>(period));
    rate_known = true;
    warmed = false;
    if (st == ReadStatus::TooLong) {
      pipeline.reject("line longer than 1 MiB");
      continue;
    }
    const ParseResult pr = parser.parse(b, e, frame);
    if (pr.status == ParseStatus::Blank) continue;
    if (pr.status == ParseStatus::Malformed) {
      pipeline.reject(pr.reason);
      if (logged++ < o.log_rejections && !o.quiet)
        std::fprintf(stderr, "stickbot infer: line %ld rejected: %s%s\n", line, pr.reason,
                     logged == o.log_rejections ? " (further rejections are only counted)" : "");
      continue;
    }
    if (o.pace && std::isfinite(frame.t)) {
      if (!std::isfinite(pace_t0)) pace_t0 = frame.t - seconds_since(start);
      const double due = frame.t - pace_t0;
      const double ahead = due - seconds_since(start);
      if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
    }
    const auto t0 = o.pace ? clock_type::now() : arrived;
    const double c0 = o.pace ? thread_cpu_us() : cpu0;
    const long rejected_before = pipeline.counters().lines_rejected;
    const Command* c = pipeline.process(frame);
    if (pipeline.counters().lines_rejected > rejected_before && logged++ < o.log_rejections && !o.quiet)
      std::fprintf(stderr, "stickbot infer: line %ld rejected: %s (%d keypoints, the set has %d)%s\n", line,
                   pipeline.counters().last_reason, frame.count, pipeline.keypoints(),
                   logged == o.log_rejections ? " (further rejections are only counted)" : "");
    if (c) last_t = c->t;
    if (!emit(c)) {
      res.output_closed = true;
      break;
    }
    if (c) {
      res.wall_us.add(std::chrono::duration<double, std::micro>(clock_type::now() - t0).count());
      res.cpu_us.add(thread_cpu_us() - c0);
    }
  }
  pipeline.counters().frames_dropped = source.dropped();
  out.flush();
  if (record) record->flush();
  res.seconds = seconds_since(start);
  return res;
}

}  // namespace stickbot::infer
