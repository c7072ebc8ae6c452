#include "nn/network.h"

#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "nn/builder.h"
#include "nn/gemm.h"
#include "nn/init.h"
#include "nn/parallel.h"

namespace stickbot::nn {

template <class T>
FlatBuffer<T>::FlatBuffer(Index n) : n_(n) {
  const size_t bytes = ((size_t(std::max<Index>(n, 1)) * sizeof(T) + 63) / 64) * 64;
  T* p = static_cast<T*>(std::aligned_alloc(64, bytes));
  if (!p) throw std::bad_alloc();
  std::memset(p, 0, bytes);
  ptr_.reset(p);
}

template <class T>
void FlatBuffer<T>::Free::operator()(T* p) const { std::free(p); }

template <class T>
uint64_t Collector<T>::stream_seed(const std::string& full_name) const {
  return splitmix64(seed_ ^ hash_string(full_name));
}

// A per-thread copy of the layer tree: its own workspaces and gradient buffer, the network's
// parameters and buffers.
template <class T>
struct Network<T>::Replica {
  ModulePtr<T> root;
  FlatBuffer<T> grads;
  Mat<T> x, gy;  // this replica's slice of the input / output gradient
  Index b0 = 0, b1 = 0;  // samples [b0, b1) of the current Train batch
};

template <class T>
Network<T>::Network(ModulePtr<T> root, uint64_t seed) : root_(std::move(root)), seed_(seed) {
  bind();
  reset(seed);
}

template <class T>
Network<T>::~Network() = default;

template <class T>
void Network<T>::make_replicas(int n) {
  const nlohmann::json arch = root_->config();
  replicas_.clear();
  for (int r = 0; r < n; ++r) {
    auto rep = std::make_unique<Replica>();
    rep->root = build_module<T>(arch);
    // The network's own seed: with set_column_offset, a replica's slice draws the same dropout
    // masks as the whole batch would.
    Collector<T> c(seed_, &random_step_, &param_version_);
    rep->root->collect(c, "");
    if (c.params().size() != param_list_.size() || c.buffers().size() != buffer_list_.size())
      throw std::logic_error("network: replica layout differs from the network");
    rep->grads = FlatBuffer<T>(flat_size());
    for (size_t i = 0; i < c.params().size(); ++i) {
      c.params()[i]->value = param_list_[i]->value;
      c.params()[i]->grad = rep->grads.data() + param_list_[i]->offset;
      c.params()[i]->offset = param_list_[i]->offset;
    }
    for (size_t i = 0; i < c.buffers().size(); ++i) c.buffers()[i]->value = buffer_list_[i]->value;
    rep->root->set_needs_input_grad(needs_input_grad_);
    replicas_.push_back(std::move(rep));
  }
}

template <class T>
bool Network<T>::data_parallel(Mode mode, Index batch, int threads) const {
  if (threads < 2 || omp_in_parallel()) return false;
  if (parallel_ == Parallel::LayerGemm) return false;
  if (mode == Mode::Train && root_->couples_batch()) return false;
  if (parallel_ == Parallel::Auto && num_params_ >= (Index(1) << 20)) return false;
  return mode != Mode::Train ? batch >= 2 * chunk_ * threads : batch >= 2 * threads;
}

template <class T>
const Mat<T>& Network<T>::forward_replicas(const Mat<T>& x, Mode mode, Index steps) {
  const int nt = threads();
  if (int(replicas_.size()) != nt) make_replicas(nt);
  const Index B = x.cols() / steps, out_steps = root_->out_steps(steps);
  ensure_shape(out_, root_->out_features(), B * out_steps);
  for (auto& r : replicas_) {
    r->root->set_steps(steps);
    r->root->set_needs_input_grad(needs_input_grad_);
  }
  // Eval: chunks of chunk_ samples, dealt to threads in order. Train: one slice per thread.
  const Index chunk = mode != Mode::Train ? chunk_ : (B + nt - 1) / nt;
  const Index n_chunks = (B + chunk - 1) / chunk;
#pragma omp parallel num_threads(nt)
  {
    Replica& r = *replicas_[size_t(omp_get_thread_num())];
    const int t = omp_get_thread_num(), p = omp_get_num_threads();
    for (Index k = t; k < n_chunks; k += p) {
      const Index b0 = k * chunk, b1 = std::min(B, b0 + chunk);
      ensure_shape(r.x, x.rows(), (b1 - b0) * steps);
      r.x = x.middleCols(b0 * steps, (b1 - b0) * steps);
      r.root->set_column_offset(b0 * steps);
      const Mat<T>& y = r.root->forward(r.x, mode);
      out_.middleCols(b0 * out_steps, (b1 - b0) * out_steps) = y;
      r.b0 = b0;
      r.b1 = b1;
    }
  }
  last_steps_ = steps;
  last_out_steps_ = out_steps;
  return out_;
}

template <class T>
const Mat<T>& Network<T>::backward_replicas(const Mat<T>& gy) {
  const int nt = int(replicas_.size());
  const Index S = last_steps_, OS = last_out_steps_;
  if (needs_input_grad_) ensure_shape(dx_, root_->in_features(), gy.cols() / OS * S);
#pragma omp parallel num_threads(nt)
  {
    Replica& r = *replicas_[size_t(omp_get_thread_num())];
    const Index b0 = r.b0, n = r.b1 - r.b0;
    ensure_shape(r.gy, gy.rows(), n * OS);
    r.gy = gy.middleCols(b0 * OS, n * OS);
    const Mat<T>& dx = r.root->backward(r.gy);
    if (needs_input_grad_) dx_.middleCols(b0 * S, n * S) = dx;
  }
  // grads = sum of the replicas' gradients, in replica order (reproducible).
  T* g = grads_.data();
  const Index n = flat_size();
  parallel_range(n, [&](Index i0, Index i1) {
    Eigen::Map<Vec<T>> out(g + i0, i1 - i0);
    out = Eigen::Map<const Vec<T>>(replicas_[0]->grads.data() + i0, i1 - i0);
    for (size_t r = 1; r < replicas_.size(); ++r) out += Eigen::Map<const Vec<T>>(replicas_[r]->grads.data() + i0, i1 - i0);
  });
  return dx_;
}

template <class T>
Network<T>::Network(const nlohmann::json& architecture, uint64_t seed)
    : Network(build_module<T>(architecture), seed) {}

namespace {
constexpr Index kAlign = 64;
template <class T>
Index padded(Index n) {
  const Index per = kAlign / Index(sizeof(T));
  return (n + per - 1) / per * per;
}
}  // namespace

template <class T>
void Network<T>::bind() {
  Collector<T> c(seed_, &random_step_, &param_version_);
  root_->collect(c, "");
  param_list_ = c.params();
  buffer_list_ = c.buffers();
  std::set<std::string> names;
  Index n = 0, nb = 0;
  for (Param<T>* p : param_list_) {
    if (!names.insert(p->name).second) throw std::invalid_argument("network: two parameters named '" + p->name + "'");
    p->offset = n;
    n += padded<T>(p->size());
    num_params_ += p->size();
  }
  for (Buffer<T>* b : buffer_list_) {
    if (!names.insert(b->name).second) throw std::invalid_argument("network: two tensors named '" + b->name + "'");
    b->offset = nb;
    nb += padded<T>(b->size);
  }
  params_ = FlatBuffer<T>(n);
  grads_ = FlatBuffer<T>(n);
  buffers_ = FlatBuffer<T>(nb);
  for (Param<T>* p : param_list_) {
    p->value = params_.data() + p->offset;
    p->grad = grads_.data() + p->offset;
  }
  for (Buffer<T>* b : buffer_list_) b->value = buffers_.data() + b->offset;
  root_->set_needs_input_grad(false);
}

template <class T>
void Network<T>::set_half_weights(bool on) {
  if (on && !std::is_same_v<T, float>) throw std::logic_error("network: half weights are for float networks");
  half_ = on ? FlatBuffer<uint16_t>(params_.size()) : FlatBuffer<uint16_t>();
  for (Param<T>* p : param_list_) p->half = on && p->matrix ? half_.data() + p->offset : nullptr;
  touch_params();  // the layers fill their copies on the next Infer pass
}

namespace {

// One load per 64-byte line, summed so the compiler keeps the loads.
unsigned touch_lines(const void* data, size_t bytes) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  unsigned sum = 0;
  for (size_t i = 0; i < bytes; i += 64) sum += p[i];
  return bytes ? sum + p[bytes - 1] : sum;
}

}  // namespace

template <class T>
void Network<T>::prefetch_weights() const {
  unsigned sum = 0;
  for (const Param<T>* p : param_list_)
    sum += p->half ? touch_lines(p->half, size_t(p->size()) * sizeof(uint16_t))
                   : touch_lines(p->value, size_t(p->size()) * sizeof(T));
  sum += touch_lines(buffers_.data(), size_t(buffers_.size()) * sizeof(T));
  volatile unsigned sink = sum;
  (void)sink;
}

template <class T>
void Network<T>::reset(uint64_t seed) {
  seed_ = seed;
  // Each tensor draws from its own stream keyed by its name: adding a layer does not change
  // the initial weights of the others.
  for (Param<T>* p : param_list_) {
    Rng rng(splitmix64(seed ^ hash_string(p->name)));
    initialize(*p, rng);
  }
  for (Buffer<T>* b : buffer_list_) b->v().setConstant(b->fill);
  touch_params();
  // Dropout streams depend on the seed too.
  random_step_ = 0;
  Collector<T> c(seed_, &random_step_, &param_version_);
  root_->collect(c, "");
}

template <class T>
const Mat<T>& Network<T>::forward(const Mat<T>& x, Mode mode, Index steps) {
  if (x.rows() != root_->in_features())
    throw std::invalid_argument("network: input has " + std::to_string(x.rows()) + " features, expected " +
                                std::to_string(root_->in_features()));
  if (steps < 1 || x.cols() % steps != 0)
    throw std::invalid_argument("network: " + std::to_string(x.cols()) + " columns are not a whole number of " +
                                std::to_string(steps) + "-step sequences");
  if (steps != steps_) {
    root_->set_steps(steps);
    steps_ = steps;
  }
  if (mode == Mode::Train) touch_params();  // training changes weights between passes
  const int nt = threads();
  last_forward_replicated_ = data_parallel(mode, x.cols() / steps, nt);
  const Mat<T>& y = last_forward_replicated_ ? forward_replicas(x, mode, steps) : root_->forward(x, mode);
  if (mode == Mode::Train) ++random_step_;
  return y;
}

template <class T>
const Mat<T>& Network<T>::backward(const Mat<T>& grad_out) {
  if (last_forward_replicated_) return backward_replicas(grad_out);
  return root_->backward(grad_out);
}

template <class T>
nlohmann::json Network<T>::architecture() const { return root_->config(); }

template <class T>
Param<T>* Network<T>::find_param(const std::string& name) const {
  for (Param<T>* p : param_list_) if (p->name == name) return p;
  return nullptr;
}

template <class T>
Buffer<T>* Network<T>::find_buffer(const std::string& name) const {
  for (Buffer<T>* b : buffer_list_) if (b->name == name) return b;
  return nullptr;
}

template class FlatBuffer<float>;
template class FlatBuffer<double>;
template class FlatBuffer<uint16_t>;
template class Collector<float>;
template class Collector<double>;
template class Network<float>;
template class Network<double>;

}  // namespace stickbot::nn
