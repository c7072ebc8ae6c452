// nn/streaming.h — real-time inference of a trained network, one frame at a time.
//
// StreamingModel: step(x_t) feeds one new frame (in_features x streams) through the whole
//   stack; recurrent layers carry their state from call to call (Module::step), so the output
//   after T steps equals the batched forward of those T frames (to rounding; tested to 1e-6 in
//   float). reset() zeroes the state. For models trained on long sequences or truncated BPTT.
// WindowedModel: for models trained on fixed windows of k frames from a zero state (STONES:
//   k = 2): keeps the last k frames and runs the k-step forward on each new frame; until k
//   frames have arrived the oldest frame is repeated. Output = the batched forward of the
//   window.
// Both size every buffer in the constructor: step() does not allocate. Not thread-safe; use
// one per thread (they hold the network's workspaces).
#pragma once

#include "nn/network.h"

namespace stickbot::nn {

template <class T>
class StreamingModel {
 public:
  explicit StreamingModel(Network<T>& net, Index streams = 1);
  const Mat<T>& step(const Mat<T>& x_t);
  void reset() { net_.root().reset_state(); }
  Index streams() const { return streams_; }

 private:
  Network<T>& net_;
  Index streams_;
};

template <class T>
class WindowedModel {
 public:
  WindowedModel(Network<T>& net, Index window, Index streams = 1);
  const Mat<T>& step(const Mat<T>& x_t);
  void reset() { filled_ = 0; }
  Index window() const { return k_; }

 private:
  Network<T>& net_;
  Index k_, streams_, filled_ = 0;
  Mat<T> frames_;  // in x (streams * k), batch-major columns: stream s, slot j at s*k + j
};

}  // namespace stickbot::nn
