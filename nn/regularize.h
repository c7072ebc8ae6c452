// nn/regularize.h — constraints applied around the optimizer step, over the flat buffers.
//
//   clip_grad_norm(grads, max)  scales all gradients so their global L2 norm is <= max
//                               (torch.nn.utils.clip_grad_norm_); returns the norm before.
//   apply_max_norm(params, c)   after the step: every weight matrix W with ||W||_F > c is
//                               scaled to norm c (Martinez et al. 2017 clip each weight matrix's
//                               norm to 1). Biases and BatchNorm parameters are left alone.
//                               per_row = true constrains each row (one unit's incoming
//                               weights, Keras max_norm style) instead of the whole matrix.
#pragma once

#include <vector>

#include "nn/param.h"

namespace stickbot::nn {

template <class T>
double clip_grad_norm(T* grads, Index n, double max_norm);

template <class T>
void apply_max_norm(const std::vector<Param<T>*>& params, double c, bool per_row = false);

}  // namespace stickbot::nn
