// nn/schedule.h — learning-rate schedules: lr(step), step counted from 0.
//
//   constant      lr
//   step          lr * gamma^floor(step / step_size)
//   exponential   lr * gamma^(step / decay_steps)       (Martinez: gamma 0.96, 100000 steps;
//                 staircase = true uses floor(step / decay_steps) instead)
//   cosine        SGDR (Loshchilov & Hutter): eta_min + (lr - eta_min)(1 + cos(pi t_cur/T_i))/2,
//                 restarting with period T_0, then T_0 * t_mult, ... (restarts = false: one cycle
//                 of T_0 steps, then eta_min)
// Optional linear warm-up over the first `warmup` steps multiplies any schedule.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace stickbot::nn {

struct Schedule {
  std::string kind = "constant";  // constant | step | exponential | cosine
  double lr = 1e-3;
  double gamma = 0.1;
  long long step_size = 1000;     // step
  long long decay_steps = 100000; // exponential
  bool staircase = false;
  long long t0 = 1000;            // cosine
  double t_mult = 1.0;
  double eta_min = 0.0;
  bool restarts = true;
  long long warmup = 0;

  double at(long long step) const;
};

// {"kind":"exponential","gamma":0.96,"decay_steps":100000,...}; lr comes from the optimizer.
// Unknown keys or kinds are errors (std::invalid_argument).
Schedule schedule_from_json(const nlohmann::json& j, double lr);
nlohmann::json to_json(const Schedule& s);

}  // namespace stickbot::nn
