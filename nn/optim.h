// nn/optim.h — optimizers over the network's flat parameter and gradient buffers.
//
// PyTorch update rules (torch.optim, v1.13), g = gradient (+ wd * p for L2 decay):
//   SGD     v = mu v + g (dampening 0);  p -= lr * (nesterov ? g + mu v : v)
//   Adam    m = b1 m + (1-b1) g;  v = b2 v + (1-b2) g^2;  vmax = max(vmax, v) with AMSGrad
//           p -= lr / (1 - b1^t) * m / (sqrt(v or vmax) / sqrt(1 - b2^t) + eps)
//   AdaMax  m = b1 m + (1-b1) g;  u = max(b2 u, |g| + eps);  p -= lr / (1 - b1^t) * m / u
// Weight decay: `l2` adds wd * p to the gradient (torch's weight_decay); `decoupled` scales
// p *= 1 - lr * wd before the step (AdamW). It applies to every parameter, as in PyTorch,
// unless decay_matrices_only is set (then biases and BatchNorm parameters are exempt).
// step() runs in parallel over the buffer; the result does not depend on the thread count.
#pragma once

#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "nn/param.h"
#include "nn/tensor.h"

namespace stickbot::nn {

enum class DecayKind { L2, Decoupled };

struct OptimConfig {
  std::string kind = "adam";  // sgd | adam | adamax
  double lr = 1e-3;
  double momentum = 0.0;      // sgd
  bool nesterov = false;      // sgd
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;  // adam / adamax
  bool amsgrad = false;       // adam
  double weight_decay = 0.0;
  DecayKind decay = DecayKind::L2;
  bool decay_matrices_only = false;
};

// From JSON {"kind":"adam","lr":1e-3,"betas":[0.9,0.999],"eps":1e-8,"amsgrad":false,
// "momentum":0,"nesterov":false,"weight_decay":0,"decay":"l2"|"decoupled",
// "decay_matrices_only":false}; unknown keys are errors.
OptimConfig optim_config_from_json(const nlohmann::json& j);
nlohmann::json to_json(const OptimConfig& c);

template <class T>
class Optimizer {
 public:
  // params: the network's parameter list (for the decay mask); n: flat buffer length.
  Optimizer(const OptimConfig& cfg, const std::vector<Param<T>*>& params, Index n);

  // One update of `p` with gradient `g` at learning rate lr (from a schedule).
  void step(T* p, const T* g, double lr);

  const OptimConfig& config() const { return cfg_; }
  long long steps() const { return t_; }
  // Optimizer state (moments and step count) for checkpoints: named flat arrays.
  std::vector<std::pair<std::string, Vec<T>*>> state();
  void set_steps(long long t) { t_ = t; }

 private:
  enum class Kind { SGD, Adam, AdaMax };
  OptimConfig cfg_;
  Kind kind_ = Kind::Adam;
  long long t_ = 0;
  Vec<T> m_, v_, vmax_;     // sgd uses m_ as the momentum buffer
  Vec<T> decay_mask_;       // 1 where weight decay applies (empty = everywhere)
};

}  // namespace stickbot::nn
