// Finite-difference gradient checks (double precision) for every layer, loss and container,
// at batch sizes 1 and 7, in Train and Eval mode. Bound: relative error <= 1e-6.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "nn/builder.h"
#include "nn/loss.h"
#include "tests/nn/gradcheck.h"

using namespace stickbot;
using nn::Index;
using nn::Mode;
using nlohmann::json;
using test::grad_check;
using test::random_mat;

namespace {

constexpr double kTol = 1e-6;

void check(const json& arch, Index in, Index batch, Mode mode, const std::string& what) {
  nn::Network<double> net(arch, 3);
  // Non-trivial BatchNorm state for Eval mode.
  for (nn::Buffer<double>* b : net.buffer_list()) {
    if (b->name.find("running_var") != std::string::npos) b->v().setConstant(1.7);
    if (b->name.find("running_mean") != std::string::npos) b->v().setConstant(-0.2);
  }
  for (nn::Param<double>* p : net.param_list())  // gamma away from 1, beta away from 0
    if (!p->matrix) p->v() = random_mat(p->size(), 1, 11).col(0) * 0.3 + nn::Vec<double>::Constant(p->size(), 0.9);
  const auto r = grad_check(net, random_mat(in, batch, 5), mode);
  EXPECT_LE(r.worst, kTol) << what << " batch " << batch << (mode == Mode::Train ? " train" : " eval")
                           << ": worst tensor " << r.worst_tensor;
}

json seq(std::initializer_list<json> layers) {
  json a = json::array();
  for (const json& l : layers) a.push_back(l);
  return {{"type", "sequential"}, {"layers", a}};
}

}  // namespace

class LayerGrad : public ::testing::TestWithParam<Index> {};

TEST_P(LayerGrad, Linear) {
  check(seq({{{"type", "linear"}, {"in", 5}, {"out", 4}}}), 5, GetParam(), Mode::Train, "linear");
  check(seq({{{"type", "linear"}, {"in", 5}, {"out", 4}, {"bias", false}}}), 5, GetParam(), Mode::Train, "linear nobias");
  // In-graph max-norm: clipping active (||W|| ~ 1.15 > 0.5) and inactive.
  check(seq({{{"type", "linear"}, {"in", 5}, {"out", 4}, {"max_norm", 0.5}}}), 5, GetParam(), Mode::Train, "max_norm on");
  check(seq({{{"type", "linear"}, {"in", 5}, {"out", 4}, {"max_norm", 0.5}}}), 5, GetParam(), Mode::Eval, "max_norm eval");
  check(seq({{{"type", "linear"}, {"in", 5}, {"out", 4}, {"max_norm", 10.0}}}), 5, GetParam(), Mode::Train, "max_norm off");
}

TEST_P(LayerGrad, BatchNormEval) {
  check(seq({{{"type", "linear"}, {"in", 3}, {"out", 6}}, {{"type", "batchnorm1d"}}}), 3, GetParam(), Mode::Eval, "bn");
  check(seq({{{"type", "batchnorm1d"}, {"features", 4}, {"affine", false}}}), 4, GetParam(), Mode::Eval, "bn no affine");
}

TEST_P(LayerGrad, BatchNormTrain) {
  if (GetParam() < 2) GTEST_SKIP() << "BatchNorm training needs >= 2 samples (as in PyTorch)";
  check(seq({{{"type", "linear"}, {"in", 3}, {"out", 6}}, {{"type", "batchnorm1d"}, {"eps", 1e-3}}}), 3, GetParam(),
        Mode::Train, "bn");
  check(seq({{{"type", "batchnorm1d"}, {"features", 4}, {"affine", false}}}), 4, GetParam(), Mode::Train, "bn no affine");
}

TEST_P(LayerGrad, DropoutTrainAndEval) {
  const json a = seq({{{"type", "linear"}, {"in", 5}, {"out", 6}}, {{"type", "dropout"}, {"p", 0.4}}});
  check(a, 5, GetParam(), Mode::Train, "dropout");
  check(a, 5, GetParam(), Mode::Eval, "dropout");
}

TEST_P(LayerGrad, Activations) {
  for (const char* act : {"relu", "leaky_relu", "elu", "softplus", "tanh", "sigmoid", "identity"}) {
    json a = seq({{{"type", "linear"}, {"in", 4}, {"out", 6}}, {{"type", act}}});
    check(a, 4, GetParam(), Mode::Train, act);
  }
  check(seq({{{"type", "linear"}, {"in", 4}, {"out", 6}}, {{"type", "softplus"}, {"beta", 2.5}}}), 4, GetParam(),
        Mode::Train, "softplus beta");
  check(seq({{{"type", "linear"}, {"in", 4}, {"out", 6}}, {{"type", "leaky_relu"}, {"negative_slope", 0.2}}}), 4,
        GetParam(), Mode::Train, "leaky slope");
  check(seq({{{"type", "linear"}, {"in", 4}, {"out", 6}}, {{"type", "elu"}, {"alpha", 0.7}}}), 4, GetParam(),
        Mode::Train, "elu alpha");
}

TEST_P(LayerGrad, SequentialAndResidual) {
  const json body = seq({{{"type", "linear"}, {"out", 6}}, {{"type", "tanh"}}, {{"type", "linear"}, {"out", 6}}});
  const json a = seq({{{"type", "linear"}, {"in", 4}, {"out", 6}},
                      {{"type", "residual"}, {"body", body}},
                      {{"type", "residual"}, {"body", body}},
                      {{"type", "linear"}, {"out", 3}}});
  check(a, 4, GetParam(), Mode::Train, "residual stack");
}

TEST_P(LayerGrad, MartinezMini) {
  nn::MartinezSpec s;
  s.in = 6; s.out = 9; s.width = 10; s.blocks = 2; s.dropout = 0.3;
  s.batchnorm = GetParam() >= 2;  // BatchNorm trains on >= 2 samples
  check(nn::martinez_architecture(s), 6, GetParam(), Mode::Train, "martinez");
  s.batchnorm = true;
  check(nn::martinez_architecture(s), 6, GetParam(), Mode::Eval, "martinez");
}

INSTANTIATE_TEST_SUITE_P(Batch, LayerGrad, ::testing::Values(Index(1), Index(7)));

// Losses: d loss / d pred by central differences.
class LossGrad : public ::testing::TestWithParam<Index> {};

TEST_P(LossGrad, AllLosses) {
  const Index N = GetParam();
  const test::MatD pred = random_mat(9, N, 1), target = random_mat(9, N, 2);
  nn::Vec<double> ow = random_mat(9, 1, 3).col(0).cwiseAbs();
  const test::MatD sw = random_mat(1, N, 4).cwiseAbs(), ew = random_mat(9, N, 5).cwiseAbs();
  for (const char* name : {"mse", "weighted_mse", "l1", "angular_mse", "mpjpe"}) {
    for (int weighted : {0, 1, 2}) {
      auto loss = nn::make_loss<double>(name, ow);
      const test::MatD* w = weighted == 1 ? &sw : weighted == 2 ? &ew : nullptr;
      loss->forward(pred, target, w);
      const test::MatD g = loss->grad();
      test::MatD num(9, N), p = pred;
      const double h = 1e-6;
      for (Index i = 0; i < p.size(); ++i) {
        const double o = p.data()[i];
        p.data()[i] = o + h; const double lp = loss->forward(p, target, w);
        p.data()[i] = o - h; const double lm = loss->forward(p, target, w);
        p.data()[i] = o;
        num.data()[i] = (lp - lm) / (2 * h);
      }
      const double e = (g - num).norm() / std::max(g.norm(), 1e-12);
      EXPECT_LE(e, kTol) << name << " weights " << weighted << " batch " << N;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Batch, LossGrad, ::testing::Values(Index(1), Index(7)));

TEST(LossValues, MatchDefinitions) {
  test::MatD p(6, 2), t(6, 2);
  p << 1, 0, 2, 0, 3, 0, 0, 1, 0, 1, 0, 1;
  t.setZero();
  EXPECT_DOUBLE_EQ(nn::MSELoss<double>().forward(p, t), (1 + 4 + 9 + 1 + 1 + 1) / 12.0);
  EXPECT_DOUBLE_EQ(nn::L1Loss<double>().forward(p, t), (1 + 2 + 3 + 1 + 1 + 1) / 12.0);
  // Two joints per sample: sample 0 has joint distances sqrt(14) and 0, sample 1 has 0 and sqrt(3).
  EXPECT_NEAR(nn::MPJPELoss<double>().forward(p, t), (std::sqrt(14.0) + 0 + 0 + std::sqrt(3.0)) / 4.0, 1e-12);
  nn::Vec<double> w(6);
  w << 2, 0, 0, 0, 0, 0;
  EXPECT_DOUBLE_EQ(nn::WeightedMSELoss<double>(w).forward(p, t), 2.0 * 1 / 12.0);
  test::MatD sw(1, 2);
  sw << 1, 0;  // second sample masked out
  EXPECT_DOUBLE_EQ(nn::MSELoss<double>().forward(p, t, &sw), (1 + 4 + 9) / 6.0);
  test::MatD ew = test::MatD::Zero(6, 2);
  ew(2, 0) = 1;  // only element (2, 0) = 3 counts
  EXPECT_DOUBLE_EQ(nn::MSELoss<double>().forward(p, t, &ew), 9.0);
  // Angles: 179 deg vs -179 deg is 2 deg apart.
  test::MatD a(1, 1), b(1, 1);
  a << 179 * M_PI / 180;
  b << -179 * M_PI / 180;
  EXPECT_NEAR(nn::AngularMSELoss<double>().forward(a, b), std::pow(2 * M_PI / 180, 2), 1e-12);
  EXPECT_NEAR(nn::wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(nn::wrap_angle(-M_PI), M_PI, 1e-12);  // (-pi, pi]
  EXPECT_NEAR(nn::wrap_angle(-3.5 * M_PI), 0.5 * M_PI, 1e-12);
}

TEST(LossValues, ShapeMismatchIsAnError) {
  EXPECT_THROW(nn::MSELoss<double>().forward(test::MatD(3, 2), test::MatD(3, 3)), std::invalid_argument);
  EXPECT_THROW(nn::MPJPELoss<double>().forward(test::MatD(4, 2), test::MatD(4, 2)), std::invalid_argument);
  EXPECT_THROW(nn::make_loss<double>("hinge"), std::invalid_argument);
}
