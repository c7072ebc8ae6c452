// nn/recurrent.h — recurrent layers with PyTorch semantics: RNN (Elman), LSTM, GRU.
//
// Shapes (nn/tensor.h): the input is in x (B*T) with column b*T + t = sample b, step t (PyTorch
// batch_first memory layout); T comes from set_steps (Network::forward's `steps`). The output is
// hidden x (B*T) for return = Sequence (many-to-many) or hidden x B, the last step, for
// return = Last (many-to-one). The initial state is zero for every sequence.
//
// Equations (h = hidden state, c = LSTM cell, per layer; PyTorch order of gate blocks):
//   RNN   h_t = act(W_ih x_t + b_ih + W_hh h_{t-1} + b_hh)           act: tanh | relu | softplus
//   LSTM  [i f g o] = W_ih x_t + b_ih + W_hh h_{t-1} + b_hh;  i, f, o = sigmoid, g = tanh
//         c_t = f c_{t-1} + i g;  h_t = o tanh(c_t)
//   GRU   [r z] = sigmoid(W_i[rz] x_t + b_i[rz] + W_h[rz] h_{t-1} + b_h[rz])
//         n = tanh(W_in x_t + b_in + r (W_hn h_{t-1} + b_hn));  h_t = (1 - z) n + z h_{t-1}
// Parameters per layer k (PyTorch names): weight_ih_l{k} (G*hidden x in), weight_hh_l{k}
// (G*hidden x hidden), bias_ih_l{k}, bias_hh_l{k} with G = 1, 4, 3. Bias::Single keeps only
// bias_ih (Keras' single bias: the STONES network has 12,792 weights so); Bias::None has none.
// `layers` > 1 stacks layers of the same width with optional dropout between them (as
// torch.nn.RNN's num_layers and dropout).
//
// Cost: the input projection of all time steps is one GEMM per layer; each step adds one GEMM
// W_hh h_{t-1} over the whole batch (skipped at t = 0, where h = 0). Backward: BPTT over the
// window; with truncate = k > 0 the state gradient is cut every k steps (chunks [0,k), [k,2k),
// ...), so k >= T is exactly full BPTT.
#pragma once

#include <string>
#include <vector>

#include "nn/activation.h"
#include "nn/module.h"

namespace stickbot::nn {

enum class RnnKind { RNN, LSTM, GRU };
enum class RnnBias { Double, Single, None };
enum class RnnOutput { Sequence, Last };

struct RecurrentSpec {
  RnnKind kind = RnnKind::RNN;
  Index in = 0, hidden = 0, layers = 1;
  Act act = Act::Tanh;  // RNN only
  RnnBias bias = RnnBias::Double;
  RnnOutput output = RnnOutput::Sequence;
  double dropout = 0;   // between stacked layers, Train mode only
  Index truncate = 0;   // truncated BPTT length; 0 = full
};

// The B columns of step t of an R x (B*T) matrix (batch-major columns), as a strided view.
template <class M>
auto step_cols(M& m, Index t, Index T) {
  using S = typename M::Scalar;
  return Eigen::Map<Mat<S>, 0, Eigen::OuterStride<>>(m.data() + t * m.rows(), m.rows(), m.cols() / T,
                                                      Eigen::OuterStride<>(T * m.rows()));
}
template <class M>
auto step_cols(const M& m, Index t, Index T) {
  using S = typename M::Scalar;
  return Eigen::Map<const Mat<S>, 0, Eigen::OuterStride<>>(m.data() + t * m.rows(), m.rows(), m.cols() / T,
                                                            Eigen::OuterStride<>(T * m.rows()));
}

template <class T>
class Recurrent : public Module<T> {
 public:
  explicit Recurrent(const RecurrentSpec& spec);

  const Mat<T>& forward(const Mat<T>& x, Mode mode) override;
  const Mat<T>& backward(const Mat<T>& gy) override;
  void collect(Collector<T>& c, const std::string& prefix) override;
  Index in_features() const override { return s_.in; }
  Index out_features() const override { return s_.hidden; }
  nlohmann::json config() const override;
  void set_steps(Index steps) override { steps_ = steps; }
  Index out_steps(Index in_steps) const override { return s_.output == RnnOutput::Last ? 1 : in_steps; }
  const Mat<T>& step(const Mat<T>& x_t) override;
  void reset_state() override;

  const RecurrentSpec& spec() const { return s_; }
  void set_truncate(Index k) { s_.truncate = k; }

 private:
  // What one pass of a layer over T steps keeps (batched forward, or one streaming step).
  struct Work {
    Index steps = 1, batch = 0;
    Mat<T> pre;        // G*H x B*T: input projection + biases, then the activated gates
    Mat<T> hp;         // GRU: 3H x B*T, W_hh h_{t-1} + b_hh (its n block is needed in backward)
    Mat<T> h, c, tc;   // H x B*T: outputs; LSTM cell and tanh(cell)
    const Mat<T>* h0 = nullptr;  // initial state (streaming), else zero
    const Mat<T>* c0 = nullptr;
  };
  struct Layer {
    Param<T> w_ih, w_hh, b_ih, b_hh;
    Work fw, st;        // batched forward; streaming step
    Vec<T> bsum;       // b_ih + b_hh
    Mat<T> mask, hd;   // dropout on this layer's output (layers below the top)
    Mat<T> dpre, dhp, dh, dx;
    Mat<T> dh_next, dc_next, tmp;  // H x B carries in BPTT
    Mat<T> state_h, state_c;       // streaming state, H x B
    const Mat<T>* x = nullptr;
  };

  Index gates() const { return s_.kind == RnnKind::LSTM ? 4 : s_.kind == RnnKind::GRU ? 3 : 1; }
  Index layer_in(Index l) const { return l == 0 ? s_.in : s_.hidden; }

  void run(Layer& L, Work& w, const Mat<T>& x);  // input projection, then the cell over w.steps
  // Mode::Infer, Elman, float, zero initial state: each step's input and recurrent products,
  // bias and activation fused per tile of samples (nn/small_gemm.h). False when not applicable.
  bool rnn_infer(Layer& L, Work& w, const Mat<T>& x);
  // The bias the input projection adds (null without biases): b_ih, or b_ih + b_hh (in L.bsum).
  const T* input_bias(Layer& L);
  void layer_backward(Layer& L, Index l);          // L.dh holds dL/dh for every step

  void rnn_forward(Layer& L, Work& w);
  void lstm_forward(Layer& L, Work& w);
  void gru_forward(Layer& L, Work& w);
  void rnn_backward(Layer& L);
  void lstm_backward(Layer& L);
  void gru_backward(Layer& L);

  RecurrentSpec s_;
  std::vector<Layer> layers_;
  Index steps_ = 1, batch_ = 0;
  Mode mode_ = Mode::Eval;
  uint64_t seed_ = 0;
  const uint64_t* random_step_ = nullptr;
  Mat<T> y_last_, dtop_;
};

// "rnn" | "lstm" | "gru" and back; throws std::invalid_argument listing valid names.
RnnKind parse_rnn_kind(const std::string& s);
std::string rnn_kind_name(RnnKind k);

}  // namespace stickbot::nn
