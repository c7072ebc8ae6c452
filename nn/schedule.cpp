#include "nn/schedule.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

namespace stickbot::nn {

double Schedule::at(long long step) const {
  double r = lr;
  if (kind == "step") {
    r = lr * std::pow(gamma, double(step / std::max<long long>(step_size, 1)));
  } else if (kind == "exponential") {
    const double e = staircase ? double(step / std::max<long long>(decay_steps, 1))
                               : double(step) / double(std::max<long long>(decay_steps, 1));
    r = lr * std::pow(gamma, e);
  } else if (kind == "cosine") {
    double t_cur = double(step), t_i = double(std::max<long long>(t0, 1));
    if (!restarts && t_cur >= t_i) return eta_min;
    if (restarts) {
      if (t_mult == 1.0) {
        t_cur = std::fmod(t_cur, t_i);
      } else {  // find the cycle: T_0 (t_mult^k - 1)/(t_mult - 1) <= step
        const double k = std::floor(std::log(t_cur / t_i * (t_mult - 1) + 1) / std::log(t_mult));
        t_cur -= t_i * (std::pow(t_mult, k) - 1) / (t_mult - 1);
        t_i *= std::pow(t_mult, k);
      }
    }
    r = eta_min + (lr - eta_min) * (1 + std::cos(M_PI * t_cur / t_i)) / 2;
  }
  if (warmup > 0 && step < warmup) r *= double(step + 1) / double(warmup);
  return r;
}

Schedule schedule_from_json(const nlohmann::json& j, double lr) {
  static const std::set<std::string> keys = {"kind", "gamma", "step_size", "decay_steps", "staircase",
                                             "t0", "t_mult", "eta_min", "restarts", "warmup"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!keys.count(it.key())) throw std::invalid_argument("schedule: unknown key '" + it.key() + "'");
  Schedule s;
  s.lr = lr;
  s.kind = j.value("kind", s.kind);
  if (s.kind != "constant" && s.kind != "step" && s.kind != "exponential" && s.kind != "cosine")
    throw std::invalid_argument("schedule: unknown kind '" + s.kind + "' (valid: constant, step, exponential, cosine)");
  if (s.kind == "exponential") s.gamma = 0.96;
  s.gamma = j.value("gamma", s.gamma);
  s.step_size = j.value("step_size", s.step_size);
  s.decay_steps = j.value("decay_steps", s.decay_steps);
  s.staircase = j.value("staircase", s.staircase);
  s.t0 = j.value("t0", s.t0);
  s.t_mult = j.value("t_mult", s.t_mult);
  s.eta_min = j.value("eta_min", s.eta_min);
  s.restarts = j.value("restarts", s.restarts);
  s.warmup = j.value("warmup", s.warmup);
  if (!(s.gamma > 0)) throw std::invalid_argument("schedule: gamma must be > 0");
  if (s.t_mult < 1) throw std::invalid_argument("schedule: t_mult must be >= 1");
  return s;
}

nlohmann::json to_json(const Schedule& s) {
  return {{"kind", s.kind}, {"gamma", s.gamma}, {"step_size", s.step_size}, {"decay_steps", s.decay_steps},
          {"staircase", s.staircase}, {"t0", s.t0}, {"t_mult", s.t_mult}, {"eta_min", s.eta_min},
          {"restarts", s.restarts}, {"warmup", s.warmup}};
}

}  // namespace stickbot::nn
