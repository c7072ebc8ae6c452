// Mode::Infer (nn/tensor.h): the fused Linear + BatchNorm1d + activation path of Sequential gives
// Eval's outputs, for every activation and with or without bias / BatchNorm / max-norm, on a
// trained network (non-trivial running statistics), at batch sizes 1, 7 and 300 and on 1 and 2
// threads; and backward after an Infer forward is refused instead of using stale state.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "nn/builder.h"
#include "nn/gemm.h"
#include "nn/loss.h"
#include "nn/network.h"
#include "nn/trainer.h"
#include "tests/nn/gradcheck.h"

using namespace stickbot;
using nlohmann::json;

namespace {

template <class T>
void train_a_little(nn::Network<T>& net, nn::Index in, nn::Index out) {
  nn::TrainConfig cfg;
  nn::Trainer<T> tr(net, std::make_unique<nn::MSELoss<T>>(), cfg);
  const nn::Mat<T> x = test::random_mat(in, 32, 11).cast<T>(), y = test::random_mat(out, 32, 12).cast<T>();
  for (int i = 0; i < 5; ++i) tr.step(x, y);  // moves the BatchNorm running statistics off 0 / 1
}

template <class T>
double max_rel_diff(const nn::Mat<T>& a, const nn::Mat<T>& b) {
  return double((a - b).cwiseAbs().maxCoeff() / std::max(T(1e-30), b.cwiseAbs().maxCoeff()));
}

template <class T>
void check_equal(const json& arch, nn::Index in, nn::Index out, double tol, const std::string& what) {
  nn::Network<T> net(arch, 3);
  train_a_little(net, in, out);
  for (const nn::Index batch : {1, 7, 300}) {
    const nn::Mat<T> x = test::random_mat(in, batch, 5).cast<T>();
    const nn::Mat<T> eval = net.forward(x, nn::Mode::Eval);
    const nn::Mat<T> infer = net.forward(x, nn::Mode::Infer);
    EXPECT_LE(max_rel_diff(infer, eval), tol) << what << ", batch " << batch;
  }
}

json mlp(const std::string& act, bool bn, bool bias, double max_norm) {
  json layers = json::array();
  layers.push_back({{"type", "linear"}, {"in", 9}, {"out", 20}, {"bias", bias}, {"max_norm", max_norm}});
  if (bn) layers.push_back({{"type", "batchnorm1d"}});
  layers.push_back({{"type", act}});
  layers.push_back({{"type", "dropout"}, {"p", 0.3}});
  layers.push_back({{"type", "linear"}, {"in", 20}, {"out", 20}});
  if (bn) layers.push_back({{"type", "batchnorm1d"}});  // BatchNorm without an activation after it
  layers.push_back({{"type", "linear"}, {"in", 20}, {"out", 4}});
  return {{"type", "sequential"}, {"layers", layers}};
}

}  // namespace

TEST(InferMode, FusedLayersEqualEvalForEveryActivation) {
  for (const char* act : {"relu", "leaky_relu", "elu", "softplus", "tanh", "sigmoid", "identity"})
    for (const bool bn : {false, true})
      for (const bool bias : {false, true}) {
        const std::string what = std::string(act) + (bn ? " bn" : "") + (bias ? " bias" : "");
        check_equal<double>(mlp(act, bn, bias, 0.0), 9, 4, 1e-12, what + " double");
        check_equal<float>(mlp(act, bn, bias, 0.7), 9, 4, 2e-6, what + " float max_norm");
      }
}

TEST(InferMode, MartinezNetworkOnOneAndTwoThreads) {
  const int saved = nn::threads();
  const json arch = nn::martinez_architecture({34, 51, 256, 2, 0.5, true});
  for (const int t : {1, 2}) {
    nn::set_threads(t);
    check_equal<float>(arch, 34, 51, 2e-6, "martinez float, threads " + std::to_string(t));
    check_equal<double>(arch, 34, 51, 1e-12, "martinez double, threads " + std::to_string(t));
  }
  nn::set_threads(saved);
}

TEST(InferMode, BackwardAfterInferIsRefused) {
  nn::Network<double> net(mlp("relu", true, true, 0.0), 1);
  const nn::Mat<double> x = test::random_mat(9, 7, 1);
  const nn::Mat<double> gy = test::random_mat(4, 7, 2);
  net.forward(x, nn::Mode::Infer);
  EXPECT_THROW(net.backward(gy), std::logic_error);
  net.forward(x, nn::Mode::Eval);  // Eval still supports gradients
  EXPECT_NO_THROW(net.backward(gy));
}

// The fused recurrent Infer path (Elman layers 16, 32 or 64 wide, float: nn/small_gemm.h) gives
// Eval's outputs for stacked layers, every bias option and activation, 1-3 steps, batches with
// column tails and on 1 and 2 threads; other widths keep the GEMM path and give them too.
TEST(InferMode, FusedRecurrentLayersEqualEval) {
  const int saved = nn::threads();
  auto stack = [](nn::Index h1, nn::Index h2, const char* bias, const char* act) {
    json layers = json::array();
    layers.push_back({{"type", "rnn"}, {"in", 11}, {"hidden", h1}, {"nonlinearity", act}, {"bias", bias}, {"return", "sequence"}});
    layers.push_back({{"type", "rnn"}, {"hidden", h2}, {"nonlinearity", act}, {"bias", bias}, {"return", "last"}});
    layers.push_back({{"type", "linear"}, {"out", 5}});
    return json{{"type", "sequential"}, {"layers", layers}};
  };
  for (const int t : {1, 2}) {
    nn::set_threads(t);
    for (const char* bias : {"single", "double", "none"})
      for (const char* act : {"softplus", "tanh", "relu"})
        for (const nn::Index steps : {1, 2, 3})
          for (const auto& [h1, h2] : {std::pair<nn::Index, nn::Index>{64, 32}, {16, 48}, {20, 16}}) {
            nn::Network<float> net(stack(h1, h2, bias, act), 4);
            for (const nn::Index batch : {1, 7, 300}) {
              const nn::Mat<float> x = test::random_mat(11, batch * steps, 6).cast<float>();
              const nn::Mat<float> eval = net.forward(x, nn::Mode::Eval, steps);
              const nn::Mat<float> infer = net.forward(x, nn::Mode::Infer, steps);
              EXPECT_LE(max_rel_diff(infer, eval), 2e-6) << bias << " " << act << " steps " << steps << " widths " << h1
                                                         << "," << h2 << " batch " << batch << " threads " << t;
            }
          }
  }
  nn::set_threads(saved);
}
