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
    const double calls = calls_per_second([&] { net.forward(x, nn::Mode::Infer); }, o.seconds, 3);
    print_bench({"model", "lift", "infer_frames_per_s", B, calls * double(B), threads, extra}, o.json);
  }
}

nlohmann::json stones_architecture() {
  return nlohmann::json::parse(R"({"type":"sequential","layers":[
    {"type":"rnn","name":"rnn1","in":72,"hidden":64,"nonlinearity":"softplus","bias":"single","return":"sequence"},
    {"type":"rnn","name":"rnn2","hidden":32,"nonlinearity":"softplus","bias":"single","return":"sequence"},
    {"type":"rnn","name":"rnn3","hidden":16,"nonlinearity":"softplus","bias":"single","return":"last"},
    {"type":"linear","name":"out","out":8}]})");
}

// The STONES paper network, as ../shared/bench/peer_torch.py builds it: 2-frame windows of 72
// inputs -> 8 angles (configs/stones.json feeds the same layers 52 limb-frame features more).
void bench_stones(const BenchNnOptions& o) {
  nn::Network<float> net(stones_architecture(), 0);
  const int threads = nn::threads();
  const nlohmann::json extra = {{"params", net.num_params()}, {"gemm", nn::gemm_backend_name()}, {"activation", "softplus"}};
  const nn::Index T = 2;
  {  // training: AdaMax, MSE, the same batch every step (as the peer does)
    const nn::Index B = o.train_batch > 0 ? o.train_batch : 256;
    const nn::Mat<float> x = random_matrix(72, B * T, 1), y = random_matrix(8, B, 2);
    nn::TrainConfig cfg;
    cfg.optim.kind = "adamax";
    cfg.optim.lr = 2e-3;
    nn::Trainer<float> tr(net, std::make_unique<nn::MSELoss<float>>(), cfg);
    const double steps_per_s = calls_per_second([&] { tr.step(x, y, T); }, o.seconds, 5);
    print_bench({"model", "stones", "train_samples_per_s", B, steps_per_s * double(B), threads, extra}, o.json);
  }
  {
    const nn::Index B = o.infer_batch > 0 ? o.infer_batch : 4096;
    const nn::Mat<float> x = random_matrix(72, B * T, 3);
    const double calls = calls_per_second([&] { net.forward(x, nn::Mode::Infer, T); }, o.seconds, 3);
    print_bench({"model", "stones", "infer_frames_per_s", B, calls * double(B), threads, extra}, o.json);
  }
  {  // one new frame into the carried recurrent state, one stream, one thread
    const int saved = nn::threads();
    nn::set_threads(1);
    const nn::Mat<float> x = random_matrix(72, 1, 4);
    net.root().reset_state();
    const double calls = calls_per_second([&] { net.root().step(x); }, o.seconds, 100);
    print_bench({"model", "stones", "single_frame_latency_us", 1, 1e6 / calls, 1, extra}, o.json);
    // The peer's single-frame number: a whole 2-frame window from zero state, batch 1.
    const nn::Mat<float> w = random_matrix(72, T, 5);
    const double wcalls = calls_per_second([&] { net.forward(w, nn::Mode::Infer, T); }, o.seconds, 100);
    print_bench({"model", "stones", "window_latency_us", 1, 1e6 / wcalls, 1, extra}, o.json);
    nn::set_threads(saved);
  }
}

}  // namespace

void add_bench_nn(CLI::App& bench) {
  auto o = std::make_shared<BenchNnOptions>();
  auto* cmd = bench.add_subcommand("nn", "Training and inference throughput of the paper networks");
  cmd->add_option("--model", o->model, "lift (Martinez et al. 2017 2D->3D network), stones (STONES RNN), all")
      ->check(CLI::IsMember({"lift", "stones", "all"}));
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
    if (o->model == "lift" || o->model == "all") bench_lift(*o);
    if (o->model == "stones" || o->model == "all") bench_stones(*o);
  });
}

}  // namespace stickbot::cli
