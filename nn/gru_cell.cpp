// GRU cell of nn/recurrent.h, PyTorch equations and gate order [r z n]:
//   r, z = sigmoid(W_i x + b_i + W_h h + b_h) blocks;  n = tanh(W_in x + b_in + r (W_hn h + b_hn))
//   h_t = (1 - z) n + z h_{t-1}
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
void Recurrent<T>::gru_forward(Layer& L, Work& w) {
  const Index H = s_.hidden, S = w.steps;
  const bool b_hh = s_.bias == RnnBias::Double;
  ensure_shape(w.hp, 3 * H, w.h.cols());
  for (Index t = 0; t < S; ++t) {
    auto pre = step_cols(w.pre, t, S), hp = step_cols(w.hp, t, S), h = step_cols(w.h, t, S);
    const bool have_prev = t > 0 || w.h0;
    const Mat<T>& hs = t > 0 ? w.h : (w.h0 ? *w.h0 : w.h);  // h_{t-1}: this pass, or the carried state
    const auto hprev = step_cols(hs, t > 0 ? t - 1 : 0, t > 0 ? S : 1);
    if (b_hh) hp.colwise() = L.b_hh.v();
    else hp.setZero();
    if (t > 0) gemm_nn<T>(hp, L.w_hh.W(), step_cols(w.h, t - 1, S), T(1));
    else if (w.h0) gemm_nn<T>(hp, L.w_hh.W(), *w.h0, T(1));
    parallel_columns(w.batch, 3 * H, [&](Index c0, Index c1) {
      const Index n = c1 - c0;
      auto g = pre.middleCols(c0, n);
      const auto hpb = hp.middleCols(c0, n);
      g.topRows(2 * H) = sigmoid((g.topRows(2 * H) + hpb.topRows(2 * H)).array()).matrix();             // r, z
      g.bottomRows(H) = (g.bottomRows(H).array() + g.topRows(H).array() * hpb.bottomRows(H).array()).tanh().matrix();  // n
      const auto z = g.middleRows(H, H).array(), nn_ = g.bottomRows(H).array();
      if (have_prev) {
        h.middleCols(c0, n) = ((T(1) - z) * nn_ + z * hprev.middleCols(c0, n).array()).matrix();
      } else {
        h.middleCols(c0, n) = ((T(1) - z) * nn_).matrix();
      }
    });
  }
}

template <class T>
void Recurrent<T>::gru_backward(Layer& L) {
  Work& w = L.fw;
  const Index S = w.steps, H = s_.hidden;
  ensure_shape(L.dpre, 3 * H, w.h.cols());
  ensure_shape(L.dhp, 3 * H, w.h.cols());
  ensure_shape(L.dh_next, H, w.batch);
  for (Index t = S - 1; t >= 0; --t) {
    const auto g = step_cols(w.pre, t, S), hp = step_cols(w.hp, t, S);
    auto dh = step_cols(L.dh, t, S);
    auto dpre = step_cols(L.dpre, t, S), dhp = step_cols(L.dhp, t, S);
    const bool carry = t > 0 && !(s_.truncate > 0 && t % s_.truncate == 0);
    parallel_columns(w.batch, 3 * H, [&](Index c0, Index c1) {
      const Index n = c1 - c0;
      const auto r = g.topRows(H).middleCols(c0, n).array(), z = g.middleRows(H, H).middleCols(c0, n).array();
      const auto nn_ = g.bottomRows(H).middleCols(c0, n).array(), hpn = hp.bottomRows(H).middleCols(c0, n).array();
      const auto dhb = dh.middleCols(c0, n).array();
      auto d = dpre.middleCols(c0, n);
      auto dp = dhp.middleCols(c0, n);
      d.bottomRows(H) = (dhb * (T(1) - z) * (T(1) - nn_.square())).matrix();  // d pre_n
      if (t > 0) d.middleRows(H, H) = (dhb * (step_cols(w.h, t - 1, S).middleCols(c0, n).array() - nn_) * z * (T(1) - z)).matrix();
      else d.middleRows(H, H) = (dhb * (-nn_) * z * (T(1) - z)).matrix();     // h_{-1} = 0
      d.topRows(H) = (d.bottomRows(H).array() * hpn * r * (T(1) - r)).matrix();  // d pre_r
      dp.topRows(2 * H) = d.topRows(2 * H);
      dp.bottomRows(H) = (d.bottomRows(H).array() * r).matrix();
    });
    if (carry) {  // dL/dh_{t-1} += dh z + W_hh^T dhp
      gemm_tn<T>(L.dh_next, L.w_hh.W(), dhp);
      auto prev = step_cols(L.dh, t - 1, S);
      prev += L.dh_next + (dh.array() * g.middleRows(H, H).array()).matrix();
    }
  }
  if (S == 1) L.w_hh.dW().setZero();
  for (Index t = 1; t < S; ++t)
    gemm_nt<T>(L.w_hh.dW(), step_cols(L.dhp, t, S), step_cols(w.h, t - 1, S), t == 1 ? T(0) : T(1));
}

template void Recurrent<float>::gru_forward(Layer&, Work&);
template void Recurrent<double>::gru_forward(Layer&, Work&);
template void Recurrent<float>::gru_backward(Layer&);
template void Recurrent<double>::gru_backward(Layer&);

}  // namespace stickbot::nn
