// Recurrent layers: finite-difference gradient checks (double, >= 3 steps, many-to-one and
// many-to-many, stacked, dropout between layers), truncated BPTT, streaming equals batched,
// PyTorch 1.13 references (tests/fixtures/torch_rnn.h5), and the STONES parameter count.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "nn/builder.h"
#include "nn/model_io.h"
#include "nn/recurrent.h"
#include "tests/common/alloc_counter.h"
#include "tests/common/paths.h"
#include "tests/nn/gradcheck.h"
#include "tests/nn/h5read.h"

using namespace stickbot;
using nlohmann::json;
using nn::Index;
using test::random_mat;

namespace {

json rnn(const std::string& kind, Index in, Index hidden, const std::string& ret, json extra = json::object()) {
  json j = {{"type", kind}, {"in", in}, {"hidden", hidden}, {"return", ret}};
  j.update(extra);
  return j;
}
json seq(std::vector<json> layers) { return {{"type", "sequential"}, {"layers", layers}}; }

struct Case { std::string name; json arch; };

std::vector<Case> cases() {
  std::vector<Case> c;
  for (const char* kind : {"rnn", "lstm", "gru"}) {
    for (const char* ret : {"sequence", "last"}) {
      c.push_back({std::string(kind) + "_" + ret, seq({rnn(kind, 3, 4, ret)})});
      c.push_back({std::string(kind) + "_" + ret + "_2layers_dropout",
                   seq({rnn(kind, 3, 4, ret, {{"layers", 2}, {"dropout", 0.3}})})});
    }
    c.push_back({std::string(kind) + "_single_bias", seq({rnn(kind, 3, 4, "last", {{"bias", "single"}})})});
    c.push_back({std::string(kind) + "_no_bias", seq({rnn(kind, 3, 4, "sequence", {{"bias", "none"}})})});
  }
  c.push_back({"rnn_relu", seq({rnn("rnn", 3, 5, "sequence", {{"nonlinearity", "relu"}})})});
  // STONES-shaped stack: softplus RNNs, then a dense layer on the last step.
  c.push_back({"stones_mini", seq({rnn("rnn", 6, 5, "sequence", {{"nonlinearity", "softplus"}, {"bias", "single"}}),
                                   rnn("rnn", 5, 4, "sequence", {{"nonlinearity", "softplus"}, {"bias", "single"}}),
                                   rnn("rnn", 4, 3, "last", {{"nonlinearity", "softplus"}, {"bias", "single"}}),
                                   {{"type", "linear"}, {"out", 2}}})});
  c.push_back({"mixed", seq({rnn("lstm", 3, 4, "sequence"), {{"type", "linear"}, {"out", 5}}, {{"type", "tanh"}},
                             rnn("gru", 5, 3, "sequence"), rnn("rnn", 3, 4, "last")})});
  return c;
}

}  // namespace

class RecurrentGrad : public ::testing::TestWithParam<std::tuple<Index, Index>> {};

TEST_P(RecurrentGrad, AllCells) {
  const auto [batch, steps] = GetParam();
  for (const Case& c : cases()) {
    nn::Network<double> net(c.arch, 11);
    const test::MatD x = random_mat(net.in_features(), batch * steps, 5);
    for (const nn::Mode mode : {nn::Mode::Train, nn::Mode::Eval}) {
      const auto r = test::grad_check(net, x, mode, steps);
      EXPECT_LE(r.worst, 1e-6) << c.name << " batch " << batch << " steps " << steps
                               << (mode == nn::Mode::Train ? " train" : " eval") << ": worst " << r.worst_tensor;
    }
  }
}

TEST_P(RecurrentGrad, Truncated) {
  const auto [batch, steps] = GetParam();
  for (const char* kind : {"rnn", "lstm", "gru"}) {
    nn::Network<double> net(seq({rnn(kind, 3, 4, "sequence", {{"truncate", 2}, {"layers", 2}})}), 3);
    const test::MatD x = random_mat(3, batch * steps, 5);
    // truncate >= T must be exactly full BPTT.
    nn::Network<double> full(seq({rnn(kind, 3, 4, "sequence", {{"layers", 2}})}), 3);
    nn::Network<double> trunc_long(seq({rnn(kind, 3, 4, "sequence", {{"layers", 2}, {"truncate", steps}})}), 3);
    const test::MatD R = random_mat(4, batch * steps, 8);
    full.forward(x, nn::Mode::Train, steps);
    full.backward(R);
    trunc_long.forward(x, nn::Mode::Train, steps);
    trunc_long.backward(R);
    const Eigen::Map<nn::Vec<double>> gf(full.grads(), full.flat_size()), gt(trunc_long.grads(), trunc_long.flat_size());
    EXPECT_EQ(gf, gt) << kind << ": truncate = T must be full BPTT, bit for bit";
    // A real truncation changes the gradient when the window is longer than the cut.
    net.forward(x, nn::Mode::Train, steps);
    net.backward(R);
    const Eigen::Map<nn::Vec<double>> g2(net.grads(), net.flat_size());
    if (steps > 2) {
      EXPECT_GT((g2 - gf).norm(), 1e-8) << kind;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BatchSteps, RecurrentGrad,
                         ::testing::Values(std::make_tuple(Index(1), Index(3)), std::make_tuple(Index(7), Index(4)),
                                           std::make_tuple(Index(2), Index(1))));

// Truncated BPTT against finite differences of the truncated objective: with truncate = k, the
// gradient is the sum over chunks [ck, ck+k) of the gradient of that chunk's loss with the state
// entering the chunk held constant. Numerically: stream the steps before the chunk with the
// unperturbed weights (the streaming state carries them), then perturb a weight and stream the
// chunk, summing R . y over its steps.
TEST(RecurrentTruncation, MatchesChunkedFiniteDifferences) {
  const Index T = 6, k = 2, B = 2, H = 3;
  for (const char* kind : {"rnn", "lstm", "gru"}) {
    nn::Network<double> net(seq({rnn(kind, 2, H, "sequence", {{"truncate", k}, {"layers", 2}})}), 9);
    const test::MatD x = random_mat(2, B * T, 1), R = random_mat(H, B * T, 2);
    net.forward(x, nn::Mode::Train, T);
    net.backward(R);
    const nn::Vec<double> analytic = Eigen::Map<nn::Vec<double>>(net.grads(), net.flat_size());
    auto chunk_loss = [&](Index c, nn::Param<double>* p, Index i, double delta) {
      net.root().reset_state();
      test::MatD xt(2, B);
      double L = 0;
      for (Index t = 0; t < (c + 1) * k; ++t) {
        if (t == c * k) p->value[i] += delta;
        for (Index b = 0; b < B; ++b) xt.col(b) = x.col(b * T + t);
        const test::MatD yt = net.root().step(xt);
        if (t >= c * k)
          for (Index b = 0; b < B; ++b) L += R.col(b * T + t).dot(yt.col(b));
      }
      p->value[i] -= delta;
      return L;
    };
    double worst = 0;
    for (nn::Param<double>* p : net.param_list()) {
      nn::Vec<double> a(p->size()), num(p->size());
      for (Index i = 0; i < p->size(); ++i) {
        double d = 0;
        for (Index c = 0; c < T / k; ++c) d += (chunk_loss(c, p, i, 1e-6) - chunk_loss(c, p, i, -1e-6)) / 2e-6;
        num(i) = d;
        a(i) = analytic(p->offset + i);
      }
      worst = std::max(worst, test::rel_err(a, num));
    }
    EXPECT_LE(worst, 1e-6) << kind;
  }
}

TEST(Recurrent, StreamingEqualsBatched) {
  const Index B = 3, T = 6;
  for (const Case& c : cases()) {
    nn::Network<double> net(c.arch, 2);
    const test::MatD x = random_mat(net.in_features(), B * T, 3);
    const test::MatD y = net.forward(x, nn::Mode::Eval, T);
    const bool last = y.cols() == B;
    net.root().reset_state();
    test::MatD xt(net.in_features(), B);
    for (Index t = 0; t < T; ++t) {
      for (Index b = 0; b < B; ++b) xt.col(b) = x.col(b * T + t);
      const test::MatD yt = net.root().step(xt);
      if (last && t + 1 < T) continue;
      for (Index b = 0; b < B; ++b) {
        const nn::Vec<double> want = last ? nn::Vec<double>(y.col(b)) : nn::Vec<double>(y.col(b * T + t));
        EXPECT_LE((yt.col(b) - want).cwiseAbs().maxCoeff(), 1e-12) << c.name << " t " << t << " b " << b;
      }
    }
  }
}

TEST(Recurrent, StreamingStepDoesNotAllocate) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  nn::Network<float> net(seq({rnn("lstm", 72, 64, "sequence"), rnn("gru", 64, 32, "sequence"),
                              rnn("rnn", 32, 16, "last", {{"nonlinearity", "softplus"}}), {{"type", "linear"}, {"out", 8}}}));
  const nn::Mat<float> x = random_mat(72, 1, 1).cast<float>();
  net.root().step(x);  // sizes the buffers
  test::AllocCounter c;
  for (int i = 0; i < 50; ++i) net.root().step(x);
  net.root().reset_state();
  net.root().step(x);
  EXPECT_EQ(c.count(), 0u);
}

TEST(Recurrent, StonesParameterCount) {
  std::ifstream f(test::fixture("../../configs/stones.json"));
  ASSERT_TRUE(f.good()) << "configs/stones.json";
  json arch = json::parse(f).at("network");
  for (json& layer : arch["layers"])  // the training config leaves the sizes to the task
    if (layer.value("out", json()) == "auto") layer["out"] = 8;
  EXPECT_FALSE(arch["layers"][0].contains("in"));
  arch["layers"][0]["in"] = 72;  // the paper's input: 24 joints x 3
  nn::Network<float> net(arch, 0);
  std::printf("STONES network: %lld parameters\n", (long long)net.num_params());
  EXPECT_EQ(net.num_params(), 12792);  // as the paper states (Keras: one bias per layer)
  EXPECT_EQ(net.in_features(), 72);
  EXPECT_EQ(net.out_features(), 8);
  arch["layers"][0]["in"] = 72 + 52;  // configs/stones.json adds the limb-frame features
  EXPECT_EQ(nn::Network<float>(arch, 0).num_params(), 12792 + 52 * 64);
}

TEST(Recurrent, ConfigErrors) {
  auto err = [](const json& a) {
    try { nn::Network<float> n(a); } catch (const std::exception& e) { return std::string(e.what()); }
    return std::string();
  };
  EXPECT_NE(err(seq({rnn("lstm", 3, 4, "sequence", {{"nonlinearity", "relu"}})})).find("for type 'rnn' only"), std::string::npos);
  EXPECT_NE(err(seq({rnn("rnn", 3, 4, "first")})).find("'return'"), std::string::npos);
  EXPECT_NE(err(seq({rnn("rnn", 3, 4, "last", {{"nonlinearity", "sigmoid"}})})).find("tanh, relu or softplus"), std::string::npos);
  EXPECT_NE(err(seq({rnn("gru", 3, 4, "last", {{"bias", "triple"}})})).find("'bias'"), std::string::npos);
  nn::Network<float> net(seq({rnn("rnn", 3, 4, "last")}));
  EXPECT_THROW(net.forward(nn::Mat<float>::Zero(3, 10), nn::Mode::Eval, 3), std::invalid_argument);  // 10 % 3
}

// PyTorch references.
namespace {
const std::string kRnnFixture = test::fixture("torch_rnn.h5");

template <class T>
void check_torch_case(const std::string& name, double tol) {
  const json arch = json::parse(test::h5_attr(kRnnFixture, "/" + name, "arch"));
  nn::Network<T> net(arch, 0);
  nn::load_state_dict(net, kRnnFixture, "/" + name + "/state_dict");
  net.set_needs_input_grad(true);
  // (B, T, F) row-major == F x (B*T) column-major with column b*T + t.
  H5::H5File f(kRnnFixture, H5F_ACC_RDONLY);
  hsize_t dims[3];
  f.openDataSet("/" + name + "/x").getSpace().getSimpleExtentDims(dims);
  const Index B = Index(dims[0]), steps = Index(dims[1]), F = Index(dims[2]);
  nn::Mat<double> x(F, B * steps);
  f.openDataSet("/" + name + "/x").read(x.data(), H5::PredType::NATIVE_DOUBLE);
  H5::DataSet yds = f.openDataSet("/" + name + "/y");
  const int yrank = yds.getSpace().getSimpleExtentNdims();
  hsize_t ydims[3];
  yds.getSpace().getSimpleExtentDims(ydims);
  const Index rows = Index(ydims[yrank - 1]), cols = yrank == 3 ? Index(ydims[0] * ydims[1]) : Index(ydims[0]);
  nn::Mat<double> y_ref(rows, cols), R(rows, cols), gx_ref(F, B * steps);
  yds.read(y_ref.data(), H5::PredType::NATIVE_DOUBLE);
  f.openDataSet("/" + name + "/R").read(R.data(), H5::PredType::NATIVE_DOUBLE);
  f.openDataSet("/" + name + "/grad_x").read(gx_ref.data(), H5::PredType::NATIVE_DOUBLE);
  const nn::Mat<T> xt = x.cast<T>();
  const nn::Mat<double> y = net.forward(xt, nn::Mode::Train, steps).template cast<double>();
  ASSERT_EQ(y.rows(), rows);
  ASSERT_EQ(y.cols(), cols);
  EXPECT_LE((y - y_ref).cwiseAbs().maxCoeff(), tol) << name << " output";
  const nn::Mat<double> gx = net.backward(R.cast<T>()).template cast<double>();
  EXPECT_LE((gx - gx_ref).cwiseAbs().maxCoeff(), tol) << name << " input gradient";
  for (const nn::Param<T>* p : net.param_list()) {
    const nn::Mat<double> want = test::h5_read(kRnnFixture, "/" + name + "/grad/" + p->name, true);
    nn::Mat<double> have = p->dW().template cast<double>();
    if (!p->matrix) have = have.reshaped(want.rows(), want.cols());
    EXPECT_LE((have - want).cwiseAbs().maxCoeff(), tol * std::max(1.0, want.cwiseAbs().maxCoeff()))
        << name << " gradient of " << p->name;
  }
}
}  // namespace

TEST(RecurrentTorch, MatchesPyTorch) {
  for (const char* c : {"rnn_tanh", "rnn_relu", "lstm", "gru", "stack"}) {
    check_torch_case<double>(c, 1e-10);
    check_torch_case<float>(c, 1e-5);
  }
}
