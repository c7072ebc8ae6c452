// The live loop of `stickbot infer` (infer/runtime/stream_loop.h) waking ahead of a frame that is
// due: it polls only around the due time, is awake before most frames come, and emits exactly
// the commands it emits when it always sleeps.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <set>
#include <sstream>
#include <thread>

#include "infer/runtime/stream_loop.h"
#include "tests/infer/runtime_fixtures.h"

using namespace stickbot::infer;
using clock_type = std::chrono::steady_clock;

namespace {

// A live source that releases one line every `period` from its first call. Every call is
// logged with the time left to the next release (negative: late) and its timeout.
class PacedSource : public StreamSource {
 public:
  struct Call {
    size_t frame;  // the line waiting to be released
    double to_release_s, timeout_s;
  };
  PacedSource(std::vector<std::string> lines, double period) : lines_(std::move(lines)), period_(period) {}
  ReadStatus next(double timeout_s, const char*& b, const char*& e) override {
    const auto now = clock_type::now();
    if (!started_) {
      start_ = now;
      started_ = true;
    }
    if (i_ == lines_.size()) return ReadStatus::End;
    const auto due = release(i_);
    calls.push_back({i_, std::chrono::duration<double>(due - now).count(), timeout_s});
    if (now < due) {
      if (timeout_s >= 0 && now + seconds(timeout_s) < due) {
        std::this_thread::sleep_for(seconds(timeout_s));
        return ReadStatus::Timeout;
      }
      std::this_thread::sleep_until(due);
    }
    b = lines_[i_].data();
    e = b + lines_[i_].size();
    ++i_;
    return ReadStatus::Frame;
  }
  std::string describe() const override { return "paced test source"; }
  clock_type::time_point release(size_t i) const { return start_ + seconds(double(i) * period_); }

  std::vector<Call> calls;

 private:
  static clock_type::duration seconds(double s) {
    return std::chrono::duration_cast<clock_type::duration>(std::chrono::duration<double>(s));
  }
  std::vector<std::string> lines_;
  double period_;
  size_t i_ = 0;
  bool started_ = false;
  clock_type::time_point start_;
};

class StringChannel : public OutputChannel {
 public:
  bool write(const char* data, size_t n) override {
    text.append(data, n);
    return true;
  }
  std::string describe() const override { return "string"; }
  std::string text;
};

struct LoopRun {
  std::string commands;
  std::vector<PacedSource::Call> calls;
};

LoopRun run_paced(double wake_ahead_s) {
  const RobotModel model = stickbot::test::toy_humanoid();
  const RetargetMap map = stickbot::test::toy_humanoid_map(model);
  PipelineOptions po;
  po.fps = 20;
  Pipeline pipeline(model, map, po);
  std::vector<std::string> lines;
  std::istringstream in(stickbot::test::stick24_jsonl(30));
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  PacedSource source(lines, 1.0 / po.fps);
  StringChannel out;
  CommandWriter writer(CommandFormat::Json, model.name, po.fps, pipeline.joint_names());
  LoopOptions lo;
  lo.timeout_s = 5;
  lo.quiet = true;
  lo.wake_ahead_s = wake_ahead_s;
  run_stream_loop(pipeline, source, out, writer, nullptr, nullptr, lo);
  return {out.text, source.calls};
}

}  // namespace

TEST(StreamLoop, WakesAheadOfADueFrameAndEmitsTheSameCommands) {
  const double ahead = 0.015;  // of a 50 ms period: wide enough for a busy machine's wake-ups
  const LoopRun awake = run_paced(ahead), asleep = run_paced(0);
  EXPECT_EQ(awake.commands, asleep.commands);
  EXPECT_GT(std::count(awake.commands.begin(), awake.commands.end(), '\n'), 25);
  for (const PacedSource::Call& c : asleep.calls) EXPECT_NE(c.timeout_s, 0.0) << "asleep: never polls";
  // awake: polls (timeout 0) only in the window around a release, and is polling before most
  // releases (the first frame sets the rate, so 29 releases can be anticipated; a loaded machine
  // may wake late for some)
  std::set<size_t> awaited;  // frames the loop was polling for before their release
  long polls = 0;
  for (const PacedSource::Call& c : awake.calls) {
    if (c.timeout_s != 0.0) continue;
    ++polls;
    EXPECT_LE(c.to_release_s, ahead + 0.002) << "polling before the window opened, frame " << c.frame;
    if (c.to_release_s > 0) awaited.insert(c.frame);
  }
  EXPECT_GT(polls, 29);
  EXPECT_GE(awaited.size(), 15u) << "awake before at least half of the 29 anticipated releases";
}
