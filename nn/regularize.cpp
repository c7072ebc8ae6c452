#include "nn/regularize.h"

#include <cmath>

#include "nn/parallel.h"

namespace stickbot::nn {

template <class T>
double clip_grad_norm(T* g, Index n, double max_norm) {
  const double norm = std::sqrt(parallel_sum(n, [&](Index i0, Index i1) {
    return Eigen::Map<Vec<T>>(g + i0, i1 - i0).template cast<double>().squaredNorm();
  }));
  if (norm > max_norm && norm > 0) {
    const T f = T(max_norm / (norm + 1e-6));  // PyTorch adds 1e-6
    parallel_range(n, [&](Index i0, Index i1) { Eigen::Map<Vec<T>>(g + i0, i1 - i0) *= f; });
  }
  return norm;
}

template <class T>
void apply_max_norm(const std::vector<Param<T>*>& params, double c, bool per_row) {
  for (const Param<T>* p : params) {
    if (!p->matrix) continue;
    auto W = p->W();
    if (per_row) {
      for (Index r = 0; r < W.rows(); ++r) {
        const double nr = W.row(r).norm();
        if (nr > c) W.row(r) *= T(c / nr);
      }
    } else {
      const double nw = W.norm();
      if (nw > c) W *= T(c / nw);
    }
  }
}

template double clip_grad_norm<float>(float*, Index, double);
template double clip_grad_norm<double>(double*, Index, double);
template void apply_max_norm<float>(const std::vector<Param<float>*>&, double, bool);
template void apply_max_norm<double>(const std::vector<Param<double>*>&, double, bool);

}  // namespace stickbot::nn
