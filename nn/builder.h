// nn/builder.h — module trees from JSON architectures, and the paper networks.
//
// Architecture JSON (the same text Module::config() writes, so model files rebuild exactly):
//   {"type":"sequential","layers":[ layer, ... ]}      each layer may carry "name"
//   {"type":"linear","in":34,"out":1024,"bias":true,"init":"kaiming_normal","max_norm":1}
//   {"type":"batchnorm1d","features":1024,"eps":1e-5,"momentum":0.1,"affine":true}
//   {"type":"dropout","p":0.5}
//   {"type":"relu"} {"type":"leaky_relu","negative_slope":0.01} {"type":"elu","alpha":1}
//   {"type":"softplus","beta":1} {"type":"tanh"} {"type":"sigmoid"} {"type":"identity"}
//   {"type":"residual","body":{...}}
//   {"type":"rnn"|"lstm"|"gru","in":72,"hidden":64,"layers":1,"nonlinearity":"softplus" (rnn),
//    "bias":"double"|"single"|"none","return":"sequence"|"last","dropout":0,"truncate":0}
//    (nn/recurrent.h)
// Inside a sequential, "in" / "features" may be omitted: they follow the previous layer's
// output. The outermost layer needs "in" (or pass in_features). Errors (unknown type or key,
// missing size, mismatched sizes) throw std::invalid_argument naming the JSON path.
#pragma once

#include <nlohmann/json.hpp>

#include "nn/module.h"

namespace stickbot::nn {

template <class T>
ModulePtr<T> build_module(const nlohmann::json& architecture, Index in_features = -1);

// Martinez et al. 2017 baseline: Linear(in, w) + BN + ReLU + Dropout, `blocks` residual blocks
// of 2 x [Linear(w, w) + BN + ReLU + Dropout], Linear(w, out). Kaiming-normal weights; every
// Linear clips its weight matrix to Frobenius norm max_norm in the graph (their code; 0 = off).
// Parameter names: input.linear.weight, blocks.0.linear1.weight, blocks.0.bn1.running_mean,
// ..., output.weight. With in = 34, out = 51, w = 1024, blocks = 2: 4,296,755 parameters.
struct MartinezSpec {
  Index in = 34, out = 51, width = 1024, blocks = 2;
  double dropout = 0.5;
  bool batchnorm = true;
  double max_norm = 1.0;
};
nlohmann::json martinez_architecture(const MartinezSpec& s = MartinezSpec());

}  // namespace stickbot::nn
