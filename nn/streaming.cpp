#include "nn/streaming.h"

#include <stdexcept>

namespace stickbot::nn {

template <class T>
StreamingModel<T>::StreamingModel(Network<T>& net, Index streams) : net_(net), streams_(streams) {
  if (streams < 1) throw std::invalid_argument("StreamingModel: streams must be >= 1");
  const Mat<T> zero = Mat<T>::Zero(net.in_features(), streams);
  net_.root().step(zero);  // sizes every buffer
  reset();
}

template <class T>
const Mat<T>& StreamingModel<T>::step(const Mat<T>& x_t) {
  if (x_t.rows() != net_.in_features() || x_t.cols() != streams_)
    throw std::invalid_argument("StreamingModel: frame is " + std::to_string(x_t.rows()) + "x" +
                                std::to_string(x_t.cols()) + ", expected " + std::to_string(net_.in_features()) +
                                "x" + std::to_string(streams_));
  return net_.root().step(x_t);
}

template <class T>
WindowedModel<T>::WindowedModel(Network<T>& net, Index window, Index streams)
    : net_(net), k_(window), streams_(streams), frames_(Mat<T>::Zero(net.in_features(), window * streams)) {
  if (window < 1 || streams < 1) throw std::invalid_argument("WindowedModel: window and streams must be >= 1");
  net_.set_parallel(Parallel::LayerGemm);  // a window is tiny: no replicas
  net_.forward(frames_, Mode::Infer, k_);    // sizes every buffer
}

template <class T>
const Mat<T>& WindowedModel<T>::step(const Mat<T>& x_t) {
  if (x_t.rows() != net_.in_features() || x_t.cols() != streams_)
    throw std::invalid_argument("WindowedModel: frame is " + std::to_string(x_t.rows()) + "x" +
                                std::to_string(x_t.cols()) + ", expected " + std::to_string(net_.in_features()) +
                                "x" + std::to_string(streams_));
  for (Index s = 0; s < streams_; ++s) {
    auto w = frames_.middleCols(s * k_, k_);
    if (filled_ == 0) {
      w.colwise() = x_t.col(s);  // first frame: repeat it over the window
    } else {
      for (Index j = 0; j + 1 < k_; ++j) w.col(j) = w.col(j + 1);  // oldest first
      w.col(k_ - 1) = x_t.col(s);
    }
  }
  filled_ = std::min(filled_ + 1, k_);
  return net_.forward(frames_, Mode::Infer, k_);
}

template class StreamingModel<float>;
template class StreamingModel<double>;
template class WindowedModel<float>;
template class WindowedModel<double>;

}  // namespace stickbot::nn
