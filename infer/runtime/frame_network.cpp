#include "infer/runtime/frame_network.h"

namespace stickbot::infer {

FrameNetwork::FrameNetwork(nn::Network<float>& net, int window, FrameNetworkOptions o, int streams)
    : net_(net), x_(net.in_features(), streams < 1 ? 1 : streams) {
  x_.setZero();
  net.set_parallel(nn::Parallel::LayerGemm);  // one frame: no data-parallel replicas
  net.set_half_weights(o.half_weights);
  if (o.carry_state) stream_ = std::make_unique<nn::StreamingModel<float>>(net, x_.cols());
  else window_ = std::make_unique<nn::WindowedModel<float>>(net, window < 1 ? 1 : window, x_.cols());
  step(x_.data());  // size every workspace once, then forget the frame
  reset();
}

const float* FrameNetwork::step(const float* features) {
  for (nn::Index c = 0; c < x_.cols(); ++c)
    for (nn::Index i = 0; i < x_.rows(); ++i) x_(i, c) = features[c * x_.rows() + i];
  y_ = stream_ ? &stream_->step(x_) : &window_->step(x_);
  return output(0);
}

const float* FrameNetwork::output(int s) const {
  const nn::Index per = y_->cols() / x_.cols();  // 1, or the window's frames of a sequence output
  return y_->data() + ((s + 1) * per - 1) * y_->rows();  // the stream's last frame
}

void FrameNetwork::reset() {
  if (stream_) stream_->reset();
  if (window_) window_->reset();
}

}  // namespace stickbot::infer
