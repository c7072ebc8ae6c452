#include "nn/optim.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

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

template <class T>
void Optimizer<T>::step(T* p, const T* g, double lr_d) {
  ++t_;
  const Index n = m_.size();
  const T lr = T(lr_d), wd = T(cfg_.weight_decay);
  const bool l2 = wd > 0 && cfg_.decay == DecayKind::L2;
  const bool decoupled = wd > 0 && cfg_.decay == DecayKind::Decoupled;
  const T* mask = decay_mask_.size() ? decay_mask_.data() : nullptr;
  T* m = m_.data();
  T* v = v_.size() ? v_.data() : nullptr;
  T* vmax = vmax_.size() ? vmax_.data() : nullptr;
  const T b1 = T(cfg_.beta1), b2 = T(cfg_.beta2), eps = T(cfg_.eps), mu = T(cfg_.momentum);
  const T bc1 = T(1) - T(std::pow(cfg_.beta1, double(t_)));
  const T bc2_sqrt = T(std::sqrt(1 - std::pow(cfg_.beta2, double(t_))));
  const bool first = t_ == 1;

  // Each branch is one pass over the buffer: memory traffic, not arithmetic, bounds it.
  parallel_range(n, [&](Index i0, Index i1) {
    if (kind_ == Kind::Adam) {
      const T step_size = lr / bc1;
      for (Index i = i0; i < i1; ++i) {
        const T dm = mask ? mask[i] : T(1);
        if (decoupled) p[i] *= T(1) - lr * wd * dm;
        const T gi = l2 ? g[i] + wd * dm * p[i] : g[i];
        m[i] = b1 * m[i] + (T(1) - b1) * gi;
        v[i] = b2 * v[i] + (T(1) - b2) * gi * gi;
        T vi = v[i];
        if (vmax) { vmax[i] = std::max(vmax[i], vi); vi = vmax[i]; }
        p[i] -= step_size * m[i] / (std::sqrt(vi) / bc2_sqrt + eps);
      }
    } else if (kind_ == Kind::AdaMax) {
      const T step_size = lr / bc1;
      for (Index i = i0; i < i1; ++i) {
        const T dm = mask ? mask[i] : T(1);
        if (decoupled) p[i] *= T(1) - lr * wd * dm;
        const T gi = l2 ? g[i] + wd * dm * p[i] : g[i];
        m[i] = b1 * m[i] + (T(1) - b1) * gi;
        v[i] = std::max(b2 * v[i], std::abs(gi) + eps);
        p[i] -= step_size * m[i] / v[i];
      }
    } else {  // sgd
      for (Index i = i0; i < i1; ++i) {
        const T dm = mask ? mask[i] : T(1);
        if (decoupled) p[i] *= T(1) - lr * wd * dm;
        T gi = l2 ? g[i] + wd * dm * p[i] : g[i];
        if (mu != T(0)) {
          m[i] = first ? gi : mu * m[i] + gi;  // PyTorch starts the buffer at the first gradient
          gi = cfg_.nesterov ? gi + mu * m[i] : m[i];
        }
        p[i] -= lr * gi;
      }
    }
  });
}

template class Optimizer<float>;
template class Optimizer<double>;

}  // namespace stickbot::nn
