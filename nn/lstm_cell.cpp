// LSTM cell of nn/recurrent.h, PyTorch gate order [i f g o]:
//   i, f, o = sigmoid, g = tanh;  c_t = f c_{t-1} + i g;  h_t = o tanh(c_t).
#include "nn/gemm.h"
#include "nn/parallel.h"
#include "nn/recurrent.h"

namespace stickbot::nn {

namespace {
template <class A>
auto sigmoid(const A& a) {
  using S = typename A::Scalar;
  return S(1) / (S(1) + (-a).exp());
}
}  // namespace

template <class T>
void Recurrent<T>::lstm_forward(Layer& L, Work& w) {
  const Index H = s_.hidden, S = w.steps;
  ensure_shape(w.c, H, w.h.cols());
  ensure_shape(w.tc, H, w.h.cols());
  for (Index t = 0; t < S; ++t) {
    auto pre = step_cols(w.pre, t, S);
    const bool have_prev = t > 0 || w.h0;
    if (t > 0) gemm_nn<T>(pre, L.w_hh.W(), step_cols(w.h, t - 1, S), T(1));
    else if (w.h0) gemm_nn<T>(pre, L.w_hh.W(), *w.h0, T(1));
    auto c = step_cols(w.c, t, S), tc = step_cols(w.tc, t, S), h = step_cols(w.h, t, S);
    const Mat<T>& cs = t > 0 ? w.c : (w.c0 ? *w.c0 : w.c);  // c_{t-1}: this pass, or the carried state
    const auto cprev = step_cols(cs, t > 0 ? t - 1 : 0, t > 0 ? S : 1);
    parallel_columns(w.batch, 4 * H, [&](Index c0, Index c1) {
      const Index n = c1 - c0;
      auto g = pre.middleCols(c0, n);
      g.topRows(2 * H) = sigmoid(g.topRows(2 * H).array()).matrix();           // i, f
      g.middleRows(2 * H, H) = g.middleRows(2 * H, H).array().tanh().matrix();  // g
      g.bottomRows(H) = sigmoid(g.bottomRows(H).array()).matrix();              // o
      auto ct = c.middleCols(c0, n);
      if (have_prev) {
        ct = (g.middleRows(H, H).array() * cprev.middleCols(c0, n).array() +
              g.topRows(H).array() * g.middleRows(2 * H, H).array()).matrix();
      } else {
        ct = (g.topRows(H).array() * g.middleRows(2 * H, H).array()).matrix();
      }
      tc.middleCols(c0, n) = ct.array().tanh().matrix();
      h.middleCols(c0, n) = (g.bottomRows(H).array() * tc.middleCols(c0, n).array()).matrix();
    });
  }
}

template <class T>
void Recurrent<T>::lstm_backward(Layer& L) {
  Work& w = L.fw;
  const Index S = w.steps, H = s_.hidden;
  ensure_shape(L.dpre, 4 * H, w.h.cols());
  ensure_shape(L.dh_next, H, w.batch);
  ensure_shape(L.dc_next, H, w.batch);
  bool carry_c = false;
  for (Index t = S - 1; t >= 0; --t) {
    const auto g = step_cols(w.pre, t, S);  // activated gates i f g o
    const auto tc = step_cols(w.tc, t, S);
    auto dh = step_cols(L.dh, t, S);
    auto dpre = step_cols(L.dpre, t, S);
    const bool carry = t > 0 && !(s_.truncate > 0 && t % s_.truncate == 0);
    parallel_columns(w.batch, 4 * H, [&](Index c0, Index c1) {
      const Index n = c1 - c0;
      const auto gi = g.topRows(H).middleCols(c0, n).array(), gf = g.middleRows(H, H).middleCols(c0, n).array();
      const auto gg = g.middleRows(2 * H, H).middleCols(c0, n).array(), go = g.bottomRows(H).middleCols(c0, n).array();
      const auto tcb = tc.middleCols(c0, n).array();
      const auto dhb = dh.middleCols(c0, n).array();
      auto dcn = L.dc_next.middleCols(c0, n).array();
      // dc = dh o (1 - tanh(c)^2) + dc from step t+1
      if (carry_c) dcn = dhb * go * (T(1) - tcb.square()) + dcn;
      else dcn = dhb * go * (T(1) - tcb.square());
      auto d = dpre.middleCols(c0, n);
      d.bottomRows(H) = (dhb * tcb * go * (T(1) - go)).matrix();                    // o
      d.topRows(H) = (dcn * gg * gi * (T(1) - gi)).matrix();                        // i
      d.middleRows(2 * H, H) = (dcn * gi * (T(1) - gg.square())).matrix();          // g
      if (t > 0) d.middleRows(H, H) = (dcn * step_cols(w.c, t - 1, S).middleCols(c0, n).array() * gf * (T(1) - gf)).matrix();
      else d.middleRows(H, H).setZero();                                            // c_{-1} = 0
      dcn = dcn * gf;  // to step t-1
    });
    carry_c = carry;
    if (carry) {
      gemm_tn<T>(L.dh_next, L.w_hh.W(), dpre);
      step_cols(L.dh, t - 1, S) += L.dh_next;
    }
  }
  if (S == 1) L.w_hh.dW().setZero();
  for (Index t = 1; t < S; ++t)
    gemm_nt<T>(L.w_hh.dW(), step_cols(L.dpre, t, S), step_cols(w.h, t - 1, S), t == 1 ? T(0) : T(1));
}

template void Recurrent<float>::lstm_forward(Layer&, Work&);
template void Recurrent<double>::lstm_forward(Layer&, Work&);
template void Recurrent<float>::lstm_backward(Layer&);
template void Recurrent<double>::lstm_backward(Layer&);

}  // namespace stickbot::nn
