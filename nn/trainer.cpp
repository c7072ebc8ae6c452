#include "nn/trainer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "nn/regularize.h"
#include "nn/rng.h"

namespace stickbot::nn {

template <class T>
Trainer<T>::Trainer(Network<T>& net, std::unique_ptr<Loss<T>> loss, const TrainConfig& cfg)
    : net_(net), loss_(std::move(loss)), cfg_(cfg), opt_(cfg.optim, net.param_list(), net.flat_size()) {
  cfg_.schedule.lr = cfg.optim.lr;
  if (cfg.ema_decay > 0) avg_ = std::make_unique<WeightAverage<T>>(net, cfg.ema_decay);
}

template <class T>
T Trainer<T>::step(const Mat<T>& x, const Mat<T>& y, Index steps, const Mat<T>* w) {
  forward(x, steps);
  return learn(y, w);
}

template <class T>
const Mat<T>& Trainer<T>::forward(const Mat<T>& x, Index steps) {
  pred_ = &net_.forward(x, Mode::Train, steps);
  return *pred_;
}

template <class T>
T Trainer<T>::learn(const Mat<T>& y, const Mat<T>* w) {
  if (!pred_) throw std::logic_error("Trainer::learn before forward");
  const Mat<T>& pred = *pred_;
  pred_ = nullptr;
  const T l = loss_->forward(pred, y, w);
  if (!std::isfinite(double(l)))
    throw NonFiniteLoss("training loss became " + std::to_string(double(l)) + " at step " +
                        std::to_string(opt_.steps() + 1) + " (try a lower learning rate or gradient clipping)");
  net_.backward(loss_->grad());
  if (cfg_.clip_grad_norm > 0) last_grad_norm_ = clip_grad_norm(net_.grads(), net_.flat_size(), cfg_.clip_grad_norm);
  opt_.step(net_.params(), net_.grads(), cfg_.schedule.at(opt_.steps()));
  if (cfg_.max_norm > 0) apply_max_norm(net_.param_list(), cfg_.max_norm, cfg_.max_norm_per_row);
  net_.touch_params();
  if (avg_) avg_->update(net_);
  return l;
}

template <class T>
double Trainer<T>::evaluate(const Mat<T>& x, const Mat<T>& y, Index batch, Index steps) {
  const Index n = x.cols() / steps, ys = n ? y.cols() / n : 1;  // ys: target columns per sample
  double total = 0;
  for (Index s = 0; s < n; s += batch) {
    const Index b = std::min(batch, n - s);
    ensure_shape(xb_, x.rows(), b * steps);
    ensure_shape(yb_, y.rows(), b * ys);
    xb_ = x.middleCols(s * steps, b * steps);
    yb_ = y.middleCols(s * ys, b * ys);
    const Mat<T>& pred = net_.forward(xb_, Mode::Infer, steps);
    total += double(loss_->forward(pred, yb_)) * double(b);
  }
  return n ? total / double(n) : std::numeric_limits<double>::quiet_NaN();
}

template <class T>
std::vector<EpochReport> fit(Trainer<T>& tr, const Mat<T>& x, const Mat<T>& y, const Mat<T>* xv, const Mat<T>* yv,
                             const FitConfig& cfg, const std::function<bool(const EpochReport&)>& on_epoch,
                             Index steps) {
  using clock = std::chrono::steady_clock;
  const Index n = x.cols() / steps;
  if (x.cols() != n * steps) throw std::invalid_argument("fit: x must hold whole sequences of `steps` columns");
  const Index ys = n ? y.cols() / n : 1;  // target columns per sample: 1 (many-to-one) or steps
  if (y.cols() != n * ys || (ys != 1 && ys != steps))
    throw std::invalid_argument("fit: y must have one column per sample or one per step");
  if (n < cfg.batch && cfg.drop_last) throw std::invalid_argument("fit: fewer samples than one minibatch");
  std::vector<Index> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), Index(0));
  Rng rng(cfg.shuffle_seed);
  Mat<T> xb(x.rows(), cfg.batch * steps), yb(y.rows(), cfg.batch * ys);
  EarlyStopping stopper(cfg.patience > 0 ? cfg.patience : std::numeric_limits<int>::max());
  std::vector<EpochReport> reports;
  const auto t_start = clock::now();
  double train_seconds = 0;
  for (int epoch = 1; epoch <= cfg.epochs; ++epoch) {
    for (Index i = n - 1; i > 0; --i) std::swap(order[size_t(i)], order[size_t(rng.below(uint64_t(i + 1)))]);
    const auto t0 = clock::now();
    double sum = 0;
    Index batches = 0, seen = 0;
    bool out_of_time = false;
    for (Index s = 0; s + (cfg.drop_last ? cfg.batch : 1) <= n; s += cfg.batch) {
      const Index b = std::min(cfg.batch, n - s);
      if (b != xb.cols() / steps) { xb.resize(x.rows(), b * steps); yb.resize(y.rows(), b * ys); }
      for (Index k = 0; k < b; ++k) {
        const Index src = order[size_t(s + k)];
        xb.middleCols(k * steps, steps) = x.middleCols(src * steps, steps);
        yb.middleCols(k * ys, ys) = y.middleCols(src * ys, ys);
      }
      sum += double(tr.step(xb, yb, steps));
      ++batches;
      seen += b;
      if (cfg.max_seconds > 0 &&
          train_seconds + std::chrono::duration<double>(clock::now() - t0).count() >= cfg.max_seconds) {
        out_of_time = true;
        break;
      }
    }
    const double dt = std::chrono::duration<double>(clock::now() - t0).count();
    train_seconds += dt;
    EpochReport r;
    r.epoch = epoch;
    r.step = tr.steps_done();
    r.train_loss = batches ? sum / double(batches) : std::numeric_limits<double>::quiet_NaN();
    if (tr.average() && xv && yv) tr.average()->swap(tr.net());
    r.val_loss = (xv && yv) ? tr.evaluate(*xv, *yv, std::max<Index>(cfg.batch, 256), steps)
                            : std::numeric_limits<double>::quiet_NaN();
    if (tr.average() && xv && yv) tr.average()->swap(tr.net());
    r.samples_per_s = dt > 0 ? double(seen) / dt : 0;
    r.seconds = std::chrono::duration<double>(clock::now() - t_start).count();
    r.best = stopper.update((xv && yv) ? r.val_loss : r.train_loss);
    reports.push_back(r);
    if (on_epoch && !on_epoch(r)) break;
    if (out_of_time || (cfg.patience > 0 && stopper.should_stop())) break;
  }
  return reports;
}

template class Trainer<float>;
template class Trainer<double>;
template std::vector<EpochReport> fit<float>(Trainer<float>&, const Mat<float>&, const Mat<float>&, const Mat<float>*,
                                             const Mat<float>*, const FitConfig&,
                                             const std::function<bool(const EpochReport&)>&, Index);
template std::vector<EpochReport> fit<double>(Trainer<double>&, const Mat<double>&, const Mat<double>&,
                                              const Mat<double>*, const Mat<double>*, const FitConfig&,
                                              const std::function<bool(const EpochReport&)>&, Index);

}  // namespace stickbot::nn
