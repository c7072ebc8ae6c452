#include "nn/builder.h"

#include <set>
#include <stdexcept>

#include "nn/activation.h"
#include "nn/batchnorm.h"
#include "nn/dropout.h"
#include "nn/init.h"
#include "nn/linear.h"
#include "nn/recurrent.h"
#include "nn/sequential.h"

namespace stickbot::nn {

using nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument("architecture " + path + ": " + what);
}

void check_keys(const json& j, const std::string& path, std::set<std::string> allowed) {
  allowed.insert({"type", "name"});
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!allowed.count(it.key())) fail(path, "unknown key '" + it.key() + "' for type '" + j.value("type", "") + "'");
}

Index size_key(const json& j, const char* key, Index fallback, const std::string& path) {
  if (j.contains(key)) {
    if (!j.at(key).is_number_integer() || j.at(key).get<Index>() <= 0) fail(path, std::string("'") + key + "' must be a positive integer");
    const Index v = j.at(key).get<Index>();
    if (fallback > 0 && v != fallback)
      fail(path, std::string("'") + key + "' is " + std::to_string(v) + " but the previous layer gives " + std::to_string(fallback));
    return v;
  }
  if (fallback <= 0) fail(path, std::string("needs '") + key + "' (the input size)");
  return fallback;
}

template <class T>
ModulePtr<T> build(const json& j, Index in, const std::string& path) {
  if (!j.is_object() || !j.contains("type") || !j.at("type").is_string()) fail(path, "expected an object with a \"type\"");
  const std::string type = j.at("type");
  if (type == "sequential") {
    check_keys(j, path, {"layers"});
    if (!j.contains("layers") || !j.at("layers").is_array() || j.at("layers").empty()) fail(path, "'layers' must be a non-empty array");
    auto seq = std::make_unique<Sequential<T>>();
    Index width = in;
    const json& layers = j.at("layers");
    for (size_t i = 0; i < layers.size(); ++i) {
      const std::string p = path + ".layers[" + std::to_string(i) + "]";
      ModulePtr<T> m = build<T>(layers[i], width, p);
      width = m->out_features();
      seq->add(std::move(m), layers[i].value("name", std::string()));
    }
    return seq;
  }
  if (type == "residual") {
    check_keys(j, path, {"body"});
    if (!j.contains("body")) fail(path, "needs 'body'");
    ModulePtr<T> body = build<T>(j.at("body"), in, path + ".body");
    if (body->in_features() != body->out_features()) fail(path, "body must keep its width");
    return std::make_unique<Residual<T>>(std::move(body));
  }
  if (type == "linear") {
    check_keys(j, path, {"in", "out", "bias", "init", "bias_init", "max_norm"});
    const Index n_in = size_key(j, "in", in, path);
    if (!j.contains("out")) fail(path, "needs 'out'");
    const Index out = size_key(j, "out", -1, path);
    const double max_norm = j.value("max_norm", 0.0);
    if (max_norm < 0) fail(path, "'max_norm' must be >= 0 (0 = off)");
    return std::make_unique<Linear<T>>(n_in, out, j.value("bias", true), parse_init(j.value("init", "torch")),
                                       parse_init(j.value("bias_init", "torch")), max_norm);
  }
  if (type == "rnn" || type == "lstm" || type == "gru") {
    check_keys(j, path, {"in", "hidden", "layers", "nonlinearity", "bias", "return", "dropout", "truncate"});
    RecurrentSpec r;
    r.kind = parse_rnn_kind(type);
    r.in = size_key(j, "in", in, path);
    if (!j.contains("hidden")) fail(path, "needs 'hidden'");
    r.hidden = size_key(j, "hidden", -1, path);
    r.layers = j.contains("layers") ? size_key(j, "layers", -1, path) : 1;
    if (j.contains("nonlinearity")) {
      if (r.kind != RnnKind::RNN) fail(path, "'nonlinearity' is for type 'rnn' only");
      r.act = parse_act(j.at("nonlinearity").get<std::string>());
    }
    const std::string bias = j.value("bias", "double");
    if (bias == "double") r.bias = RnnBias::Double;
    else if (bias == "single") r.bias = RnnBias::Single;
    else if (bias == "none") r.bias = RnnBias::None;
    else fail(path, "'bias' must be double (PyTorch: b_ih and b_hh), single (Keras) or none");
    const std::string ret = j.value("return", "sequence");
    if (ret != "sequence" && ret != "last") fail(path, "'return' must be 'sequence' or 'last'");
    r.output = ret == "last" ? RnnOutput::Last : RnnOutput::Sequence;
    r.dropout = j.value("dropout", 0.0);
    r.truncate = j.value("truncate", Index(0));
    try {
      return std::make_unique<Recurrent<T>>(r);
    } catch (const std::invalid_argument& e) {
      fail(path, e.what());
    }
  }
  if (type == "batchnorm1d") {
    check_keys(j, path, {"features", "eps", "momentum", "affine"});
    return std::make_unique<BatchNorm1d<T>>(size_key(j, "features", in, path), j.value("eps", 1e-5),
                                            j.value("momentum", 0.1), j.value("affine", true));
  }
  if (type == "dropout") {
    check_keys(j, path, {"features", "p"});
    return std::make_unique<Dropout<T>>(size_key(j, "features", in, path), j.value("p", 0.5));
  }
  Act a;
  try { a = parse_act(type); } catch (const std::invalid_argument&) {
    fail(path, "unknown type '" + type + "' (valid: sequential, residual, linear, batchnorm1d, dropout, rnn, lstm, "
               "gru, relu, leaky_relu, elu, softplus, tanh, sigmoid, identity)");
  }
  check_keys(j, path, {"features", "negative_slope", "alpha", "beta"});
  double param = act_default_param(a);
  if (a == Act::LeakyReLU) param = j.value("negative_slope", param);
  if (a == Act::ELU) param = j.value("alpha", param);
  if (a == Act::Softplus) param = j.value("beta", param);
  return std::make_unique<Activation<T>>(a, size_key(j, "features", in, path), param);
}

}  // namespace

template <class T>
ModulePtr<T> build_module(const json& architecture, Index in_features) {
  try {
    return build<T>(architecture, in_features, "$");
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("architecture: ") + e.what());
  }
}

json martinez_architecture(const MartinezSpec& s) {
  auto stage = [&](const std::string& suffix, Index in) {
    json layers = json::array();
    layers.push_back({{"type", "linear"}, {"in", in}, {"out", s.width}, {"init", "kaiming_normal"},
                      {"max_norm", s.max_norm}, {"name", "linear" + suffix}});
    if (s.batchnorm) layers.push_back({{"type", "batchnorm1d"}, {"name", "bn" + suffix}});
    layers.push_back({{"type", "relu"}, {"name", "relu" + suffix}});
    if (s.dropout > 0) layers.push_back({{"type", "dropout"}, {"p", s.dropout}, {"name", "dropout" + suffix}});
    return layers;
  };
  json blocks = json::array();
  for (Index b = 0; b < s.blocks; ++b) {
    json body = stage("1", s.width);
    for (auto& l : stage("2", s.width)) body.push_back(l);
    blocks.push_back({{"type", "residual"}, {"body", {{"type", "sequential"}, {"layers", body}}}});
  }
  json layers = json::array();
  layers.push_back({{"type", "sequential"}, {"name", "input"}, {"layers", stage("", s.in)}});
  if (s.blocks > 0) layers.push_back({{"type", "sequential"}, {"name", "blocks"}, {"layers", blocks}});
  layers.push_back({{"type", "linear"}, {"name", "output"}, {"out", s.out}, {"init", "kaiming_normal"},
                    {"max_norm", s.max_norm}});
  return {{"type", "sequential"}, {"layers", layers}};
}

template ModulePtr<float> build_module<float>(const json&, Index);
template ModulePtr<double> build_module<double>(const json&, Index);

}  // namespace stickbot::nn
