// tests/nn/gradcheck.h — finite-difference gradient checks in double precision.
//
// The scalar checked is L = sum(R .* y) for a fixed random R, so dL/dy = R. Every parameter
// element (or a seeded sample of `max_per_tensor` of them) and every input element is
// perturbed by +-h; the central difference is compared with the analytic gradient. The error
// reported per tensor is ||analytic - numeric|| / max(||analytic||, ||numeric||).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "nn/network.h"
#include "nn/rng.h"

namespace stickbot::test {

using nn::Index;
using MatD = nn::Mat<double>;

inline MatD random_mat(Index r, Index c, uint64_t seed, double scale = 1.0) {
  nn::Rng rng(seed);
  MatD m(r, c);
  for (Index i = 0; i < m.size(); ++i) m.data()[i] = scale * rng.normal();
  return m;
}

struct GradCheckResult {
  double worst = 0;
  std::string worst_tensor;
};

// A gradient that is exactly zero in theory (a bias followed by BatchNorm) comes out as
// rounding noise in both: below kZeroGrad in norm, both count as zero and agree.
constexpr double kZeroGrad = 1e-7;

inline double rel_err(const nn::Vec<double>& a, const nn::Vec<double>& n) {
  const double s = std::max(a.norm(), n.norm());
  if (s < kZeroGrad) return 0;
  return (a - n).norm() / s;
}

// Network in `mode`, input x (steps as Network::forward), R of the output's shape.
inline GradCheckResult grad_check(nn::Network<double>& net, const MatD& x, nn::Mode mode, Index steps = 1,
                                  double h = 1e-6, Index max_per_tensor = 200, uint64_t seed = 7) {
  net.set_needs_input_grad(true);
  const uint64_t rstep = net.random_step();
  net.set_random_step(rstep);
  const MatD y0 = net.forward(x, mode, steps);
  const MatD R = random_mat(y0.rows(), y0.cols(), 99);
  auto loss = [&](const MatD& xin) {
    net.touch_params();          // parameters are perturbed in place
    net.set_random_step(rstep);  // the same dropout masks on every pass
    return (R.array() * net.forward(xin, mode, steps).array()).sum();
  };
  net.set_random_step(rstep);
  net.forward(x, mode, steps);
  const MatD gx = net.backward(R);
  const nn::Vec<double> grads = Eigen::Map<nn::Vec<double>>(net.grads(), net.flat_size());

  GradCheckResult res;
  nn::Rng pick(seed);
  for (nn::Param<double>* p : net.param_list()) {
    const Index n = p->size(), k = std::min(n, max_per_tensor);
    nn::Vec<double> a(k), num(k);
    for (Index s = 0; s < k; ++s) {
      const Index i = k == n ? s : Index(pick.below(uint64_t(n)));
      const double orig = p->value[i];
      p->value[i] = orig + h; const double lp = loss(x);
      p->value[i] = orig - h; const double lm = loss(x);
      p->value[i] = orig;
      num(s) = (lp - lm) / (2 * h);
      a(s) = grads(p->offset + i);
    }
    const double e = rel_err(a, num);
    if (e > res.worst) { res.worst = e; res.worst_tensor = p->name; }
  }
  {
    MatD xp = x;
    const Index n = x.size(), k = std::min(n, max_per_tensor);
    nn::Vec<double> a(k), num(k);
    for (Index s = 0; s < k; ++s) {
      const Index i = k == n ? s : Index(pick.below(uint64_t(n)));
      const double orig = xp.data()[i];
      xp.data()[i] = orig + h; const double lp = loss(xp);
      xp.data()[i] = orig - h; const double lm = loss(xp);
      xp.data()[i] = orig;
      num(s) = (lp - lm) / (2 * h);
      a(s) = gx.data()[i];
    }
    const double e = rel_err(a, num);
    if (e > res.worst) { res.worst = e; res.worst_tensor = "input"; }
  }
  net.set_random_step(rstep);
  return res;
}

}  // namespace stickbot::test
