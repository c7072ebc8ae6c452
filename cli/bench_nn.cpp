// `stickbot bench nn`: the paper networks' training and inference throughput, measured the way
// ../shared/bench/peer_torch.py measures PyTorch (same shapes, batches, optimizer, loop).
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cli/bench_json.h"
#include "cli/commands.h"
#include "nn/builder.h"
#include "nn/gemm.h"
#include "nn/loss.h"
#include "nn/network.h"
#include "nn/rng.h"
#include "nn/trainer.h"

namespace stickbot::cli {

namespace {

struct BenchNnOptions {
  std::string model = "lift";
  int threads = 0;
  double seconds = 3;
  bool json = false;
  long long train_batch = 0, infer_batch = 0;
  std::string gemm;
};

nn::Mat<float> random_matrix(nn::Index r, nn::Index c, uint64_t seed) {
  nn::Rng rng(seed);
  nn::Mat<float> m(r, c);
  for (nn::Index i = 0; i < m.size(); ++i) m.data()[i] = float(rng.normal());
  return m;
}

void bench_lift(const BenchNnOptions& o) {
  nn::MartinezSpec spec;
  spec.max_norm = 0;  // the peer's network has no max-norm clip
  nn::Network<float> net(nn::martinez_architecture(spec), 0);
  const int threads = nn::threads();
  const nlohmann::json extra = {{"params", net.num_params()}, {"gemm", nn::gemm_backend_name()}};
  {  // training: Adam, MSE, the same batch every step (as the peer does)
    const nn::Index B = o.train_batch > 0 ? o.train_batch : 64;
    const nn::Mat<float> x = random_matrix(34, B, 1), y = random_matrix(51, B, 2);
    nn::TrainConfig cfg;
    cfg.optim.kind = "adam";
    cfg.optim.lr = 1e-3;
    nn::Trainer<float> tr(net, std::make_unique<nn::MSELoss<float>>(), cfg);
    const double steps_per_s = calls_per_second([&] { tr.step(x, y); }, o.seconds, 5);
    print_bench({"model", "lift", "train_samples_per_s", B, steps_per_s * double(B), threads, extra}, o.json);
  }
  {
    const nn::Index B = o.infer_batch > 0 ? o.infer_batch : 1024;
    const nn::Mat<float> x = random_matrix(34, B, 3);
    const double calls = calls_per_second([&] { net.forward(x, nn::Mode::Eval); }, o.seconds, 3);
    print_bench({"model", "lift", "infer_frames_per_s", B, calls * double(B), threads, extra}, o.json);
  }
}

}  // namespace

void add_bench_nn(CLI::App& bench) {
  auto o = std::make_shared<BenchNnOptions>();
  auto* cmd = bench.add_subcommand("nn", "Training and inference throughput of the paper networks");
  cmd->add_option("--model", o->model, "lift (Martinez et al. 2017 2D->3D network)")
      ->check(CLI::IsMember({"lift"}));
  cmd->add_option("--threads", o->threads, "threads (default: STICKBOT_THREADS or all cores)");
  cmd->add_option("--seconds", o->seconds, "seconds per measurement")->check(CLI::PositiveNumber);
  cmd->add_option("--train-batch", o->train_batch, "training batch (default: the peer's)");
  cmd->add_option("--infer-batch", o->infer_batch, "inference batch (default: the peer's)");
  cmd->add_option("--gemm", o->gemm, "eigen | blas (default: blas when built with OpenBLAS)")
      ->check(CLI::IsMember({"eigen", "blas"}));
  cmd->add_flag("--json", o->json, "JSON lines like ../shared/bench/peer_torch.py");
  cmd->callback([o] {
    nn::set_threads(o->threads);
    if (o->gemm == "eigen") nn::set_gemm_backend(nn::GemmBackend::Eigen);
    if (o->gemm == "blas") nn::set_gemm_backend(nn::GemmBackend::Blas);
    if (o->model == "lift") bench_lift(*o);
  });
}

}  // namespace stickbot::cli
