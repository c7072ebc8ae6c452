// Reproduces PyTorch 1.13's outputs and gradients (tests/fixtures/torch_ff.h5, made by
// scripts/make_torch_fixtures.py) without PyTorch: network forward/backward in Train and Eval
// mode, BatchNorm running statistics, activations, MSE/L1 losses and every optimizer.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "nn/activation.h"
#include "nn/builder.h"
#include "nn/loss.h"
#include "nn/model_io.h"
#include "nn/optim.h"
#include "tests/common/paths.h"
#include "tests/nn/h5read.h"

using namespace stickbot;
using nn::Index;
using test::h5_read;

namespace {

const std::string kFixture = test::fixture("torch_ff.h5");

nn::MartinezSpec fixture_spec() {
  nn::MartinezSpec s;
  s.in = 6; s.out = 5; s.width = 8; s.blocks = 1; s.dropout = 0; s.max_norm = 0;
  return s;
}

double max_rel(const nn::Mat<double>& a, const nn::Mat<double>& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

template <class T>
void check_network(double tol) {
  for (const std::string mode : {"train", "eval"}) {
    nn::Network<T> net(nn::martinez_architecture(fixture_spec()), 0);
    nn::load_state_dict(net, kFixture, "/net/state_dict");
    net.set_needs_input_grad(true);
    const nn::Mat<T> x = h5_read(kFixture, "/net/x").cast<T>();
    const nn::Mat<T> R = h5_read(kFixture, "/net/R").cast<T>();
    const nn::Mode m = mode == "train" ? nn::Mode::Train : nn::Mode::Eval;
    const nn::Mat<double> y = net.forward(x, m).template cast<double>();
    EXPECT_LE(max_rel(y, h5_read(kFixture, "/net/" + mode + "/y")), tol) << mode << " output";
    const nn::Mat<double> gx = net.backward(R).template cast<double>();
    EXPECT_LE(max_rel(gx, h5_read(kFixture, "/net/" + mode + "/grad_x")), tol) << mode << " input gradient";
    for (const nn::Param<T>* p : net.param_list()) {
      const nn::Mat<double> want = h5_read(kFixture, "/net/" + mode + "/grad/" + p->name, true);
      nn::Mat<double> have = p->dW().template cast<double>();
      if (!p->matrix) have = have.reshaped(want.rows(), want.cols());
      EXPECT_LE(max_rel(have, want), tol) << mode << " gradient of " << p->name;
    }
    for (const nn::Buffer<T>* b : net.buffer_list()) {
      const nn::Mat<double> want = h5_read(kFixture, "/net/" + mode + "/buffers/" + b->name, true);
      const nn::Mat<double> have = b->v().template cast<double>().reshaped(want.rows(), want.cols());
      EXPECT_LE(max_rel(have, want), tol) << mode << " buffer " << b->name;
    }
  }
}

}  // namespace

TEST(TorchCrossCheck, NetworkDouble) { check_network<double>(1e-10); }
TEST(TorchCrossCheck, NetworkFloat) { check_network<float>(1e-5); }

TEST(TorchCrossCheck, Activations) {
  const nn::Mat<double> g = h5_read(kFixture, "/act/g");
  const std::pair<const char*, std::pair<nn::Act, double>> cases[] = {
      {"relu", {nn::Act::ReLU, 0}},         {"leaky_relu", {nn::Act::LeakyReLU, 0.01}},
      {"elu", {nn::Act::ELU, 1.0}},         {"softplus", {nn::Act::Softplus, 1.0}},
      {"softplus_beta2", {nn::Act::Softplus, 2.0}}, {"tanh", {nn::Act::Tanh, 0}},
      {"sigmoid", {nn::Act::Sigmoid, 0}}};
  for (const auto& [name, spec] : cases) {
    const nn::Mat<double> x = h5_read(kFixture, std::string("/act/") + name + "/x");
    nn::Mat<double> y, dx;
    nn::act_forward(spec.first, spec.second, x, y);
    nn::act_backward(spec.first, spec.second, x, y, g, dx);
    EXPECT_LE(max_rel(y, h5_read(kFixture, std::string("/act/") + name + "/y")), 1e-12) << name;
    EXPECT_LE(max_rel(dx, h5_read(kFixture, std::string("/act/") + name + "/grad_x")), 1e-12) << name;
    nn::Mat<float> yf, dxf;
    const nn::Mat<float> xf = x.cast<float>(), gf = g.cast<float>();
    nn::act_forward(spec.first, float(spec.second), xf, yf);
    nn::act_backward(spec.first, float(spec.second), xf, yf, gf, dxf);
    EXPECT_LE(max_rel(yf.cast<double>(), h5_read(kFixture, std::string("/act/") + name + "/y")), 1e-5) << name;
    EXPECT_LE(max_rel(dxf.cast<double>(), h5_read(kFixture, std::string("/act/") + name + "/grad_x")), 1e-5) << name;
  }
}

// The float Softplus kernel (the STONES hot loop has its own log1p) against long double, over the
// whole range: deep negative inputs (softplus ~ e^x, where log(1 + e^x) would lose every digit),
// the threshold, and both betas. Relative error, so tiny outputs count as much as large ones.
TEST(TorchCrossCheck, SoftplusFloatIsAccurateEverywhere) {
  for (const double beta : {1.0, 2.0}) {
    const Index n = 16001;  // odd width: packet and scalar tail paths both run
    nn::Mat<float> x(1, n), y;
    for (Index i = 0; i < n; ++i) x(0, i) = float(-40.0 + 80.0 * double(i) / double(n - 1));
    nn::act_forward(nn::Act::Softplus, float(beta), x, y);
    double worst = 0;
    for (Index i = 0; i < n; ++i) {
      const long double bx = (long double)beta * x(0, i);
      const long double ref = bx > 20 ? (long double)x(0, i) : std::log1p(std::exp(bx)) / (long double)beta;
      worst = std::max(worst, double(std::abs((long double)y(0, i) - ref) / ref));
    }
    EXPECT_LE(worst, 1e-6) << "beta " << beta;
  }
}

TEST(TorchCrossCheck, Losses) {
  for (const char* name : {"mse", "l1"}) {
    const std::string base = std::string("/loss/") + name;
    const nn::Mat<double> p = h5_read(kFixture, base + "/pred"), t = h5_read(kFixture, base + "/target");
    auto loss = nn::make_loss<double>(name);
    const double v = loss->forward(p, t);
    EXPECT_NEAR(v, h5_read(kFixture, base + "/loss")(0, 0), 1e-12) << name;
    EXPECT_LE(max_rel(loss->grad(), h5_read(kFixture, base + "/grad")), 1e-12) << name;
  }
}

TEST(TorchCrossCheck, Optimizers) {
  for (const char* name : {"sgd", "sgd_momentum", "sgd_nesterov_l2", "adam", "adam_amsgrad_l2", "adamw", "adamax",
                           "adamax_l2"}) {
    const std::string base = std::string("/optim/") + name;
    const nn::OptimConfig cfg = nn::optim_config_from_json(nlohmann::json::parse(test::h5_attr(kFixture, base, "config")));
    const nn::Vec<double> p0 = h5_read(kFixture, base + "/p0", true).col(0);
    const nn::Mat<double> grads = h5_read(kFixture, base + "/grads");        // n x steps
    const nn::Mat<double> expected = h5_read(kFixture, base + "/expected");  // n x steps
    nn::Optimizer<double> opt(cfg, {}, p0.size());
    nn::Vec<double> p = p0;
    for (Index t = 0; t < grads.cols(); ++t) {
      const nn::Vec<double> g = grads.col(t);
      opt.step(p.data(), g.data(), cfg.lr);
      EXPECT_LE((p - expected.col(t)).cwiseAbs().maxCoeff(), 1e-12) << name << " step " << t + 1;
    }
  }
}
