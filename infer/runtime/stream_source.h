// infer/runtime/stream_source.h — where frames come from, one at a time, with a timeout so the
// real-time loop notices input silence (and signals: reads return Interrupted on SIGINT).
//
//   "-" or ""          stdin, one frame per line (JSON Lines, CSV, or one OpenPose document per line)
//   FILE               the same from a file (never silent: the end of the file ends the stream)
//   DIR/               OpenPose --write_json output: every *.json file, in name order, one frame each
//   udp://HOST:PORT    a UDP socket bound on the loopback interface (HOST 127.x.x.x or localhost);
//                      one frame per datagram. With latest_only, when several datagrams are
//                      already waiting only the newest is processed and the others are counted
//                      as dropped (a live stream must not fall behind).
// Lines up to 1 MiB (longer ones come back as TooLong and are skipped to their end). After
// opening, next() does not allocate (a directory's names are listed once at open).
// Errors opening (missing file, bad address, port in use): std::invalid_argument.
#pragma once

#include <memory>
#include <string>

namespace stickbot::infer {

enum class ReadStatus { Frame, TooLong, Timeout, End, Interrupted };

class StreamSource {
 public:
  virtual ~StreamSource() = default;
  // Waits at most timeout_s (< 0: forever) for the next frame; [begin, end) is valid until the
  // next call.
  virtual ReadStatus next(double timeout_s, const char*& begin, const char*& end) = 0;
  virtual long dropped() const { return 0; }
  virtual bool live() const { return true; }  // false for regular files and folders (no silence)
  virtual std::string describe() const = 0;
};

std::unique_ptr<StreamSource> open_stream_source(const std::string& spec, bool latest_only = true);

// "udp://127.0.0.1:9000" -> host, port; false when spec is not a udp:// address.
bool parse_udp_address(const std::string& spec, std::string& host, int& port);

}  // namespace stickbot::infer
