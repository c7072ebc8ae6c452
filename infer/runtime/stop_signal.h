// infer/runtime/stop_signal.h — SIGINT / SIGTERM as a flag the real-time loop polls: the
// handler only sets it (async-signal-safe); blocking reads are interrupted (no SA_RESTART) so
// the loop notices at once, flushes its output, writes its stats and exits 0. SIGPIPE is
// ignored: a closed output shows up as a write error instead of killing the process.
#pragma once

namespace stickbot::infer {

void install_stop_handlers();
bool stop_requested();
int stop_signal();  // the signal that asked (0: none)

}  // namespace stickbot::infer
