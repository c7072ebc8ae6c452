#include "infer/runtime/frame_network.h"

namespace stickbot::infer {

FrameNetwork::FrameNetwork(nn::Network<float>& net, int window, FrameNetworkOptions o) : net_(net), x_(net.in_features(), 1) {
  x_.setZero();
  net.set_parallel(nn::Parallel::LayerGemm);  // one frame: no data-parallel replicas
  net.set_half_weights(o.half_weights);
  if (o.carry_state) stream_ = std::make_unique<nn::StreamingModel<float>>(net, 1);
  else window_ = std::make_unique<nn::WindowedModel<float>>(net, window < 1 ? 1 : window, 1);
  step(x_.data());  // size every workspace once, then forget the frame
  reset();
}

const float* FrameNetwork::step(const float* features) {
  for (nn::Index i = 0; i < x_.rows(); ++i) x_(i, 0) = features[i];
  const nn::Mat<float>& y = stream_ ? stream_->step(x_) : window_->step(x_);
  return y.data() + (y.cols() - 1) * y.rows();  // the last frame's column
}

void FrameNetwork::reset() {
  if (stream_) stream_->reset();
  if (window_) window_->reset();
}

}  // namespace stickbot::infer
