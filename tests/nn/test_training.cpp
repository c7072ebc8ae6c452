// Semantics of training pieces: BatchNorm running statistics, dropout masks, initialisers,
// schedules, clipping and max-norm, early stopping, determinism across runs and thread counts,
// and no heap allocation in forward/backward/step after the first batch.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "nn/batchnorm.h"
#include "nn/builder.h"
#include "nn/dropout.h"
#include "nn/early_stopping.h"
#include "nn/gemm.h"
#include "nn/init.h"
#include "nn/network.h"
#include "nn/parallel.h"
#include "nn/regularize.h"
#include "nn/schedule.h"
#include "nn/trainer.h"
#include "nn/weight_average.h"
#include "tests/common/alloc_counter.h"
#include "tests/nn/gradcheck.h"

using namespace stickbot;
using nlohmann::json;
using nn::Index;

namespace {
json seq1(json layer) { return {{"type", "sequential"}, {"layers", json::array({layer})}}; }
}  // namespace

TEST(BatchNorm, RunningStatisticsFollowPyTorchMomentum) {
  nn::Network<double> net(seq1({{"type", "batchnorm1d"}, {"features", 3}, {"momentum", 0.1}}));
  const test::MatD x = test::random_mat(3, 10, 4, 2.0);
  net.forward(x, nn::Mode::Train);
  const nn::Vec<double> mean = x.rowwise().mean();
  const nn::Vec<double> var_unbiased = (x.colwise() - mean).array().square().rowwise().sum() / 9.0;
  const nn::Vec<double> rm = net.find_buffer("0.running_mean")->v(), rv = net.find_buffer("0.running_var")->v();
  EXPECT_LE((rm - 0.1 * mean).norm(), 1e-12);
  EXPECT_LE((rv - (0.9 * nn::Vec<double>::Ones(3) + 0.1 * var_unbiased)).norm(), 1e-12);
  EXPECT_EQ(net.find_buffer("0.num_batches_tracked")->value[0], 1.0);
  // Train output is normalised with the biased batch variance.
  const test::MatD y = net.forward(x, nn::Mode::Train);
  EXPECT_LE(y.rowwise().mean().norm(), 1e-12);
  EXPECT_NEAR((y.array().square().rowwise().sum() / 10.0).mean(), 1.0, 1e-4);  // eps = 1e-5
  // Eval uses the running statistics.
  const test::MatD ye = net.forward(x, nn::Mode::Eval);
  const nn::Vec<double> rm2 = net.find_buffer("0.running_mean")->v(), rv2 = net.find_buffer("0.running_var")->v();
  const test::MatD want = ((x.colwise() - rm2).array().colwise() / (rv2.array() + 1e-5).sqrt()).matrix();
  EXPECT_LE((ye - want).norm(), 1e-12);
  EXPECT_THROW(net.forward(test::random_mat(3, 1, 1), nn::Mode::Train), std::invalid_argument);
}

TEST(Dropout, InvertedScalingAndEvalIdentity) {
  nn::Network<float> net(seq1({{"type", "dropout"}, {"features", 64}, {"p", 0.3}}), 11);
  const nn::Mat<float> x = nn::Mat<float>::Ones(64, 1000);
  const nn::Mat<float> y = net.forward(x, nn::Mode::Train);
  const double kept = (y.array() > 0).cast<double>().mean();
  EXPECT_NEAR(kept, 0.7, 0.01);
  EXPECT_NEAR(y.maxCoeff(), 1.0 / 0.7, 1e-6);
  EXPECT_NEAR(y.mean(), 1.0, 0.02);  // expectation preserved
  const nn::Mat<float>& ye = net.forward(x, nn::Mode::Eval);
  EXPECT_EQ(&ye, &x);  // no copy in Eval
  // Different passes draw different masks; replaying a pass replays its mask.
  net.set_random_step(0);
  const nn::Mat<float> a = net.forward(x, nn::Mode::Train);
  const nn::Mat<float> b = net.forward(x, nn::Mode::Train);
  net.set_random_step(0);
  const nn::Mat<float> c = net.forward(x, nn::Mode::Train);
  EXPECT_NE(a, b);
  EXPECT_EQ(a, c);
}

TEST(Dropout, MaskIndependentOfThreadCount) {
  const int saved = nn::threads();
  nn::Network<float> net(seq1({{"type", "dropout"}, {"features", 512}, {"p", 0.5}}), 3);
  const nn::Mat<float> x = nn::Mat<float>::Ones(512, 513);
  nn::set_threads(1);
  net.set_random_step(5);
  const nn::Mat<float> one = net.forward(x, nn::Mode::Train);
  nn::set_threads(2);
  net.set_random_step(5);
  const nn::Mat<float> two = net.forward(x, nn::Mode::Train);
  nn::set_threads(saved);
  EXPECT_EQ(one, two);
}

TEST(Init, KaimingAndXavierStatistics) {
  nn::Param<double> p;
  p.rows = 400; p.cols = 300; p.fan_in = 300; p.fan_out = 400;
  nn::FlatBuffer<double> store(p.size());  // parameters live in 64-byte aligned flat buffers
  p.value = store.data();
  auto stdev = [&] { return std::sqrt(p.v().array().square().mean() - std::pow(p.v().mean(), 2)); };
  nn::Rng rng(1);
  p.init = nn::Init::KaimingNormal; nn::initialize(p, rng);
  EXPECT_NEAR(stdev(), std::sqrt(2.0 / 300), 0.002);
  p.init = nn::Init::XavierUniform; nn::initialize(p, rng);
  EXPECT_NEAR(p.v().maxCoeff(), std::sqrt(6.0 / 700), 1e-3);
  EXPECT_NEAR(stdev(), std::sqrt(2.0 / 700), 0.001);
  p.init = nn::Init::TorchDefault; nn::initialize(p, rng);
  EXPECT_LE(p.v().cwiseAbs().maxCoeff(), 1 / std::sqrt(300.0));
  EXPECT_NEAR(stdev(), 1 / std::sqrt(300.0) / std::sqrt(3.0), 0.001);
  EXPECT_THROW(nn::parse_init("he"), std::invalid_argument);
}

TEST(Schedule, Values) {
  nn::Schedule s = nn::schedule_from_json({{"kind", "exponential"}, {"decay_steps", 100000}}, 1e-3);
  EXPECT_DOUBLE_EQ(s.at(0), 1e-3);
  EXPECT_NEAR(s.at(100000), 0.96e-3, 1e-15);
  EXPECT_NEAR(s.at(50000), 1e-3 * std::sqrt(0.96), 1e-15);
  s.staircase = true;
  EXPECT_DOUBLE_EQ(s.at(99999), 1e-3);
  nn::Schedule st = nn::schedule_from_json({{"kind", "step"}, {"step_size", 10}, {"gamma", 0.5}}, 1.0);
  EXPECT_DOUBLE_EQ(st.at(9), 1.0);
  EXPECT_DOUBLE_EQ(st.at(25), 0.25);
  nn::Schedule c = nn::schedule_from_json({{"kind", "cosine"}, {"t0", 10}, {"t_mult", 2.0}, {"eta_min", 0.0}}, 1.0);
  EXPECT_DOUBLE_EQ(c.at(0), 1.0);
  EXPECT_NEAR(c.at(5), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(c.at(10), 1.0);      // restart, next period 20
  EXPECT_NEAR(c.at(20), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(c.at(30), 1.0);
  nn::Schedule w = nn::schedule_from_json({{"warmup", 4}}, 1.0);
  EXPECT_DOUBLE_EQ(w.at(0), 0.25);
  EXPECT_DOUBLE_EQ(w.at(4), 1.0);
  EXPECT_THROW(nn::schedule_from_json({{"kind", "linear"}}, 1.0), std::invalid_argument);
  EXPECT_THROW(nn::schedule_from_json({{"gama", 0.5}}, 1.0), std::invalid_argument);
}

TEST(Regularize, ClipGradNormAndMaxNorm) {
  std::vector<double> g = {3, 4, 0, 0};
  EXPECT_DOUBLE_EQ(nn::clip_grad_norm(g.data(), 4, 1.0), 5.0);
  EXPECT_NEAR(std::hypot(g[0], g[1]), 1.0, 1e-6);
  EXPECT_NEAR(g[0] / g[1], 0.75, 1e-12);
  nn::Network<double> net(nn::martinez_architecture({6, 9, 16, 1, 0.0, true}), 2);
  for (nn::Param<double>* p : net.param_list()) p->v() *= 10.0;
  const nn::Vec<double> bias_before = net.find_param("input.linear.bias")->v();
  nn::apply_max_norm(net.param_list(), 1.0);
  for (const nn::Param<double>* p : net.param_list())
    if (p->matrix) {
      EXPECT_NEAR(p->W().norm(), 1.0, 1e-12) << p->name;
    }
  EXPECT_EQ(net.find_param("input.linear.bias")->v(), bias_before);  // vectors untouched
  nn::apply_max_norm(net.param_list(), 0.1, true);
  const auto W = net.find_param("output.weight")->W();
  for (Index r = 0; r < W.rows(); ++r) EXPECT_LE(W.row(r).norm(), 0.1 + 1e-12);
}

TEST(EarlyStopping, PatienceAndNaN) {
  nn::EarlyStopping es(2);
  EXPECT_TRUE(es.update(1.0));
  EXPECT_TRUE(es.update(0.5));
  EXPECT_FALSE(es.update(std::nan("")));
  EXPECT_FALSE(es.should_stop());
  EXPECT_FALSE(es.update(0.6));
  EXPECT_TRUE(es.should_stop());
  EXPECT_DOUBLE_EQ(es.best(), 0.5);
  nn::EarlyStopping mx(1, 0.0, nn::EarlyStopping::Goal::Max);
  EXPECT_TRUE(mx.update(0.2));
  EXPECT_TRUE(mx.update(0.3));
  EXPECT_FALSE(mx.update(0.1));
  EXPECT_TRUE(mx.should_stop());
}

namespace {
// A few training steps of a small Martinez net; returns the final parameters.
nn::Vec<float> train_run(int threads, uint64_t seed, const std::string& optim = "adam", int steps = 5,
                         nn::Vec<float>* first_grads = nullptr) {
  const int saved = nn::threads();
  nn::set_threads(threads);
  nn::MartinezSpec s;
  s.in = 34; s.out = 51; s.width = 256; s.blocks = 2; s.dropout = 0.5;
  nn::Network<float> net(nn::martinez_architecture(s), seed);
  nn::TrainConfig cfg;
  cfg.optim.kind = optim;
  cfg.optim.momentum = optim == "sgd" ? 0.9 : 0.0;
  cfg.optim.lr = optim == "sgd" ? 0.01 : 1e-3;
  cfg.max_norm = 1.0;
  cfg.clip_grad_norm = 5.0;
  nn::Trainer<float> tr(net, std::make_unique<nn::MSELoss<float>>(), cfg);
  const nn::Mat<float> x = test::random_mat(34, 256, 1).cast<float>(), y = test::random_mat(51, 256, 2).cast<float>();
  for (int i = 0; i < steps; ++i) {
    tr.step(x, y);
    if (i == 0 && first_grads) *first_grads = Eigen::Map<nn::Vec<float>>(net.grads(), net.flat_size());
  }
  nn::set_threads(saved);
  return Eigen::Map<nn::Vec<float>>(net.params(), net.flat_size());
}
}  // namespace

TEST(Determinism, SameSeedSameThreadsIsBitIdentical) {
  EXPECT_EQ(train_run(2, 7), train_run(2, 7));
  EXPECT_EQ(train_run(1, 7), train_run(1, 7));
  EXPECT_NE(train_run(2, 7), train_run(2, 8));
}

// The thread count set is the one every later parallel region uses, also after GEMMs have run
// (OpenBLAS's openblas_set_num_threads is omp_set_num_threads underneath; calling it at the
// wrong moment once left every layer-GEMM network on one thread).
TEST(Threads, StayWhatWasSetAfterGemms) {
  const int saved = nn::threads();
  nn::set_threads(2);
  const nn::Mat<float> a = nn::Mat<float>::Random(256, 256), b = nn::Mat<float>::Random(256, 256);
  nn::Mat<float> c(256, 256);
  for (int i = 0; i < 2; ++i) nn::gemm_nn<float>(c, a, b);
  EXPECT_EQ(omp_get_max_threads(), 2);
  EXPECT_EQ(nn::threads(), 2);
  int seen[2] = {0, 0};
  nn::parallel_columns(4096, 64, [&](nn::Index, nn::Index) { seen[omp_get_thread_num() & 1] = 1; });
  EXPECT_EQ(seen[0] + seen[1], 2) << "parallel_columns ran on one thread after set_threads(2)";
  nn::set_threads(saved);
}

// 1 and 2 threads: the same gradients and, with SGD, the same trajectory to 1e-5 (sums are
// grouped per thread, so the last bits differ). Adam is left out on purpose: a Linear followed by
// BatchNorm has an analytically zero bias gradient, and Adam turns its +-1e-9 rounding noise into
// full +-lr steps whose sign depends on the grouping (PyTorch behaves the same).
TEST(Determinism, OneAndTwoThreadsAgree) {
  nn::Vec<float> g1, g2;
  const nn::Vec<float> a = train_run(1, 7, "sgd", 5, &g1), b = train_run(2, 7, "sgd", 5, &g2);
  EXPECT_LE((g1 - g2).cwiseAbs().maxCoeff() / g1.cwiseAbs().maxCoeff(), 1e-5) << "first-step gradients";
  EXPECT_LE((a - b).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff(), 1e-5) << "parameters after 5 SGD steps";
}

TEST(NoAllocation, ForwardBackwardStepAfterFirstBatch) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  // The product path is the OpenBLAS backend. Eigen's own GEMM (the fallback when stickbot is
  // built without OpenBLAS) allocates its packing buffers in every large product.
  if (nn::gemm_backend_name() == "eigen") GTEST_SKIP() << "built without OpenBLAS";
  for (const nn::GemmBackend backend : {nn::GemmBackend::Blas}) {
    const nn::GemmBackend saved = nn::gemm_backend();
    nn::set_gemm_backend(backend);
    nn::Network<float> net(nn::martinez_architecture({34, 51, 256, 2, 0.5, true}), 1);
    nn::TrainConfig cfg;
    cfg.max_norm = 1.0;
    cfg.clip_grad_norm = 10.0;
    nn::Trainer<float> tr(net, std::make_unique<nn::MPJPELoss<float>>(), cfg);
    const nn::Mat<float> x = test::random_mat(34, 64, 1).cast<float>(), y = test::random_mat(51, 64, 2).cast<float>();
    const nn::Mat<float> xe = test::random_mat(34, 300, 3).cast<float>();
    tr.step(x, y);  // sizes the workspaces for this batch size
    size_t n = 0;
    {
      test::AllocCounter c;
      for (int i = 0; i < 3; ++i) tr.step(x, y);
      n = c.count();
    }
    EXPECT_EQ(n, 0u) << "heap allocations in 3 training steps, gemm " << nn::gemm_backend_name();
    net.forward(xe, nn::Mode::Eval);  // a new batch size: workspaces are resized once
    {
      test::AllocCounter c;
      for (int i = 0; i < 3; ++i) net.forward(xe, nn::Mode::Eval);
      n = c.count();
    }
    EXPECT_EQ(n, 0u) << "heap allocations in 3 inference passes, gemm " << nn::gemm_backend_name();
    net.forward(xe, nn::Mode::Infer);  // the fused path sizes its own buffers once
    {
      test::AllocCounter c;
      for (int i = 0; i < 3; ++i) net.forward(xe, nn::Mode::Infer);
      n = c.count();
    }
    EXPECT_EQ(n, 0u) << "heap allocations in 3 fused (Infer) passes, gemm " << nn::gemm_backend_name();
    nn::set_gemm_backend(saved);
  }
}

// The weight average by hand: d_t = min(decay, (1 + t) / (10 + t)), avg = d avg + (1 - d) w;
// swap exchanges it with the live weights; a Trainer with ema_decay updates it every step
// without allocating.
TEST(WeightAverage, FollowsTheFormulaAndSwaps) {
  nn::Network<double> net(seq1({{"type", "linear"}, {"in", 2}, {"out", 1}}), 3);
  const Index n = net.flat_size();
  std::vector<double> w0(net.params(), net.params() + n), want = w0;
  nn::WeightAverage<double> avg(net, 0.5);
  for (int t = 1; t <= 4; ++t) {
    for (Index i = 0; i < n; ++i) net.params()[i] = w0[size_t(i)] + t;  // the "optimizer" moves the weights
    avg.update(net);
    const double d = std::min(0.5, (1.0 + t) / (10.0 + t));  // 0.18, 0.25, 0.31, 0.36: the warm-up still rules
    for (Index i = 0; i < n; ++i) want[size_t(i)] = d * want[size_t(i)] + (1 - d) * (w0[size_t(i)] + t);
  }
  EXPECT_EQ(avg.updates(), 4);
  for (Index i = 0; i < n; ++i) EXPECT_NEAR(avg.values()(i), want[size_t(i)], 1e-12) << i;
  avg.swap(net);
  for (Index i = 0; i < n; ++i) {
    EXPECT_NEAR(net.params()[i], want[size_t(i)], 1e-12);
    EXPECT_EQ(avg.values()(i), w0[size_t(i)] + 4);
  }
  avg.swap(net);
  for (Index i = 0; i < n; ++i) EXPECT_EQ(net.params()[i], w0[size_t(i)] + 4);
  EXPECT_THROW(avg.restore(nn::Vec<double>::Zero(n + 1), 1), std::invalid_argument);
  EXPECT_THROW(nn::WeightAverage<double>(net, 1.0), std::invalid_argument);

  nn::Network<float> big(nn::martinez_architecture({34, 51, 64, 1, 0.5, true}), 1);
  nn::TrainConfig cfg;
  cfg.ema_decay = 0.99;
  nn::Trainer<float> tr(big, std::make_unique<nn::MSELoss<float>>(), cfg);
  ASSERT_NE(tr.average(), nullptr);
  const nn::Mat<float> x = test::random_mat(34, 64, 1).cast<float>(), y = test::random_mat(51, 64, 2).cast<float>();
  tr.step(x, y);
  size_t allocs = 0;
  {
    test::AllocCounter c;
    for (int i = 0; i < 3; ++i) tr.step(x, y);
    allocs = c.count();
  }
  if (test::AllocCounter::available()) {
    EXPECT_EQ(allocs, 0u);
  }
  EXPECT_EQ(tr.average()->updates(), 4);
  const Eigen::Map<const nn::Vec<float>> live(big.params(), big.flat_size());
  EXPECT_GT((tr.average()->values() - live).cwiseAbs().maxCoeff(), 0.f) << "the average lags the live weights";
}

// Data-parallel execution (per-thread replicas) gives what the single layer tree gives: Eval
// outputs over many chunks, and Train outputs, gradients and dropout masks over slices.
TEST(DataParallel, MatchesLayerGemm) {
  const int saved = nn::threads();
  nn::set_threads(2);
  const json mlp = {{"type", "sequential"}, {"layers", json::array({
      {{"type", "linear"}, {"in", 12}, {"out", 40}}, {{"type", "relu"}}, {{"type", "dropout"}, {"p", 0.3}},
      {{"type", "linear"}, {"out", 5}}})}};
  const json rec = {{"type", "sequential"}, {"layers", json::array({
      {{"type", "lstm"}, {"in", 12}, {"hidden", 16}, {"layers", 2}, {"dropout", 0.2}},
      {{"type", "rnn"}, {"hidden", 8}, {"nonlinearity", "softplus"}, {"return", "last"}},
      {{"type", "linear"}, {"out", 5}}})}};
  for (const auto& [arch, steps] : {std::make_pair(mlp, Index(1)), std::make_pair(rec, Index(3))}) {
    nn::Network<double> a(arch, 4), b(arch, 4);
    a.set_parallel(nn::Parallel::DataParallel);
    b.set_parallel(nn::Parallel::LayerGemm);
    a.set_chunk_samples(50);
    a.set_needs_input_grad(true);
    b.set_needs_input_grad(true);
    const test::MatD xe = test::random_mat(12, 333 * steps, 1);  // 7 uneven chunks
    EXPECT_LE((a.forward(xe, nn::Mode::Eval, steps) - b.forward(xe, nn::Mode::Eval, steps)).cwiseAbs().maxCoeff(), 1e-12);
    const test::MatD x = test::random_mat(12, 37 * steps, 2);
    const test::MatD ya = a.forward(x, nn::Mode::Train, steps), yb = b.forward(x, nn::Mode::Train, steps);
    EXPECT_LE((ya - yb).cwiseAbs().maxCoeff(), 1e-12) << "train outputs (dropout masks) differ";
    const test::MatD R = test::random_mat(5, 37, 3);
    const test::MatD dxa = a.backward(R), dxb = b.backward(R);
    EXPECT_LE((dxa - dxb).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::Map<nn::Vec<double>> ga(a.grads(), a.flat_size()), gb(b.grads(), b.flat_size());
    EXPECT_LE((ga - gb).cwiseAbs().maxCoeff(), 1e-12);
  }
  // BatchNorm couples the batch: data-parallel training is refused, Eval is fine.
  nn::Network<float> bn(nn::martinez_architecture({6, 9, 16, 1, 0.0, true}), 1);
  bn.set_parallel(nn::Parallel::DataParallel);
  const nn::Mat<float> x = test::random_mat(6, 64, 1).cast<float>();
  nn::Network<float> ref(nn::martinez_architecture({6, 9, 16, 1, 0.0, true}), 1);
  ref.set_parallel(nn::Parallel::LayerGemm);
  EXPECT_LE((bn.forward(x, nn::Mode::Train) - ref.forward(x, nn::Mode::Train)).cwiseAbs().maxCoeff(), 1e-6);
  nn::set_threads(saved);
}
