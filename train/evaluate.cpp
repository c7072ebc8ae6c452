#include "train/evaluate.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "data/atomic_file.h"
#include "data/npz.h"
#include "nn/loss.h"
#include "nn/model_io.h"
#include "train/metrics.h"
#include "train/predict.h"
#include "train/report_html.h"

namespace stickbot::train {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = 180.0 / M_PI;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }


// Column subsets of a matrix.
nn::Mat<float> cols(const nn::Mat<float>& m, const std::vector<nn::Index>& c) {
  nn::Mat<float> r(m.rows(), nn::Index(c.size()));
  for (size_t i = 0; i < c.size(); ++i) r.col(nn::Index(i)) = m.col(c[i]);
  return r;
}

// Prediction decoded like the model's (OLS and mean baselines predict the same encoding).
nn::Mat<float> decode(const SampleSet& s, const nn::Mat<float>& raw) {
  return s.task == Task::Lift ? raw : decode_angles(s, raw);
}

// Lift predictions with the root (zeros) put back: K x 3 rows, for PA-MPJPE over all joints.
nn::Mat<float> with_root(const SampleSet& s, const nn::Mat<float>& p) {
  if (s.root < 0) return p;
  const nn::Index K = nn::Index(s.keypoint_names.size());
  nn::Mat<float> r = nn::Mat<float>::Zero(3 * K, p.cols());
  nn::Index row = 0;
  for (nn::Index k = 0; k < K; ++k) {
    if (k == s.root) continue;
    r.middleRows(3 * k, 3) = p.middleRows(3 * row, 3);
    ++row;
  }
  return r;
}

json rot_metrics(const SampleSet& s, const nn::Mat<float>& pred, const nn::Mat<float>& truth, const nn::Mat<float>& w) {
  return to_json(angle_metrics(pred, truth, w), s.limb_names);
}

json lift_metrics(const SampleSet& s, const nn::Mat<float>& pred, const nn::Mat<float>& truth) {
  std::vector<double> pj;
  const double p1 = mpjpe_mm(pred, truth, &pj);
  const double p2 = pa_mpjpe_mm(with_root(s, pred), with_root(s, truth));
  const double pn = n_mpjpe_mm(pred, truth);
  json per_joint = json::object();
  nn::Index row = 0;
  for (size_t k = 0; k < s.keypoint_names.size(); ++k) {
    if (int(k) == s.root) continue;
    per_joint[s.keypoint_names[k]] = num(pj[size_t(row++)]);
  }
  return {{"mpjpe_mm", num(p1)}, {"pa_mpjpe_mm", num(p2)}, {"n_mpjpe_mm", num(pn)}, {"per_joint", per_joint}, {"frames", truth.cols()}};
}

// The .npz of --predictions (layout in evaluate.h).
void write_predictions(const std::string& path, const SampleSet& s, const nn::Mat<float>& pred, const nn::Mat<float>& truth,
                       const nn::Mat<float>& w) {
  const bool lift = s.task == Task::Lift;
  const nn::Mat<float> p = lift ? with_root(s, pred) : pred, t = lift ? with_root(s, truth) : truth;
  const size_t N = size_t(t.cols()), R = size_t(t.rows());
  const std::vector<size_t> shape = lift ? std::vector<size_t>{N, R / 3, 3} : std::vector<size_t>{N, R};
  data::NpzWriter z;
  z.add("pred", std::vector<float>(p.data(), p.data() + p.size()), shape);
  z.add("truth", std::vector<float>(t.data(), t.data() + t.size()), shape);
  if (!lift) {
    const nn::Mat<float> ones = nn::Mat<float>::Ones(t.rows(), t.cols());
    const nn::Mat<float>& wk = w.size() ? w : ones;
    z.add("weights", std::vector<float>(wk.data(), wk.data() + wk.size()), shape);
  }
  std::vector<std::string> cameras;
  std::map<std::string, int32_t> camera_index;
  std::vector<int32_t> seq(N), frame(N), camera(N, -1);
  for (size_t i = 0; i < N; ++i) {
    const size_t g = size_t(s.samples[i]);
    seq[i] = s.frame_seq[g];
    frame[i] = s.frame_index[g];
    const size_t stream = size_t(s.frame_stream[g]);
    if (s.task == Task::Rot) continue;  // 3D input: no camera
    const std::string& name = stream < s.stream_camera.size() ? s.stream_camera[stream] : std::string();
    auto it = camera_index.emplace(name, int32_t(cameras.size())).first;
    if (it->second == int32_t(cameras.size())) cameras.push_back(name);
    camera[i] = it->second;
  }
  z.add("sequence", seq, {N});
  z.add("frame", frame, {N});
  z.add("camera", camera, {N});
  std::vector<std::string> names, subjects, actions;
  for (const SeqInfo& q : s.seqs) {
    names.push_back(q.name);
    subjects.push_back(q.subject);
    actions.push_back(q.action);
  }
  z.add("sequence_names", names);
  z.add("sequence_subjects", subjects);
  z.add("sequence_actions", actions);
  z.add("camera_names", cameras);
  if (lift) z.add("keypoint_names", s.keypoint_names);
  else z.add("limb_names", s.limb_names);
  z.write(path);
}

}  // namespace

json evaluate(const EvalOptions& o) {
  nn::LoadedModelInfo info;
  auto net = nn::load_model<float>(o.model, &info);
  const json& meta = info.metadata;
  if (!meta.contains("config") || !meta.contains("task"))
    throw std::invalid_argument(o.model + ": not a model trained by `stickbot train` (no task/config metadata)");
  const RunConfig cfg = parse_run_config(meta.at("config"), o.model + " (stored config)");
  std::vector<std::string> data = o.data;
  if (data.empty()) data = meta.value("data", std::vector<std::string>{});
  if (o.subjects.empty()) throw std::invalid_argument("eval needs --subjects");
  const SampleSet s = load_samples(data, o.subjects, cfg);
  if (s.set.name != meta.value("keypoint_set", s.set.name))
    throw std::invalid_argument("the data's keypoint set '" + s.set.name + "' differs from the model's '" +
                                meta.value("keypoint_set", std::string()) + "'");
  const Normaliser norm = Normaliser::from_model(info, o.model);
  if (norm.in_mean.size() != s.features_per_frame())
    throw std::invalid_argument("the model expects " + std::to_string(norm.in_mean.size()) +
                                " features per frame, the data gives " + std::to_string(s.features_per_frame()));
  if (!o.quiet) std::fprintf(stderr, "eval: %zu samples of %zu subject(s)\n", s.samples.size(), o.subjects.size());

  const nn::Mat<float> pred = predict(*net, s, norm, s.samples);
  const nn::Mat<float> truth = targets(s, s.samples);
  const nn::Mat<float> w = label_weights(s, s.samples);
  // Baselines.
  const OlsModel ols{info.arrays.at("ols_W")};
  const nn::Mat<float> ols_pred = decode(s, ols.predict(flat_features(s, norm, s.samples)));
  const nn::Vec<float> tmean = info.arrays.at("train_target_mean").col(0).cast<float>();
  const nn::Mat<float> mean_pred = decode(s, tmean.replicate(1, truth.cols()));

  if (!o.predictions.empty()) write_predictions(o.predictions, s, pred, truth, w);
  json m;
  const bool angles = s.task != Task::Lift;
  m["task"] = task_name(s.task);
  m["subjects"] = o.subjects;
  m["frames"] = truth.cols();
  m["model"] = o.model;
  m["data"] = data;
  m["train_subjects"] = meta.value("train_subjects", json::array());
  std::vector<double> abs_errors;
  if (angles) {
    const AngleMetrics am = angle_metrics(pred, truth, w);
    const json j = to_json(am, s.limb_names);
    for (const char* k : {"rmse_deg_mean", "r2_mean", "mplae_deg", "mse_deg2_mean"}) m[k] = j[k];
    m["per_limb"] = j["per_limb"];
    json constant = json::array();
    for (size_t l = 0; l < am.limbs.size(); ++l)
      if (am.limbs[l].constant) constant.push_back(s.limb_names[l]);
    m["constant_limbs"] = constant;
    const json jo = rot_metrics(s, ols_pred, truth, w), jm = rot_metrics(s, mean_pred, truth, w);
    m["baselines"] = {{"ols", jo}, {"mean", jm}};
    const double model_mse = am.mse_deg2_mean, ols_mse = jo["mse_deg2_mean"].is_number() ? jo["mse_deg2_mean"].get<double>() : NAN;
    m["mse_ratio_vs_ols"] = num(ols_mse / model_mse);
    // Strata of the arm limbs by elbow flexion (upperarm_l/forearm_l by elbow_l, ...).
    const std::vector<std::pair<std::string, std::pair<double, double>>> bins = {
        {"0-20", {0, 20}}, {"20-45", {20, 45}}, {"45-90", {45, 90}}, {"90-180", {90, 181}}};
    json strata = json::object();
    for (const auto& [bname, range] : bins) {
      json per = json::object();
      for (int l = 0; l < 4; ++l) {
        const int elbow = l % 2;  // flexion rows: elbow_l, elbow_r, knee_l, knee_r
        double se = 0;
        long n = 0;
        for (size_t i = 0; i < s.samples.size(); ++i) {
          const double fx = s.flexion(elbow, s.samples[i]) * kDeg;
          if (!(fx >= range.first && fx < range.second) || (w.size() && w(l, nn::Index(i)) <= 0)) continue;
          const double e = angle_diff_deg(pred(l, nn::Index(i)), truth(l, nn::Index(i)));
          se += e * e;
          ++n;
        }
        per[s.limb_names[size_t(l)]] = {{"rmse_deg", n ? json(std::sqrt(se / double(n))) : json(nullptr)}, {"frames", n}};
      }
      strata[bname] = per;
    }
    m["strata"] = strata;
    // Arm total twist: upper arm + forearm, where the split between them is ill-defined; also
    // per elbow-flexion bin, since below 20 deg only the total is defined.
    json att = json::object(), att_ols = json::object(), att_strata = json::object();
    for (int side = 0; side < 2; ++side) {
      double se = 0, se_ols = 0;
      long n = 0;
      std::vector<double> bin_se(bins.size(), 0.0);
      std::vector<long> bin_n(bins.size(), 0);
      for (size_t i = 0; i < s.samples.size(); ++i) {
        const float t = s.arm_total_twist(side, s.samples[i]);
        if (!std::isfinite(t)) continue;
        const nn::Index c = nn::Index(i);
        const double e = angle_diff_deg(double(pred(side, c)) + pred(2 + side, c), t);
        const double eo = angle_diff_deg(double(ols_pred(side, c)) + ols_pred(2 + side, c), t);
        se += e * e;
        se_ols += eo * eo;
        ++n;
        const double fx = s.flexion(side, s.samples[i]) * kDeg;
        for (size_t b = 0; b < bins.size(); ++b)
          if (fx >= bins[b].second.first && fx < bins[b].second.second) bin_se[b] += e * e, ++bin_n[b];
      }
      const char* name = side == 0 ? "left" : "right";
      att[name] = n ? json(std::sqrt(se / double(n))) : json(nullptr);
      att_ols[name] = n ? json(std::sqrt(se_ols / double(n))) : json(nullptr);
      for (size_t b = 0; b < bins.size(); ++b)
        att_strata[bins[b].first][name] = {{"rmse_deg", bin_n[b] ? json(std::sqrt(bin_se[b] / double(bin_n[b]))) : json(nullptr)},
                                           {"frames", bin_n[b]}};
    }
    m["arm_total_twist_rmse_deg"] = att;
    m["arm_total_twist_strata"] = att_strata;
    m["baselines"]["ols"]["arm_total_twist_rmse_deg"] = att_ols;
    for (nn::Index i = 0; i < truth.cols(); ++i)
      for (nn::Index l = 0; l < truth.rows(); ++l)
        if ((!w.size() || w(l, i) > 0) && !am.limbs[size_t(l)].constant)
          abs_errors.push_back(std::abs(angle_diff_deg(pred(l, i), truth(l, i))));
  } else {
    const json j = lift_metrics(s, pred, truth);
    for (const char* k : {"mpjpe_mm", "pa_mpjpe_mm", "n_mpjpe_mm", "per_joint"}) m[k] = j[k];
    const json jo = lift_metrics(s, ols_pred, truth), jm = lift_metrics(s, mean_pred, truth);
    m["baselines"] = {{"ols", jo}, {"mean", jm}};
    m["mpjpe_ratio_vs_ols"] = num(jo["mpjpe_mm"].get<double>() / j["mpjpe_mm"].get<double>());
    const nn::Index J = truth.rows() / 3;
    for (nn::Index i = 0; i < truth.cols(); ++i)
      for (nn::Index k = 0; k < J; ++k)
        abs_errors.push_back(1000.0 * (pred.col(i).segment(3 * k, 3) - truth.col(i).segment(3 * k, 3)).norm());
  }
  // Per action.
  std::map<std::string, std::vector<nn::Index>> by_action;
  for (size_t i = 0; i < s.samples.size(); ++i)
    by_action[s.seqs[size_t(s.frame_seq[size_t(s.samples[i])])].action].push_back(nn::Index(i));
  json per_action = json::object();
  double action_mean = 0;
  for (const auto& [action, c] : by_action) {
    if (angles) {
      const AngleMetrics a = angle_metrics(cols(pred, c), cols(truth, c), w.size() ? cols(w, c) : nn::Mat<float>());
      per_action[action] = {{"rmse_deg_mean", num(a.rmse_deg_mean)}, {"mplae_deg", num(a.mplae_deg)}, {"frames", c.size()}};
    } else {
      const double p1 = mpjpe_mm(cols(pred, c), cols(truth, c));
      const double p2 = pa_mpjpe_mm(with_root(s, cols(pred, c)), with_root(s, cols(truth, c)));
      per_action[action] = {{"mpjpe_mm", num(p1)}, {"pa_mpjpe_mm", num(p2)}, {"frames", c.size()}};
      action_mean += p1 / double(by_action.size());
    }
  }
  m["per_action"] = per_action;
  if (!angles) m["mpjpe_mm_by_action_mean"] = num(action_mean);

  if (!o.out.empty()) {
    fs::create_directories(o.out);
    data::write_file_atomic((fs::path(o.out) / "metrics.json").string(), m.dump(2) + "\n");
    ReportInputs ri;
    ri.metrics = m;
    ri.model_meta = meta;
    ri.abs_errors = abs_errors;
    // Predicted-vs-true traces: the first frames of up to three clips, for the most varied limb
    // (rot) or the right wrist's height (lift).
    std::map<int, std::vector<size_t>> by_stream;
    for (size_t i = 0; i < s.samples.size(); ++i) by_stream[s.frame_stream[size_t(s.samples[i])]].push_back(i);
    int shown = 0;
    for (const auto& [stream, idx] : by_stream) {
      if (shown == 3) break;
      const SeqInfo& q = s.seqs[size_t(s.frame_seq[size_t(s.samples[idx.front()])])];
      if (angles) {
        int best = 0;
        double var = -1;
        for (int l = 0; l < 8; ++l) {
          double a = 0, b = 0;
          for (size_t i : idx) { a += truth(l, nn::Index(i)); b += double(truth(l, nn::Index(i))) * truth(l, nn::Index(i)); }
          const double v = b / double(idx.size()) - std::pow(a / double(idx.size()), 2);
          if (v > var) { var = v; best = l; }
        }
        Curve c{q.name + " — " + s.limb_names[size_t(best)] + " twist (deg)", {}, {}};
        for (size_t k = 0; k < idx.size() && k < 600; ++k) {
          const nn::Index i = nn::Index(idx[k]);
          c.truth.push_back(truth(best, i) * kDeg);
          c.pred.push_back((truth(best, i) + nn::wrap_angle(pred(best, i) - truth(best, i))) * kDeg);
        }
        ri.curves.push_back(c);
      } else {
        const nn::Index row = truth.rows() - 2;  // the last joint's y (image down) in camera space
        Curve c{q.name + " " + s.stream_camera[size_t(stream)] + " — last joint, camera y (mm)", {}, {}};
        for (size_t k = 0; k < idx.size() && k < 600; ++k) {
          c.truth.push_back(1000.0 * truth(row, nn::Index(idx[k])));
          c.pred.push_back(1000.0 * pred(row, nn::Index(idx[k])));
        }
        ri.curves.push_back(c);
      }
      ++shown;
    }
    data::write_file_atomic((fs::path(o.out) / "report.html").string(), render_report_html(ri));
  }
  return m;
}

}  // namespace stickbot::train
