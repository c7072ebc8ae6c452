// `stickbot demo`: the main job on embedded default data. For now (until the full pipeline of
// issue 8 lands) it trains the Martinez et al. 2017 lifting network on a generated 2D -> 3D task
// for a few seconds, prints the loss curve and the speed, and saves the model.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "nn/builder.h"
#include "nn/gemm.h"
#include "nn/loss.h"
#include "nn/model_io.h"
#include "nn/rng.h"
#include "nn/trainer.h"
#include "train/synthetic_lift.h"

namespace stickbot::cli {

namespace {

struct DemoOptions {
  std::string out = "demo";
  double seconds = 20;
  int threads = 0;
  uint64_t seed = 1;
  long long width = 1024;
};

// Mean per-joint position error in millimetres of a normalised prediction.
double mpjpe_mm(nn::Network<float>& net, const nn::Mat<float>& x, const nn::Mat<float>& y_true,
                const train::ZScore& yz) {
  nn::Mat<float> pred = net.forward(x, nn::Mode::Eval);
  yz.invert(pred);
  nn::MPJPELoss<float> l;
  return 1000.0 * double(l.forward(pred, y_true));
}

void run_demo(const DemoOptions& o) {
  using clock = std::chrono::steady_clock;
  nn::set_threads(o.threads);
  std::fprintf(stderr, "demo: generating the lifting task (h36m17 skeleton, random cameras)\n");
  train::LiftSamples tr = train::synthetic_lift(50000, o.seed), va = train::synthetic_lift(2000, o.seed + 1000);
  const nn::Mat<float> va_y_metres = va.y;
  const train::ZScore xz = train::ZScore::fit(tr.x), yz = train::ZScore::fit(tr.y);
  xz.apply(tr.x); yz.apply(tr.y); xz.apply(va.x); yz.apply(va.y);

  nn::MartinezSpec spec;
  spec.width = o.width;
  nn::Network<float> net(nn::martinez_architecture(spec), o.seed);
  nn::TrainConfig cfg;  // Martinez et al. 2017: Adam 1e-3, x0.96 per 100k steps (max-norm 1 is in the layers)
  cfg.optim.kind = "adam";
  cfg.optim.lr = 1e-3;
  cfg.schedule = nn::schedule_from_json({{"kind", "exponential"}, {"gamma", 0.96}, {"decay_steps", 100000}}, 1e-3);
  nn::Trainer<float> trainer(net, std::make_unique<nn::MSELoss<float>>(), cfg);

  std::printf("stickbot demo: Martinez et al. 2017 lifting network (%lld parameters), %d threads, gemm %s\n",
              (long long)net.num_params(), nn::threads(), nn::gemm_backend_name().c_str());
  std::printf("%8s %8s %12s %14s %16s\n", "seconds", "step", "train_loss", "val_mpjpe_mm", "samples_per_s");
  const nn::Index B = 64;
  nn::Mat<float> xb(tr.x.rows(), B), yb(tr.y.rows(), B);
  nn::Rng rng(o.seed);
  const auto t0 = clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - t0).count(); };
  const double report_every = std::max(1.0, o.seconds / 10);
  double train_time = 0, window_loss = 0, next_report = report_every;
  long long window_steps = 0, samples = 0;
  while (train_time < o.seconds) {
    const auto s0 = clock::now();
    for (nn::Index k = 0; k < B; ++k) {
      const nn::Index c = nn::Index(rng.below(uint64_t(tr.x.cols())));
      xb.col(k) = tr.x.col(c);
      yb.col(k) = tr.y.col(c);
    }
    window_loss += double(trainer.step(xb, yb));
    ++window_steps;
    samples += B;
    train_time += std::chrono::duration<double>(clock::now() - s0).count();
    if (train_time >= next_report || train_time >= o.seconds) {
      const double val = mpjpe_mm(net, va.x, va_y_metres, yz);
      std::printf("%8.1f %8lld %12.4f %14.1f %16.0f\n", elapsed(), (long long)trainer.steps_done(),
                  window_loss / double(window_steps), val, double(samples) / train_time);
      std::fflush(stdout);
      window_loss = 0;
      window_steps = 0;
      next_report += report_every;
    }
  }
  std::filesystem::create_directories(o.out);
  const std::string path = (std::filesystem::path(o.out) / "lift.h5").string();
  nn::ArrayMap arrays = {{"input_mean", xz.mean.cast<double>()}, {"input_std", xz.std.cast<double>()},
                         {"output_mean", yz.mean.cast<double>()}, {"output_std", yz.std.cast<double>()}};
  nn::save_model(path, net, {{"task", "lift"}, {"keypoints", "h36m17"}, {"window", 1}, {"data", "synthetic_lift"}},
                 arrays);
  std::printf("trained %lld steps (%.0f samples/s); validation MPJPE %.1f mm; model: %s\n",
              (long long)trainer.steps_done(), double(samples) / train_time, mpjpe_mm(net, va.x, va_y_metres, yz),
              path.c_str());
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  auto* cmd = app.add_subcommand("demo", "The main job on embedded default data (now: train the lifting network)");
  cmd->add_option("--out", o->out, "output folder");
  cmd->add_option("--seconds", o->seconds, "training time")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", o->threads, "threads (default: STICKBOT_THREADS or all cores)");
  cmd->add_option("--seed", o->seed, "seed for data and weights");
  cmd->add_option("--width", o->width, "hidden width (the paper: 1024)")->check(CLI::Range(8, 4096));
  cmd->callback([o] { run_demo(*o); });
}

}  // namespace stickbot::cli
