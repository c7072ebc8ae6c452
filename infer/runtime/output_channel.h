// infer/runtime/output_channel.h — where command lines go: stdout ("-" or ""), a file
// (truncated), or udp://HOST:PORT (one datagram per line, any address). write() does not
// allocate; a closed pipe or an unreachable UDP peer is reported by write() returning false
// (the caller stops cleanly), never by a signal (SIGPIPE is ignored, infer/runtime/stop_signal.h).
// Opening errors: std::invalid_argument.
#pragma once

#include <memory>
#include <string>

namespace stickbot::infer {

class OutputChannel {
 public:
  virtual ~OutputChannel() = default;
  virtual bool write(const char* data, size_t length) = 0;
  virtual void flush() {}
  virtual std::string describe() const = 0;
};

std::unique_ptr<OutputChannel> open_output_channel(const std::string& spec);

}  // namespace stickbot::infer
