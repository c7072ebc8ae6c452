#include "train/run.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>

#include "data/atomic_file.h"
#include "nn/builder.h"
#include "nn/early_stopping.h"
#include "nn/gemm.h"
#include "nn/loss.h"
#include "nn/model_io.h"
#include "nn/trainer.h"
#include "train/evaluate.h"
#include "train/model_runtime.h"
#include "train/predict.h"

namespace stickbot::train {

using nlohmann::json;
namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

namespace {

json vec_json(const std::vector<std::string>& v) { return json(v); }

// The training cameras' mean principal point x (pixels): the axis the runtime mirrors 2D
// input about for test_flip (0 for 3D tasks).
double mean_cx(const SampleSet& s) {
  double sum = 0;
  for (double c : s.stream_cx) sum += c;
  return s.stream_cx.empty() ? 0.0 : sum / double(s.stream_cx.size());
}

std::string fmt_seconds(double s) {
  char b[32];
  if (s < 60) std::snprintf(b, sizeof b, "%.0fs", s);
  else if (s < 3600) std::snprintf(b, sizeof b, "%dm%02ds", int(s) / 60, int(s) % 60);
  else std::snprintf(b, sizeof b, "%dh%02dm", int(s) / 3600, int(s) % 3600 / 60);
  return b;
}

// One progress line on stderr, redrawn in place on a terminal at most 10 times a second.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled), tty_(isatty(2)) {}
  void update(const std::string& text, bool final) {
    if (!enabled_) return;
    const auto now = clock_type::now();
    if (!final && (!tty_ || now - last_ < std::chrono::milliseconds(100))) return;
    last_ = now;
    if (tty_) std::fprintf(stderr, "\r%-110s", text.c_str());
    if (final) std::fprintf(stderr, tty_ ? "\n" : "%s\n", tty_ ? "" : text.c_str());
    std::fflush(stderr);
  }

 private:
  bool enabled_, tty_;
  clock_type::time_point last_{};
};

struct EpochRow {
  int epoch;
  long long step;
  double train_loss, val_loss, val_metric, lr, samples_per_s, seconds;
};

json rows_json(const std::vector<EpochRow>& rows) {
  json a = json::array();
  for (const auto& r : rows)
    a.push_back({r.epoch, r.step, r.train_loss, r.val_loss, r.val_metric, r.lr, r.samples_per_s, r.seconds});
  return a;
}

std::vector<EpochRow> rows_from(const json& a) {
  std::vector<EpochRow> rows;
  for (const auto& r : a)
    rows.push_back({r[0].get<int>(), r[1].get<long long>(), r[2].get<double>(), r[3].get<double>(), r[4].get<double>(),
                    r[5].get<double>(), r[6].get<double>(), r[7].get<double>()});
  return rows;
}

void write_log(const std::string& path, const std::vector<EpochRow>& rows, const std::string& metric) {
  std::ostringstream o;
  o << "epoch,step,train_loss,val_loss,val_" << metric << ",lr,samples_per_s,seconds\n";
  char b[256];
  for (const auto& r : rows) {
    std::snprintf(b, sizeof b, "%d,%lld,%.8g,%.8g,%.8g,%.6g,%.1f,%.2f\n", r.epoch, r.step, r.train_loss, r.val_loss,
                  r.val_metric, r.lr, r.samples_per_s, r.seconds);
    o << b;
  }
  data::write_file_atomic(path, o.str());
}

nn::ArrayMap stats_arrays(const Normaliser& n, const OlsModel& ols, const nn::Vec<float>& train_mean) {
  nn::ArrayMap a;
  a["input_mean"] = n.in_mean.cast<double>();
  a["input_std"] = n.in_std.cast<double>();
  a["input_keep"] = n.in_keep.cast<double>();
  if (n.out_mean.size()) {
    a["output_mean"] = n.out_mean.cast<double>();
    a["output_std"] = n.out_std.cast<double>();
  }
  a["ols_W"] = ols.W;
  a["train_target_mean"] = train_mean.cast<double>();
  return a;
}

}  // namespace

TrainResult train_run(const TrainOptions& o) {
  const auto t_start = clock_type::now();
  RunConfig cfg = load_run_config(o.config);
  if (o.epochs > 0) cfg.epochs = o.epochs;
  if (o.out.empty()) throw std::invalid_argument("train needs --out DIR");
  if (o.train_subjects.empty()) throw std::invalid_argument("train needs --train-subjects");
  if (o.val_subjects.empty()) throw std::invalid_argument("train needs --val-subjects (early stopping validates on them)");
  for (const auto& v : o.val_subjects)
    for (const auto& t : o.train_subjects)
      if (v == t) throw std::invalid_argument("subject '" + v + "' is in both --train-subjects and --val-subjects");
  fs::create_directories(o.out);
  const std::string model_path = (fs::path(o.out) / "model.h5").string();
  const std::string last_path = (fs::path(o.out) / "last.h5").string();
  const std::string log_path = (fs::path(o.out) / "log.csv").string();

  if (!o.quiet) std::fprintf(stderr, "train: reading %zu dataset(s)\n", o.data.size());
  const SampleSet tr = load_samples(o.data, o.train_subjects, cfg);
  const SampleSet va = load_samples(o.data, o.val_subjects, cfg);
  const Normaliser norm = Normaliser::fit(tr, cfg.normalise_outputs);
  const json arch = resolve_network(cfg, tr.features_per_frame(), tr.out);
  nn::Network<float> net(arch, o.seed);
  const std::string metric = metric_name(cfg.task);

  // Baselines on the training split: OLS on the flattened window, and the mean target.
  const nn::Mat<float> xf = flat_features(tr, norm, tr.samples);
  nn::Mat<float> yt(tr.out, nn::Index(tr.samples.size())), wt(tr.out, nn::Index(tr.samples.size()));
  for (size_t i = 0; i < tr.samples.size(); ++i) {
    yt.col(nn::Index(i)) = tr.Y.col(tr.samples[i]);
    wt.col(nn::Index(i)) = tr.W.col(tr.samples[i]);
  }
  const OlsModel ols = OlsModel::fit(xf, yt, wt);
  nn::Vec<float> train_mean = (yt.cwiseProduct(wt).rowwise().sum().array() / wt.rowwise().sum().array().max(1.f)).matrix();
  if (cfg.task != Task::Lift && !cfg.sincos) {  // circular mean of each angle
    for (int l = 0; l < tr.out; ++l) {
      double s = 0, c = 0;
      for (nn::Index i = 0; i < yt.cols(); ++i)
        if (wt(l, i) > 0) { s += std::sin(yt(l, i)); c += std::cos(yt(l, i)); }
      train_mean(l) = float(std::atan2(s, c));
    }
  }
  const nn::ArrayMap arrays = stats_arrays(norm, ols, train_mean);

  json meta = model_metadata(cfg, tr.set.name, tr.keypoint_names, tr.root, mean_cx(tr), long(tr.features_per_frame()),
                             long(tr.out));
  meta.update({{"limb_names", vec_json(tr.limb_names)}, {"config_source", o.config}, {"data", vec_json(o.data)},
               {"train_subjects", vec_json(o.train_subjects)}, {"val_subjects", vec_json(o.val_subjects)},
               {"seed", o.seed}, {"metric", metric}, {"train_samples", tr.samples.size()},
               {"val_samples", va.samples.size()}});

  nn::TrainConfig tc;
  tc.optim = cfg.optim;
  tc.schedule = nn::schedule_from_json(cfg.schedule, cfg.optim.lr);
  tc.clip_grad_norm = cfg.clip_grad_norm;
  tc.ema_decay = cfg.ema;
  nn::Trainer<float> trainer(net, nn::make_loss<float>(cfg.loss), tc);
  nn::EarlyStopping stopper(cfg.patience, cfg.min_delta, nn::EarlyStopping::Goal::Min);

  std::vector<EpochRow> rows;
  int first_epoch = 1, best_epoch = 0;
  double best = std::nan("");
  if (o.resume && fs::exists(last_path)) {
    nn::LoadedModelInfo info = nn::read_model_info(last_path);
    if (info.architecture != net.architecture()) throw std::invalid_argument(last_path + ": the network differs from the config; cannot resume");
    nn::load_state_dict(net, last_path);
    for (auto& [name, vec] : trainer.optimizer().state()) {
      auto it = info.arrays.find("optim_" + name);
      if (it == info.arrays.end() || it->second.size() != vec->size())
        throw std::invalid_argument(last_path + ": optimizer state '" + name + "' is missing or has the wrong size");
      *vec = it->second.col(0).cast<float>();
    }
    const json& st = info.metadata.at("resume");
    if (nn::WeightAverage<float>* avg = trainer.average()) {
      auto it = info.arrays.find("ema_params");
      if (it == info.arrays.end() || !st.contains("ema_updates"))
        throw std::invalid_argument(last_path + ": the config averages weights (\"ema\") but the checkpoint has no average");
      avg->restore(it->second.col(0).cast<float>(), st.at("ema_updates").get<int64_t>());
    }
    trainer.optimizer().set_steps(st.at("step").get<long long>());
    net.set_random_step(uint64_t(st.at("step").get<long long>()));
    first_epoch = st.at("epoch").get<int>() + 1;
    best = st.at("best").is_null() ? std::nan("") : st.at("best").get<double>();
    best_epoch = st.at("best_epoch").get<int>();
    stopper.restore(best, st.at("bad_epochs").get<int>());
    rows = rows_from(info.metadata.at("history"));
    if (!o.quiet) std::fprintf(stderr, "train: resuming after epoch %d (best %s %.4g at epoch %d)\n", first_epoch - 1,
                               metric.c_str(), best, best_epoch);
  }
  if (!o.quiet)
    std::fprintf(stderr, "train: %s, %lld parameters, %zu training / %zu validation samples, %d threads, gemm %s\n",
                 task_name(cfg.task).c_str(), (long long)net.num_params(), tr.samples.size(), va.samples.size(),
                 nn::threads(), nn::gemm_backend_name().c_str());

  const Augment aug = augment_from(cfg);
  std::vector<int64_t> order = tr.samples;
  nn::Mat<float> xb, yb, wb, totals;
  ProgressLine progress(!o.quiet);
  TrainResult res;
  res.metric = metric;
  double train_seconds = rows.empty() ? 0 : rows.back().seconds;
  const int64_t B = cfg.batch;
  const int64_t steps_per_epoch = int64_t(order.size()) / B;
  if (steps_per_epoch < 1)
    throw std::invalid_argument("the training split has " + std::to_string(order.size()) + " samples, fewer than one batch of " +
                                std::to_string(B));
  bool stop = stopper.should_stop() && !rows.empty();
  int epoch = first_epoch;
  for (; epoch <= cfg.epochs && !stop; ++epoch) {
    // The epoch's shuffle and augmentation draw from (seed, epoch): a resumed run repeats them.
    nn::Rng rng(nn::splitmix64(o.seed * 0x9E37ULL + uint64_t(epoch)));
    order = tr.samples;  // each epoch's order depends on the epoch alone, not on the previous ones
    for (size_t i = order.size() - 1; i > 0; --i) std::swap(order[i], order[size_t(rng.below(i + 1))]);
    const auto e0 = clock_type::now();
    double loss_sum = 0;
    for (int64_t b = 0; b < steps_per_epoch; ++b) {
      make_batch(tr, norm, order.data() + b * B, B, aug.any() ? &aug : nullptr, &rng, xb, yb, wb,
                 cfg.straight_total ? &totals : nullptr);
      double l;
      try {
        // The straight-elbow targets depend on this very forward's prediction.
        const nn::Mat<float>& pred = trainer.forward(xb, cfg.window);
        if (cfg.straight_total) supervise_straight_totals(tr, pred, totals, yb, wb);
        l = double(trainer.learn(yb, &wb));
      } catch (const nn::NonFiniteLoss& e) {
        progress.update("", true);
        throw std::runtime_error(std::string(e.what()) + "; stopped in epoch " + std::to_string(epoch) +
                                 (best_epoch > 0 ? "; " + model_path + " keeps epoch " + std::to_string(best_epoch) : ""));
      }
      loss_sum += l;
      const double el = std::chrono::duration<double>(clock_type::now() - e0).count();
      const double sps = double((b + 1) * B) / std::max(el, 1e-9);
      char line[200];
      std::snprintf(line, sizeof line, "epoch %d/%d  step %lld  loss %.4g  val %s %.4g  %.0f samples/s  ETA epoch %s",
                    epoch, cfg.epochs, (long long)trainer.steps_done(), loss_sum / double(b + 1), metric.c_str(),
                    rows.empty() ? std::nan("") : rows.back().val_metric, sps,
                    fmt_seconds(double(steps_per_epoch - b - 1) * B / std::max(sps, 1.0)).c_str());
      progress.update(line, false);
    }
    const double epoch_s = std::chrono::duration<double>(clock_type::now() - e0).count();
    train_seconds += epoch_s;
    // Validation, and the best checkpoint, with the averaged weights when the config has "ema".
    nn::WeightAverage<float>* avg = trainer.average();
    if (avg) avg->swap(net);
    const nn::Mat<float> pred = predict(net, va, norm, va.samples);
    const double val_metric = validation_metric(va, pred, va.samples);
    double val_loss = 0;
    {
      nn::Mat<float> xv, yv, wv;
      auto loss = nn::make_loss<float>(cfg.loss);
      double total = 0, count = 0;
      for (size_t b0 = 0; b0 < va.samples.size(); b0 += 4096) {
        const int64_t n = std::min<int64_t>(4096, int64_t(va.samples.size() - b0));
        make_batch(va, norm, va.samples.data() + b0, n, nullptr, nullptr, xv, yv, wv);
        const nn::Mat<float>& p = net.forward(xv, nn::Mode::Infer, cfg.window);
        total += double(loss->forward(p, yv, &wv)) * double(n);
        count += double(n);
      }
      val_loss = total / std::max(count, 1.0);
    }
    const EpochRow row{epoch, trainer.steps_done(), loss_sum / double(steps_per_epoch), val_loss, val_metric,
                       trainer.current_lr(), double(steps_per_epoch * B) / epoch_s, train_seconds};
    rows.push_back(row);
    const bool improved = stopper.update(val_metric);
    if (improved) { best = val_metric; best_epoch = epoch; }
    stop = stopper.should_stop() || (o.max_seconds > 0 && train_seconds >= o.max_seconds);
    // Checkpoints: best, then last (with the optimizer state), then the log. Each write is atomic.
    meta["history"] = rows_json(rows);
    meta["best_epoch"] = best_epoch;
    meta["epochs_done"] = epoch;
    if (improved) {
      json m = meta;
      m["epoch"] = epoch;
      m["val_metric"] = val_metric;
      nn::save_model(model_path, net, m, arrays);
    }
    if (avg) avg->swap(net);  // the live weights again, to go on training from
    {
      json m = meta;
      m["epoch"] = epoch;
      m["resume"] = {{"epoch", epoch}, {"step", trainer.steps_done()}, {"best", std::isfinite(best) ? json(best) : json(nullptr)},
                     {"best_epoch", best_epoch}, {"bad_epochs", stopper.epochs_without_improvement()}};
      nn::ArrayMap a = arrays;
      for (auto& [name, vec] : trainer.optimizer().state()) a["optim_" + name] = vec->cast<double>();
      if (avg) {
        a["ema_params"] = avg->values().cast<double>();
        m["resume"]["ema_updates"] = avg->updates();
      }
      nn::save_model(last_path, net, m, a);
    }
    write_log(log_path, rows, metric);
    char line[200];
    std::snprintf(line, sizeof line, "epoch %d/%d  loss %.4g  val_loss %.4g  val %s %.4g%s  %.0f samples/s  %s", epoch,
                  cfg.epochs, row.train_loss, val_loss, metric.c_str(), val_metric, improved ? " (best)" : "",
                  row.samples_per_s, fmt_seconds(train_seconds).c_str());
    progress.update(line, true);
  }
  res.epochs = epoch - 1;
  res.best_epoch = best_epoch;
  res.early_stopped = stopper.should_stop();
  res.best_val_metric = best;
  res.model_path = model_path;
  res.seconds = std::chrono::duration<double>(clock_type::now() - t_start).count();
  res.summary = {{"task", task_name(cfg.task)}, {"epochs", res.epochs}, {"best_epoch", best_epoch},
                 {"early_stopped", res.early_stopped}, {"metric", metric},
                 {"best_val", std::isfinite(best) ? json(best) : json(nullptr)}, {"model", model_path},
                 {"params", net.num_params()}, {"seconds", res.seconds},
                 {"train_subjects", o.train_subjects}, {"val_subjects", o.val_subjects}};
  if (!o.quiet)
    std::fprintf(stderr, "train: %s after %d epochs (best %s %.4g at epoch %d); %s\n",
                 res.early_stopped ? "early stopping" : "done", res.epochs, metric.c_str(), best, best_epoch,
                 model_path.c_str());
  return res;
}

json train_loso(const TrainOptions& o, const std::vector<std::string>& subjects) {
  if (subjects.size() < 3) throw std::invalid_argument("--loso needs at least 3 subjects (train, validate, test)");
  json folds = json::array();
  std::map<std::string, std::vector<double>> values;
  for (size_t i = 0; i < subjects.size(); ++i) {
    TrainOptions f = o;
    const std::string test = subjects[i], val = subjects[(i + 1) % subjects.size()];
    f.val_subjects = {val};
    f.train_subjects.clear();
    for (const auto& s : subjects)
      if (s != test && s != val) f.train_subjects.push_back(s);
    f.out = (fs::path(o.out) / ("fold_" + test)).string();
    f.resume = o.resume;
    if (!o.quiet) std::fprintf(stderr, "loso: fold %zu/%zu: test %s, validate %s\n", i + 1, subjects.size(), test.c_str(), val.c_str());
    const TrainResult r = train_run(f);
    EvalOptions e;
    e.model = r.model_path;
    e.data = o.data;
    e.subjects = {test};
    e.out = (fs::path(f.out) / "report").string();
    e.quiet = true;
    const json m = evaluate(e);
    json fold = {{"test", test}, {"val", val}, {"train", f.train_subjects}, {"epochs", r.epochs}, {"metrics", m}};
    for (const char* k : {"rmse_deg_mean", "r2_mean", "mplae_deg", "mse_ratio_vs_ols", "mpjpe_mm", "pa_mpjpe_mm", "mpjpe_ratio_vs_ols"})
      if (m.contains(k) && m[k].is_number()) values[k].push_back(m[k].get<double>());
    folds.push_back(fold);
  }
  json mean = json::object(), sd = json::object();
  for (const auto& [k, v] : values) {
    const double mu = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
    double var = 0;
    for (double x : v) var += (x - mu) * (x - mu);
    mean[k] = mu;
    sd[k] = v.size() > 1 ? std::sqrt(var / double(v.size() - 1)) : 0.0;
  }
  const json out = {{"folds", folds}, {"mean", mean}, {"std", sd}, {"subjects", subjects}};
  data::write_file_atomic((fs::path(o.out) / "loso.json").string(), out.dump(2) + "\n");
  return out;
}

}  // namespace stickbot::train
