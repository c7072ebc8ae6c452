#include "nn/optim.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "nn/parallel.h"

namespace stickbot::nn {

OptimConfig optim_config_from_json(const nlohmann::json& j) {
  static const std::set<std::string> keys = {"kind", "lr", "momentum", "nesterov", "betas", "eps", "amsgrad",
                                             "weight_decay", "decay", "decay_matrices_only"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!keys.count(it.key())) throw std::invalid_argument("optimizer: unknown key '" + it.key() + "'");
  OptimConfig c;
  c.kind = j.value("kind", c.kind);
  if (c.kind != "sgd" && c.kind != "adam" && c.kind != "adamax")
    throw std::invalid_argument("optimizer: unknown kind '" + c.kind + "' (valid: sgd, adam, adamax)");
  if (c.kind == "adamax") c.lr = 2e-3;  // PyTorch's default for Adamax
  if (c.kind == "sgd") c.lr = 1e-2;
  c.lr = j.value("lr", c.lr);
  c.momentum = j.value("momentum", c.momentum);
  c.nesterov = j.value("nesterov", c.nesterov);
  if (j.contains("betas")) {
    c.beta1 = j.at("betas").at(0).get<double>();
    c.beta2 = j.at("betas").at(1).get<double>();
  }
  c.eps = j.value("eps", c.eps);
  c.amsgrad = j.value("amsgrad", c.amsgrad);
  c.weight_decay = j.value("weight_decay", c.weight_decay);
  const std::string d = j.value("decay", std::string("l2"));
  if (d != "l2" && d != "decoupled") throw std::invalid_argument("optimizer: decay must be 'l2' or 'decoupled'");
  c.decay = d == "l2" ? DecayKind::L2 : DecayKind::Decoupled;
  c.decay_matrices_only = j.value("decay_matrices_only", c.decay_matrices_only);
  if (!(c.lr > 0)) throw std::invalid_argument("optimizer: lr must be > 0");
  if (c.nesterov && c.momentum <= 0) throw std::invalid_argument("optimizer: nesterov needs momentum > 0");
  return c;
}

nlohmann::json to_json(const OptimConfig& c) {
  return {{"kind", c.kind}, {"lr", c.lr}, {"momentum", c.momentum}, {"nesterov", c.nesterov},
          {"betas", {c.beta1, c.beta2}}, {"eps", c.eps}, {"amsgrad", c.amsgrad},
          {"weight_decay", c.weight_decay}, {"decay", c.decay == DecayKind::L2 ? "l2" : "decoupled"},
          {"decay_matrices_only", c.decay_matrices_only}};
}

template <class T>
Optimizer<T>::Optimizer(const OptimConfig& cfg, const std::vector<Param<T>*>& params, Index n) : cfg_(cfg) {
  if (cfg.kind == "sgd") kind_ = Kind::SGD;
  else if (cfg.kind == "adam") kind_ = Kind::Adam;
  else if (cfg.kind == "adamax") kind_ = Kind::AdaMax;
  else throw std::invalid_argument("optimizer: unknown kind '" + cfg.kind + "' (valid: sgd, adam, adamax)");
  m_ = Vec<T>::Zero(n);
  if (cfg.kind != "sgd") v_ = Vec<T>::Zero(n);
  if (cfg.kind == "adam" && cfg.amsgrad) vmax_ = Vec<T>::Zero(n);
  if (cfg.weight_decay > 0 && cfg.decay_matrices_only) {
    decay_mask_ = Vec<T>::Zero(n);
    for (const Param<T>* p : params)
      if (p->matrix) decay_mask_.segment(p->offset, p->size()).setOnes();
  }
}

template <class T>
std::vector<std::pair<std::string, Vec<T>*>> Optimizer<T>::state() {
  std::vector<std::pair<std::string, Vec<T>*>> s = {{"m", &m_}};
  if (v_.size()) s.push_back({"v", &v_});
  if (vmax_.size()) s.push_back({"vmax", &vmax_});
  return s;
}

namespace {

// The update loops, one instantiation per combination of options so the inner loop has no
// branches and vectorises. Weight decay: L2 adds wd * p to the gradient; decoupled shrinks p.
struct StepArgs {
  double lr, wd, b1, b2, eps, mu, bc1, bc2_sqrt;
  bool first, nesterov;
};

template <class T, bool L2, bool Decoupled, bool Masked>
inline T decayed_grad(T& p, T g, T lr, T wd, const T* mask, Index i) {
  const T dm = Masked ? mask[i] : T(1);
  if (Decoupled) p *= T(1) - lr * wd * dm;
  return L2 ? g + wd * dm * p : g;
}

template <class T, bool L2, bool Decoupled, bool Masked, bool AMS>
void adam(T* p, const T* g, T* m, T* v, T* vmax, const T* mask, Index i0, Index i1, const StepArgs& a) {
  const T lr = T(a.lr), wd = T(a.wd), b1 = T(a.b1), b2 = T(a.b2), eps = T(a.eps);
  const T step = lr / T(a.bc1), inv_bc2 = T(1) / T(a.bc2_sqrt);
  for (Index i = i0; i < i1; ++i) {
    const T gi = decayed_grad<T, L2, Decoupled, Masked>(p[i], g[i], lr, wd, mask, i);
    m[i] = b1 * m[i] + (T(1) - b1) * gi;
    v[i] = b2 * v[i] + (T(1) - b2) * gi * gi;
    T vi = v[i];
    if (AMS) { vmax[i] = std::max(vmax[i], vi); vi = vmax[i]; }
    p[i] -= step * m[i] / (std::sqrt(vi) * inv_bc2 + eps);
  }
}

template <class T, bool L2, bool Decoupled, bool Masked>
void adamax(T* p, const T* g, T* m, T* u, const T* mask, Index i0, Index i1, const StepArgs& a) {
  const T lr = T(a.lr), wd = T(a.wd), b1 = T(a.b1), b2 = T(a.b2), eps = T(a.eps), step = lr / T(a.bc1);
  for (Index i = i0; i < i1; ++i) {
    const T gi = decayed_grad<T, L2, Decoupled, Masked>(p[i], g[i], lr, wd, mask, i);
    m[i] = b1 * m[i] + (T(1) - b1) * gi;
    u[i] = std::max(b2 * u[i], std::abs(gi) + eps);
    p[i] -= step * m[i] / u[i];
  }
}

template <class T, bool L2, bool Decoupled, bool Masked>
void sgd(T* p, const T* g, T* buf, const T* mask, Index i0, Index i1, const StepArgs& a) {
  const T lr = T(a.lr), wd = T(a.wd), mu = T(a.mu);
  for (Index i = i0; i < i1; ++i) {
    T gi = decayed_grad<T, L2, Decoupled, Masked>(p[i], g[i], lr, wd, mask, i);
    if (mu != T(0)) {
      buf[i] = a.first ? gi : mu * buf[i] + gi;  // PyTorch starts the buffer at the first gradient
      gi = a.nesterov ? gi + mu * buf[i] : buf[i];
    }
    p[i] -= lr * gi;
  }
}

// Runs fn<L2, Decoupled, Masked>() for the runtime flags.
template <class F>
void dispatch_decay(bool l2, bool decoupled, bool masked, F&& fn) {
  if (!l2 && !decoupled) fn(std::false_type{}, std::false_type{}, std::false_type{});
  else if (l2 && !masked) fn(std::true_type{}, std::false_type{}, std::false_type{});
  else if (l2) fn(std::true_type{}, std::false_type{}, std::true_type{});
  else if (!masked) fn(std::false_type{}, std::true_type{}, std::false_type{});
  else fn(std::false_type{}, std::true_type{}, std::true_type{});
}

}  // namespace

template <class T>
void Optimizer<T>::step(T* p, const T* g, double lr) {
  ++t_;
  StepArgs a;
  a.lr = lr; a.wd = cfg_.weight_decay; a.b1 = cfg_.beta1; a.b2 = cfg_.beta2; a.eps = cfg_.eps;
  a.mu = cfg_.momentum; a.nesterov = cfg_.nesterov; a.first = t_ == 1;
  a.bc1 = 1 - std::pow(cfg_.beta1, double(t_));
  a.bc2_sqrt = std::sqrt(1 - std::pow(cfg_.beta2, double(t_)));
  const bool l2 = a.wd > 0 && cfg_.decay == DecayKind::L2, decoupled = a.wd > 0 && cfg_.decay == DecayKind::Decoupled;
  const T* mask = decay_mask_.size() ? decay_mask_.data() : nullptr;
  T *m = m_.data(), *v = v_.size() ? v_.data() : nullptr, *vmax = vmax_.size() ? vmax_.data() : nullptr;
  const Kind kind = kind_;
  // One pass over the buffer, split over threads: memory traffic, not arithmetic, bounds it.
  parallel_range(m_.size(), [&](Index i0, Index i1) {
    dispatch_decay(l2, decoupled, mask != nullptr, [&](auto L2, auto Dec, auto Masked) {
      constexpr bool kL2 = decltype(L2)::value, kDec = decltype(Dec)::value, kMasked = decltype(Masked)::value;
      if (kind == Kind::Adam) {
        if (vmax) adam<T, kL2, kDec, kMasked, true>(p, g, m, v, vmax, mask, i0, i1, a);
        else adam<T, kL2, kDec, kMasked, false>(p, g, m, v, vmax, mask, i0, i1, a);
      } else if (kind == Kind::AdaMax) {
        adamax<T, kL2, kDec, kMasked>(p, g, m, v, mask, i0, i1, a);
      } else {
        sgd<T, kL2, kDec, kMasked>(p, g, m, mask, i0, i1, a);
      }
    });
  });
}

template class Optimizer<float>;
template class Optimizer<double>;

}  // namespace stickbot::nn
