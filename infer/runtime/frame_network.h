// infer/runtime/frame_network.h — a trained network run one frame at a time, in the mode that
// matches how it was trained (nn/streaming.h):
//   window mode (default): nn::WindowedModel over the model's training window, each frame's
//     output the forward of the last `window` frames from a zero state — exactly what the
//     recipes in configs/ train (STONES: 2 frames, lift_gru: 9);
//   carry mode: nn::StreamingModel, recurrent state carried from frame to frame (for models
//     trained on long sequences; with a window-trained model the state would drift from what
//     it saw in training).
// A window of 1 is the plain forward in both modes. `streams` independent inputs run side by
// side, one GEMM per layer for all of them (a lifting model's test-time mirror is stream 1).
// No allocation after construction.
// half_weights: the network reads binary16 copies of its weight matrices (nn/half.h) — one
// frame is memory-bound, and a paced stream finds its weights evicted from cache between
// frames; outputs move by the weights' rounding (relative 2^-11 per weight).
#pragma once

#include <memory>

#include "nn/network.h"
#include "nn/streaming.h"

namespace stickbot::infer {

struct FrameNetworkOptions {
  bool carry_state = false;   // carry mode (else window mode)
  bool half_weights = false;  // binary16 weight copies
};

class FrameNetwork {
 public:
  FrameNetwork(nn::Network<float>& net, int window, FrameNetworkOptions options, int streams = 1);
  // features: in_features values per stream, stream after stream; returns stream 0's output
  // for this frame (out_features values, valid until the next step); output(s) gives stream s's.
  const float* step(const float* features);
  const float* output(int stream) const;
  void reset();
  // The network's weights back into cache (nn::Network::prefetch_weights), for a paced loop's
  // idle time before a frame.
  void prefetch() const { net_.prefetch_weights(); }
  int inputs() const { return int(x_.rows()); }

 private:
  const nn::Network<float>& net_;
  std::unique_ptr<nn::WindowedModel<float>> window_;
  std::unique_ptr<nn::StreamingModel<float>> stream_;
  nn::Mat<float> x_;  // in_features x streams
  const nn::Mat<float>* y_ = nullptr;
};

}  // namespace stickbot::infer
