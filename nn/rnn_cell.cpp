// Elman RNN cell of nn/recurrent.h:  h_t = act(W_ih x_t + b + W_hh h_{t-1}).
#include <algorithm>
#include <type_traits>

#include "nn/gemm.h"
#include "nn/parallel.h"
#include "nn/recurrent.h"
#include "nn/small_gemm.h"
#include "nn/softplus_table.h"

namespace stickbot::nn {

template <class T>
void Recurrent<T>::rnn_forward(Layer& L, Work& w) {
  const T p = T(act_default_param(s_.act));
  for (Index t = 0; t < w.steps; ++t) {
    auto pre = step_cols(w.pre, t, w.steps);
    if (t > 0) gemm_nn<T>(pre, L.w_hh.W(), step_cols(w.h, t - 1, w.steps), T(1));  // + W_hh h_{t-1}
    else if (w.h0) gemm_nn<T>(pre, L.w_hh.W(), *w.h0, T(1));
    act_forward_into<T>(s_.act, p, pre, step_cols(w.h, t, w.steps));
  }
}

template <class T>
void Recurrent<T>::rnn_backward(Layer& L) {
  Work& w = L.fw;
  const Index T_ = w.steps, H = s_.hidden;
  const T p = T(act_default_param(s_.act));
  ensure_shape(L.dpre, H, w.h.cols());
  ensure_shape(L.dh_next, H, w.batch);
  for (Index t = T_ - 1; t >= 0; --t) {
    auto dh = step_cols(L.dh, t, T_);  // dL/dh_t from above (+ from h_{t+1} below)
    auto dpre = step_cols(L.dpre, t, T_);
    act_backward_into<T>(s_.act, p, step_cols(w.pre, t, T_), step_cols(w.h, t, T_), dh, dpre);
    const bool carry = t > 0 && !(s_.truncate > 0 && t % s_.truncate == 0);
    if (carry) {
      gemm_tn<T>(L.dh_next, L.w_hh.W(), dpre);  // dL/dh_{t-1} += W_hh^T dpre_t
      step_cols(L.dh, t - 1, T_) += L.dh_next;
    }
  }
  // dW_hh = sum_{t>=1} dpre_t h_{t-1}^T
  if (T_ == 1) L.w_hh.dW().setZero();
  for (Index t = 1; t < T_; ++t)
    gemm_nt<T>(L.w_hh.dW(), step_cols(L.dpre, t, T_), step_cols(w.h, t - 1, T_), t == 1 ? T(0) : T(1));
}

template <class T>
bool Recurrent<T>::rnn_infer(Layer& L, Work& w, const Mat<T>& x) {
  if constexpr (!std::is_same_v<T, float>) {
    return false;
  } else {
    const Index H = s_.hidden;
    if (s_.kind != RnnKind::RNN || w.h0 || !small_gemm_supported(H)) return false;
    const Index steps = w.steps, in = x.rows();
    const float* bias = input_bias(L);
    const float p = float(act_default_param(s_.act));
    const bool table_softplus = s_.act == Act::Softplus && p == 1.0f && softplus_table_supported(H);
    parallel_columns(w.batch, (in + H) * steps, [&](Index b0, Index b1) {
      constexpr Index kChunk = 72;  // in cache from step t to t + 1; 72 = 12 x 6 = 9 x 8 columns: no tail tiles
      for (Index c0 = b0; c0 < b1; c0 += kChunk) {
        const Index n = std::min(kChunk, b1 - c0);
        for (Index t = 0; t < steps; ++t) {
          // h_t = act(W_ih x_t + b + W_hh h_{t-1}) for samples c0 .. c0 + n (h_{-1} = 0)
          SmallGemmOperand ops[2];
          ops[0] = {L.w_ih.value, in, x.data() + (c0 * steps + t) * in, steps * in};
          int n_ops = 1;
          if (t > 0) ops[n_ops++] = {L.w_hh.value, H, w.h.data() + (c0 * steps + t - 1) * H, steps * H};
          float* h = w.h.data() + (c0 * steps + t) * H;
          small_gemm(H, n, ops, n_ops, bias, h, steps * H);
          if (table_softplus) {
            softplus_table(h, H, n, steps * H);
          } else {
            Eigen::Map<Mat<float>, 0, Eigen::OuterStride<>> hb(h, H, n, Eigen::OuterStride<>(steps * H));
            act_forward_into<float>(s_.act, p, hb, hb);
          }
        }
      }
    });
    return true;
  }
}

template bool Recurrent<float>::rnn_infer(Layer&, Work&, const Mat<float>&);
template bool Recurrent<double>::rnn_infer(Layer&, Work&, const Mat<double>&);
template void Recurrent<float>::rnn_forward(Layer&, Work&);
template void Recurrent<double>::rnn_forward(Layer&, Work&);
template void Recurrent<float>::rnn_backward(Layer&);
template void Recurrent<double>::rnn_backward(Layer&);

}  // namespace stickbot::nn
