// nn/init.h — parameter initialisers, drawn from a seeded nn::Rng (same seed, same weights).
#pragma once

#include <string>

#include "nn/param.h"
#include "nn/rng.h"

namespace stickbot::nn {

// Fills p.value according to p.init, p.fan_in and p.fan_out.
template <class T>
void initialize(const Param<T>& p, Rng& rng);

// "zeros", "ones", "torch", "kaiming_normal", "kaiming_uniform", "xavier_normal",
// "xavier_uniform". parse_init throws std::invalid_argument listing the valid names.
std::string init_name(Init i);
Init parse_init(const std::string& name);

}  // namespace stickbot::nn
