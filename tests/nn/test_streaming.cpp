// StreamingModel and WindowedModel: frame-by-frame outputs equal the batched forward (float,
// 1e-6) and steps do not allocate. And an LSTM learns a task that needs memory.
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "nn/network.h"
#include "nn/streaming.h"
#include "nn/trainer.h"
#include "tests/common/alloc_counter.h"
#include "tests/nn/gradcheck.h"

using namespace stickbot;
using nlohmann::json;
using nn::Index;

namespace {
json mixed_stack() {
  return json::parse(R"({"type":"sequential","layers":[
    {"type":"linear","in":10,"out":12},{"type":"tanh"},
    {"type":"lstm","hidden":16,"layers":2},
    {"type":"gru","hidden":8},
    {"type":"rnn","hidden":6,"nonlinearity":"softplus","return":"last"},
    {"type":"linear","out":3}]})");
}
}  // namespace

TEST(Streaming, EqualsBatchedForwardInFloat) {
  nn::Network<float> net(mixed_stack(), 5);
  const Index S = 3, T = 40;
  const nn::Mat<float> x = test::random_mat(10, S * T, 1).cast<float>();
  nn::StreamingModel<float> sm(net, S);
  nn::Mat<float> xt(10, S), last;
  for (Index t = 0; t < T; ++t) {
    for (Index s = 0; s < S; ++s) xt.col(s) = x.col(s * T + t);
    last = sm.step(xt);
  }
  const nn::Mat<float> y = net.forward(x, nn::Mode::Eval, T);  // many-to-one: the last step
  EXPECT_LE((last - y).cwiseAbs().maxCoeff(), 1e-6);
  sm.reset();
  for (Index s = 0; s < S; ++s) xt.col(s) = x.col(s * T);
  const nn::Mat<float> first = sm.step(xt);
  const nn::Mat<float> x1 = [&] { nn::Mat<float> m(10, S); for (Index s = 0; s < S; ++s) m.col(s) = x.col(s * T); return m; }();
  EXPECT_LE((first - net.forward(x1, nn::Mode::Eval, 1)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Streaming, WindowedEqualsWindowForward) {
  nn::Network<float> net(mixed_stack(), 6);
  const Index k = 2;
  nn::WindowedModel<float> wm(net, k);
  const nn::Mat<float> frames = test::random_mat(10, 5, 2).cast<float>();
  nn::Mat<float> out;
  for (Index t = 0; t < frames.cols(); ++t) {
    out = wm.step(frames.col(t));
    nn::Mat<float> window(10, k);
    for (Index j = 0; j < k; ++j) window.col(j) = frames.col(std::max<Index>(0, t - (k - 1) + j));
    EXPECT_LE((out - net.forward(window, nn::Mode::Eval, k)).cwiseAbs().maxCoeff(), 1e-6) << "t " << t;
  }
  EXPECT_THROW(wm.step(nn::Mat<float>::Zero(9, 1)), std::invalid_argument);
}

TEST(Streaming, StepsDoNotAllocate) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  nn::Network<float> a(mixed_stack(), 1), b(mixed_stack(), 1);
  nn::StreamingModel<float> sm(a, 1);
  nn::WindowedModel<float> wm(b, 2, 1);
  const nn::Mat<float> x = test::random_mat(10, 1, 3).cast<float>();
  test::AllocCounter c;
  for (int i = 0; i < 100; ++i) {
    sm.step(x);
    wm.step(x);
  }
  sm.reset();
  wm.reset();
  sm.step(x);
  wm.step(x);
  EXPECT_EQ(c.count(), 0u);
}

// Memory task: the target at step t is the input from k = 5 steps earlier (0 before). A
// feed-forward model cannot do better than the variance (~1); the LSTM must remember.
TEST(LstmLearns, DelayedRecallSlow) {
  const Index T = 20, k = 5, N = 2048, H = 32;
  nn::Rng rng(3);
  auto make = [&](Index n, nn::Mat<float>& x, nn::Mat<float>& y) {
    x.resize(1, n * T);
    y.setZero(1, n * T);
    for (Index i = 0; i < x.size(); ++i) x.data()[i] = float(rng.uniform(-1, 1) * std::sqrt(3.0));  // var 1
    for (Index s = 0; s < n; ++s)
      for (Index t = k; t < T; ++t) y(0, s * T + t) = x(0, s * T + t - k);
  };
  nn::Mat<float> x, y, xv, yv;
  make(N, x, y);
  make(256, xv, yv);
  const json arch = {{"type", "sequential"}, {"layers", json::array({
      {{"type", "lstm"}, {"in", 1}, {"hidden", H}}, {{"type", "linear"}, {"out", 1}}})}};
  nn::Network<float> net(arch, 2);
  nn::TrainConfig cfg;
  cfg.optim.kind = "adam";
  cfg.optim.lr = 1e-2;
  cfg.clip_grad_norm = 1.0;
  nn::Trainer<float> tr(net, std::make_unique<nn::MSELoss<float>>(), cfg);
  nn::FitConfig fc;
  fc.batch = 32;
  fc.epochs = 40;
  fc.max_seconds = 25;
  fc.shuffle_seed = 1;
  const auto t0 = std::chrono::steady_clock::now();
  double best = 1e9;
  nn::fit<float>(tr, x, y, &xv, &yv, fc, [&](const nn::EpochReport& r) {
    best = std::min(best, r.val_loss);
    std::printf("epoch %d step %lld train %.5f val %.5f\n", r.epoch, r.step, r.train_loss, r.val_loss);
    return r.val_loss > 0.002;  // stop once learned
  }, T);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("delayed recall: validation MSE %.5f after %.1f s (target variance 0.75)\n", best, secs);
  EXPECT_LT(best, 0.01);  // the target's variance is 15/20 = 0.75
  EXPECT_LT(secs, 30);
}
