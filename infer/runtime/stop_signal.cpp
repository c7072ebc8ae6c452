#include "infer/runtime/stop_signal.h"

#include <csignal>
#include <cstring>

namespace stickbot::infer {

namespace {

volatile std::sig_atomic_t g_stop = 0;

extern "C" void on_stop(int sig) { g_stop = sig; }

}  // namespace

void install_stop_handlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocked read returns EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool stop_requested() { return g_stop != 0; }
int stop_signal() { return int(g_stop); }

}  // namespace stickbot::infer
