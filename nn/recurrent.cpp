// The layer stack, dropout between layers, output selection and streaming of nn/recurrent.h.
// The cell equations live in rnn_cell.cpp, lstm_cell.cpp and gru_cell.cpp.
#include "nn/recurrent.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "nn/dropout.h"
#include "nn/gemm.h"
#include "nn/rng.h"

namespace stickbot::nn {

namespace {
const char* bias_name(RnnBias b) { return b == RnnBias::Double ? "double" : b == RnnBias::Single ? "single" : "none"; }
}  // namespace

RnnKind parse_rnn_kind(const std::string& s) {
  if (s == "rnn") return RnnKind::RNN;
  if (s == "lstm") return RnnKind::LSTM;
  if (s == "gru") return RnnKind::GRU;
  throw std::invalid_argument("unknown recurrent layer '" + s + "' (valid: rnn, lstm, gru)");
}

std::string rnn_kind_name(RnnKind k) { return k == RnnKind::RNN ? "rnn" : k == RnnKind::LSTM ? "lstm" : "gru"; }

template <class T>
Recurrent<T>::Recurrent(const RecurrentSpec& spec) : s_(spec) {
  if (s_.in <= 0 || s_.hidden <= 0 || s_.layers <= 0)
    throw std::invalid_argument(rnn_kind_name(s_.kind) + ": in, hidden and layers must be positive");
  if (!(s_.dropout >= 0 && s_.dropout < 1)) throw std::invalid_argument(rnn_kind_name(s_.kind) + ": dropout must be in [0, 1)");
  if (s_.kind == RnnKind::RNN && s_.act != Act::Tanh && s_.act != Act::ReLU && s_.act != Act::Softplus)
    throw std::invalid_argument("rnn: nonlinearity must be tanh, relu or softplus");
  layers_.resize(size_t(s_.layers));
  const Index G = gates() * s_.hidden;
  for (Index l = 0; l < s_.layers; ++l) {
    Layer& L = layers_[size_t(l)];
    // PyTorch initialises every recurrent weight and bias from U(-1/sqrt(hidden), 1/sqrt(hidden)).
    for (Param<T>* p : {&L.w_ih, &L.w_hh, &L.b_ih, &L.b_hh}) {
      p->init = Init::TorchDefault;
      p->fan_in = s_.hidden;
      p->fan_out = G;
    }
    L.w_ih.rows = G; L.w_ih.cols = layer_in(l); L.w_ih.matrix = true;
    L.w_hh.rows = G; L.w_hh.cols = s_.hidden; L.w_hh.matrix = true;
    L.b_ih.rows = G;
    L.b_hh.rows = G;
  }
}

template <class T>
void Recurrent<T>::collect(Collector<T>& c, const std::string& prefix) {
  for (Index l = 0; l < s_.layers; ++l) {
    Layer& L = layers_[size_t(l)];
    const std::string k = std::to_string(l);
    c.param(prefix + "weight_ih_l" + k, L.w_ih);
    c.param(prefix + "weight_hh_l" + k, L.w_hh);
    if (s_.bias != RnnBias::None) c.param(prefix + "bias_ih_l" + k, L.b_ih);
    if (s_.bias == RnnBias::Double) c.param(prefix + "bias_hh_l" + k, L.b_hh);
  }
  seed_ = c.stream_seed(prefix + "dropout");
  random_step_ = c.random_step();
}

template <class T>
const T* Recurrent<T>::input_bias(Layer& L) {
  if (s_.bias == RnnBias::None) return nullptr;
  if (s_.bias == RnnBias::Single || s_.kind == RnnKind::GRU) return L.b_ih.value;  // GRU: b_hh in its n gate
  L.bsum = L.b_ih.v() + L.b_hh.v();  // a named vector: colwise() = (a + b) would allocate
  return L.bsum.data();
}

template <class T>
void Recurrent<T>::run(Layer& L, Work& w, const Mat<T>& x) {
  const Index G = gates() * s_.hidden, N = x.cols();
  w.batch = N / w.steps;
  ensure_shape(w.h, s_.hidden, N);
  if (mode_ == Mode::Infer && &w == &L.fw && rnn_infer(L, w, x)) return;  // needs no pre
  ensure_shape(w.pre, G, N);
  // pre = W_ih x + biases for all steps in one GEMM
  const T* bias = input_bias(L);
  if (bias) w.pre.colwise() = Eigen::Map<const Vec<T>>(bias, G);
  gemm_nn<T>(w.pre, L.w_ih.W(), x, bias ? T(1) : T(0));
  switch (s_.kind) {
    case RnnKind::RNN: rnn_forward(L, w); break;
    case RnnKind::LSTM: lstm_forward(L, w); break;
    case RnnKind::GRU: gru_forward(L, w); break;
  }
}

template <class T>
void Recurrent<T>::layer_backward(Layer& L, Index l) {
  switch (s_.kind) {
    case RnnKind::RNN: rnn_backward(L); break;
    case RnnKind::LSTM: lstm_backward(L); break;
    case RnnKind::GRU: gru_backward(L); break;
  }
  // Parameter gradients of the input projection over all steps: one GEMM each.
  const Mat<T>& x = *L.x;
  gemm_nt<T>(L.w_ih.dW(), L.dpre, x);  // dW_ih = dpre x^T
  if (s_.bias != RnnBias::None) L.b_ih.dv() = L.dpre.rowwise().sum();
  if (s_.bias == RnnBias::Double) L.b_hh.dv() = (s_.kind == RnnKind::GRU ? L.dhp : L.dpre).rowwise().sum();
  if (l > 0 || this->needs_input_grad_) {
    ensure_shape(L.dx, x.rows(), x.cols());
    gemm_tn<T>(L.dx, L.w_ih.W(), L.dpre);  // dx = W_ih^T dpre
  }
}

template <class T>
const Mat<T>& Recurrent<T>::forward(const Mat<T>& x, Mode mode) {
  if (x.rows() != s_.in) throw std::invalid_argument(rnn_kind_name(s_.kind) + ": input has " + std::to_string(x.rows()) +
                                                     " features, expected " + std::to_string(s_.in));
  if (x.cols() % steps_ != 0) throw std::invalid_argument(rnn_kind_name(s_.kind) + ": columns are not whole sequences");
  mode_ = mode;
  batch_ = x.cols() / steps_;
  const Mat<T>* in = &x;
  for (Index l = 0; l < s_.layers; ++l) {
    Layer& L = layers_[size_t(l)];
    L.x = in;
    L.fw.steps = steps_;
    run(L, L.fw, *in);
    in = &L.fw.h;
    if (l + 1 < s_.layers && mode == Mode::Train && s_.dropout > 0) {
      ensure_shape(L.mask, L.fw.h.rows(), L.fw.h.cols());
      ensure_shape(L.hd, L.fw.h.rows(), L.fw.h.cols());
      dropout_mask(L.mask, s_.dropout, splitmix64(seed_ + uint64_t(l) * 0x51ed27ULL + (random_step_ ? *random_step_ : 0)),
                   this->column_offset_ * L.mask.rows());
      L.hd.array() = L.fw.h.array() * L.mask.array();
      in = &L.hd;
    }
  }
  Layer& top = layers_.back();
  if (s_.output == RnnOutput::Sequence) return top.fw.h;
  ensure_shape(y_last_, s_.hidden, batch_);
  y_last_ = step_cols(top.fw.h, steps_ - 1, steps_);
  return y_last_;
}

template <class T>
const Mat<T>& Recurrent<T>::backward(const Mat<T>& gy) {
  Layer& top = layers_.back();
  ensure_shape(top.dh, s_.hidden, batch_ * steps_);
  if (s_.output == RnnOutput::Sequence) {
    top.dh = gy;
  } else {
    top.dh.setZero();
    step_cols(top.dh, steps_ - 1, steps_) = gy;
  }
  for (Index l = s_.layers - 1; l >= 0; --l) {
    Layer& L = layers_[size_t(l)];
    layer_backward(L, l);
    if (l > 0) {
      Layer& below = layers_[size_t(l - 1)];
      ensure_shape(below.dh, s_.hidden, L.dx.cols());
      const bool dropped = mode_ == Mode::Train && s_.dropout > 0;
      if (dropped) below.dh.array() = L.dx.array() * below.mask.array();
      else below.dh = L.dx;
    }
  }
  return layers_.front().dx;
}

template <class T>
void Recurrent<T>::reset_state() {
  for (Layer& L : layers_) {
    L.state_h.setZero();
    L.state_c.setZero();
  }
}

template <class T>
const Mat<T>& Recurrent<T>::step(const Mat<T>& x_t) {
  if (x_t.rows() != s_.in) throw std::invalid_argument(rnn_kind_name(s_.kind) + ": step input has " +
                                                       std::to_string(x_t.rows()) + " features, expected " + std::to_string(s_.in));
  // One step is the batched pass with T = 1 started from the carried state: the same code.
  const Mat<T>* in = &x_t;
  for (Layer& L : layers_) {
    if (L.state_h.rows() != s_.hidden || L.state_h.cols() != x_t.cols()) {  // new stream width: zero state
      L.state_h = Mat<T>::Zero(s_.hidden, x_t.cols());
      L.state_c = Mat<T>::Zero(s_.hidden, x_t.cols());
    }
    L.st.steps = 1;
    L.st.h0 = &L.state_h;
    L.st.c0 = &L.state_c;
    run(L, L.st, *in);
    L.state_h = L.st.h;
    if (s_.kind == RnnKind::LSTM) L.state_c = L.st.c;
    in = &L.state_h;
  }
  return layers_.back().state_h;
}

template <class T>
nlohmann::json Recurrent<T>::config() const {
  nlohmann::json j = {{"type", rnn_kind_name(s_.kind)}, {"in", s_.in}, {"hidden", s_.hidden}, {"layers", s_.layers},
                      {"bias", bias_name(s_.bias)}, {"return", s_.output == RnnOutput::Last ? "last" : "sequence"},
                      {"dropout", s_.dropout}, {"truncate", s_.truncate}};
  if (s_.kind == RnnKind::RNN) j["nonlinearity"] = act_name(s_.act);
  return j;
}

template class Recurrent<float>;
template class Recurrent<double>;

}  // namespace stickbot::nn
