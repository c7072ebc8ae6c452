#include "nn/init.h"

#include <cmath>
#include <stdexcept>

namespace stickbot::nn {

namespace {
struct InitName { Init init; const char* name; };
constexpr InitName kNames[] = {
    {Init::Zeros, "zeros"},
    {Init::Ones, "ones"},
    {Init::TorchDefault, "torch"},
    {Init::KaimingNormal, "kaiming_normal"},
    {Init::KaimingUniform, "kaiming_uniform"},
    {Init::XavierNormal, "xavier_normal"},
    {Init::XavierUniform, "xavier_uniform"},
};
}  // namespace

std::string init_name(Init i) {
  for (const auto& n : kNames) if (n.init == i) return n.name;
  return "zeros";
}

Init parse_init(const std::string& name) {
  std::string valid;
  for (const auto& n : kNames) {
    if (name == n.name) return n.init;
    valid += std::string(valid.empty() ? "" : ", ") + n.name;
  }
  throw std::invalid_argument("unknown initialiser '" + name + "' (valid: " + valid + ")");
}

template <class T>
void initialize(const Param<T>& p, Rng& rng) {
  const double fan_in = double(std::max<Index>(p.fan_in, 1));
  const double fan_avg = double(std::max<Index>(p.fan_in + p.fan_out, 2)) / 2;
  auto uniform = [&](double a) { for (Index i = 0; i < p.size(); ++i) p.value[i] = T(rng.uniform(-a, a)); };
  auto normal = [&](double s) { for (Index i = 0; i < p.size(); ++i) p.value[i] = T(s * rng.normal()); };
  switch (p.init) {
    case Init::Zeros: p.v().setZero(); break;
    case Init::Ones: p.v().setOnes(); break;
    case Init::TorchDefault: uniform(1.0 / std::sqrt(fan_in)); break;
    case Init::KaimingNormal: normal(std::sqrt(2.0 / fan_in)); break;
    case Init::KaimingUniform: uniform(std::sqrt(6.0 / fan_in)); break;
    case Init::XavierNormal: normal(std::sqrt(1.0 / fan_avg)); break;
    case Init::XavierUniform: uniform(std::sqrt(3.0 / fan_avg)); break;
  }
}

template void initialize<float>(const Param<float>&, Rng&);
template void initialize<double>(const Param<double>&, Rng&);

}  // namespace stickbot::nn
