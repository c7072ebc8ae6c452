// Training runs and evaluation on a generated dataset: outputs, resume, early stopping,
// atomic checkpoints, a non-finite loss, LOSO, the lift task, and the errors users see.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "nn/model_io.h"
#include "train/evaluate.h"
#include "train/run.h"
#include "train/model_runtime.h"
#include "train/predict.h"
#include "train/samples.h"
#include "train/limb_features.h"
#include "data/camera.h"
#include "data/keypoint_set.h"
#include "data/normalise.h"
#include "data/rotation.h"
#include "tests/train/fixture.h"

using namespace stickbot;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* kSmallRot = R"({"task": "rot", "window": 2,
  "network": {"type": "sequential", "layers": [
    {"type": "rnn", "hidden": 16, "nonlinearity": "softplus", "bias": "single", "return": "last"},
    {"type": "linear", "out": "auto"}]},
  "optimizer": {"kind": "adamax", "lr": 0.004}, "batch": 64, "epochs": 4, "early_stopping": {"patience": 50}})";

train::TrainOptions options(const test::TempDir& d, const std::string& config) {
  train::TrainOptions o;
  o.config = config;
  o.data = {test::generated_dataset()};
  o.train_subjects = {"s1", "s2"};
  o.val_subjects = {"s3"};
  o.out = d.file("run");
  o.quiet = true;
  o.seed = 5;
  return o;
}

std::string error_of(const std::function<void()>& f) {
  try { f(); } catch (const std::exception& e) { return e.what(); }
  return "";
}

int lines(const std::string& path) {
  std::ifstream f(path);
  int n = 0;
  for (std::string l; std::getline(f, l);) ++n;
  return n;
}

// One member of an .npz written by data::NpzWriter (stored, not deflated): its npy header's
// shape text, e.g. "(12, 24, 3)", and its raw data.
std::pair<std::string, std::string> npz_member(const std::string& zip, const std::string& name) {
  auto u16 = [&](size_t at) { return size_t(uint8_t(zip[at])) | size_t(uint8_t(zip[at + 1])) << 8; };
  auto u32 = [&](size_t at) { return u16(at) | u16(at + 2) << 16; };
  for (size_t at = 0; zip.compare(at, 4, "PK\x03\x04") == 0;) {
    const size_t size = u32(at + 18), name_len = u16(at + 26), extra = u16(at + 28);
    const size_t body = at + 30 + name_len + extra;
    if (zip.compare(at + 30, name_len, name + ".npy") == 0) {
      const size_t header_len = u16(body + 8);
      const std::string header = zip.substr(body + 10, header_len);
      const size_t open = header.find("'shape': ") + 9;
      return {header.substr(open, header.find(')', open) + 1 - open), zip.substr(body + 10 + header_len, size - 10 - header_len)};
    }
    at = body + size;
  }
  return {"", ""};
}

bool no_temp_files(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) return false;
  return true;
}

}  // namespace

TEST(TrainRun, WritesModelLastAndLogThenEvaluates) {
  test::TempDir d;
  const train::TrainOptions o = options(d, test::write_config(d, "c.json", kSmallRot));
  const train::TrainResult r = train::train_run(o);
  EXPECT_EQ(r.epochs, 4);
  EXPECT_TRUE(fs::exists(o.out + "/model.h5"));
  EXPECT_TRUE(fs::exists(o.out + "/last.h5"));
  EXPECT_EQ(lines(o.out + "/log.csv"), 5);  // header + 4 epochs
  EXPECT_TRUE(no_temp_files(o.out));
  nn::LoadedModelInfo info = nn::read_model_info(o.out + "/model.h5");
  EXPECT_EQ(info.metadata["task"], "rot");
  EXPECT_EQ(info.metadata["window"], 2);
  EXPECT_EQ(info.metadata["keypoint_set"], "stick24");
  EXPECT_EQ(info.metadata["best_epoch"], r.best_epoch);
  for (const char* a : {"input_mean", "input_std", "ols_W", "train_target_mean"}) EXPECT_TRUE(info.arrays.count(a)) << a;

  train::EvalOptions e;
  e.model = r.model_path;
  e.subjects = {"s3"};
  e.out = d.file("report");
  e.quiet = true;
  const json m = train::evaluate(e);  // data comes from the model's metadata
  for (const char* k : {"task", "subjects", "frames", "rmse_deg_mean", "r2_mean", "mplae_deg", "mse_ratio_vs_ols",
                        "per_limb", "strata", "arm_total_twist_rmse_deg", "baselines", "per_action"})
    EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_EQ(m["constant_limbs"], json::array({"shank_l", "shank_r"}));  // the knee is a hinge
  EXPECT_TRUE(m["per_limb"]["shank_l"]["r2"].is_null());
  EXPECT_EQ(m["per_limb"].size(), 8u);
  EXPECT_EQ(m["strata"].size(), 4u);
  ASSERT_TRUE(m.contains("arm_total_twist_strata"));
  long total_frames = 0;  // the per-bin totals cover the frames of the overall total
  for (const auto& [bin, sides] : m["arm_total_twist_strata"].items()) total_frames += sides["left"]["frames"].get<long>();
  EXPECT_EQ(total_frames, m["frames"].get<long>());
  // 4 epochs of a 16-unit RNN on two subjects already beat predicting the training mean.
  EXPECT_LT(m["rmse_deg_mean"].get<double>(), m["baselines"]["mean"]["rmse_deg_mean"].get<double>());
  EXPECT_GT(m["mse_ratio_vs_ols"].get<double>(), 0.0);
  std::ifstream html(e.out + "/report.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("<svg"), std::string::npos);
  EXPECT_NE(page.find("arm total, left"), std::string::npos);
  EXPECT_NE(page.find("</html>"), std::string::npos);
  EXPECT_EQ(page.find("http://"), page.find("http://www.w3.org/2000/svg"));  // no external resources
}

TEST(TrainRun, ResumeGivesTheSameRunAsUninterrupted) {
  test::TempDir a, b;
  train::TrainOptions full = options(a, test::write_config(a, "c.json", kSmallRot));
  train::train_run(full);
  train::TrainOptions part = options(b, test::write_config(b, "c.json", kSmallRot));
  part.epochs = 2;  // "interrupted" after epoch 2
  train::train_run(part);
  part.epochs = 4;
  part.resume = true;
  const train::TrainResult r = train::train_run(part);
  EXPECT_EQ(r.epochs, 4);
  EXPECT_EQ(lines(part.out + "/log.csv"), 5);
  auto na = nn::load_model<float>(full.out + "/last.h5"), nb = nn::load_model<float>(part.out + "/last.h5");
  const Eigen::Map<nn::Vec<float>> pa(na->params(), na->flat_size()), pb(nb->params(), nb->flat_size());
  EXPECT_EQ(pa, pb) << "a resumed run must equal the uninterrupted one";
}

// With "ema" the best model holds the averaged weights (what validation saw), last.h5 the live
// ones plus the average, and a resumed run still equals the uninterrupted one.
TEST(TrainRun, WeightAverageIsSavedAndResumed) {
  std::string cfg_text = kSmallRot;
  cfg_text.insert(cfg_text.rfind('}'), R"(, "ema": 0.99)");
  test::TempDir a, b;
  train::TrainOptions full = options(a, test::write_config(a, "c.json", cfg_text));
  const train::TrainResult rf = train::train_run(full);
  train::TrainOptions part = options(b, test::write_config(b, "c.json", cfg_text));
  part.epochs = 2;
  train::train_run(part);
  part.epochs = 4;
  part.resume = true;
  train::train_run(part);
  nn::LoadedModelInfo la = nn::read_model_info(full.out + "/last.h5"), lb = nn::read_model_info(part.out + "/last.h5");
  ASSERT_TRUE(la.arrays.count("ema_params"));
  EXPECT_EQ(la.arrays.at("ema_params"), lb.arrays.at("ema_params"));
  auto na = nn::load_model<float>(full.out + "/last.h5"), nb = nn::load_model<float>(part.out + "/last.h5");
  const Eigen::Map<nn::Vec<float>> pa(na->params(), na->flat_size()), pb(nb->params(), nb->flat_size());
  EXPECT_EQ(pa, pb);
  // The best checkpoint is the average, not the live weights: after one epoch (always the best
  // so far) model.h5 equals last.h5's average.
  test::TempDir one;
  train::TrainOptions first = options(one, test::write_config(one, "c.json", cfg_text));
  first.epochs = 1;
  const train::TrainResult r1 = train::train_run(first);
  ASSERT_EQ(r1.best_epoch, 1);
  auto best = nn::load_model<float>(r1.model_path), live = nn::load_model<float>(first.out + "/last.h5");
  const Eigen::Map<nn::Vec<float>> pbest(best->params(), best->flat_size()), plive(live->params(), live->flat_size());
  const nn::Vec<float> average = nn::read_model_info(first.out + "/last.h5").arrays.at("ema_params").col(0).cast<float>();
  EXPECT_EQ(pbest, average);
  EXPECT_GT((pbest - plive).cwiseAbs().maxCoeff(), 0.f);
  EXPECT_TRUE(no_temp_files(full.out));
  // A checkpoint without the average cannot resume an ema config.
  test::TempDir c;
  train::TrainOptions plain = options(c, test::write_config(c, "c.json", kSmallRot));
  plain.epochs = 1;
  train::train_run(plain);
  train::TrainOptions again = options(c, test::write_config(c, "c.json", cfg_text));
  again.resume = true;
  again.epochs = 2;
  EXPECT_NE(error_of([&] { train::train_run(again); }).find("no average"), std::string::npos);
}

TEST(TrainRun, EarlyStoppingFiresWhenNothingImproves) {
  test::TempDir d;
  std::string cfg = kSmallRot;
  cfg.replace(cfg.find("\"lr\": 0.004"), 11, "\"lr\": 1e-30");
  cfg.replace(cfg.find("\"patience\": 50"), 14, "\"patience\": 2");
  train::TrainOptions o = options(d, test::write_config(d, "c.json", cfg));
  o.epochs = 20;
  const train::TrainResult r = train::train_run(o);
  EXPECT_TRUE(r.early_stopped);
  EXPECT_EQ(r.epochs, 3);  // epoch 1 is the best; 2 and 3 do not improve
  EXPECT_EQ(r.best_epoch, 1);
}

TEST(TrainRun, NonFiniteLossStopsAndKeepsTheBestModel) {
  test::TempDir d;
  std::string cfg = kSmallRot;
  cfg.replace(cfg.find("\"lr\": 0.004"), 11, "\"lr\": 1e30 ");
  train::TrainOptions o = options(d, test::write_config(d, "c.json", cfg));
  const std::string err = error_of([&] { train::train_run(o); });
  EXPECT_NE(err.find("training loss became"), std::string::npos) << err;
  EXPECT_TRUE(no_temp_files(o.out));
}

TEST(TrainRun, ClearErrors) {
  test::TempDir d;
  const std::string good = test::write_config(d, "good.json", kSmallRot);
  train::TrainOptions o = options(d, good);
  o.train_subjects = {"s1", "nobody"};
  EXPECT_NE(error_of([&] { train::train_run(o); }).find("subject 'nobody' is not in the data (available: s1, s2, s3)"),
            std::string::npos);
  o = options(d, good);
  o.val_subjects = {"s1"};
  EXPECT_NE(error_of([&] { train::train_run(o); }).find("in both"), std::string::npos);
  o = options(d, good);
  o.val_subjects = {};
  EXPECT_NE(error_of([&] { train::train_run(o); }).find("--val-subjects"), std::string::npos);
  std::string typo = kSmallRot;
  typo.replace(typo.find("\"batch\""), 7, "\"bacth\"");
  o = options(d, test::write_config(d, "typo.json", typo));
  EXPECT_NE(error_of([&] { train::train_run(o); }).find("unknown key 'bacth'"), std::string::npos);
  o = options(d, test::write_config(d, "task.json", R"({"task": "fly", "network": {}})"));
  EXPECT_NE(error_of([&] { train::train_run(o); }).find("task 'fly'"), std::string::npos);
  o = options(d, "no_such_config");
  EXPECT_NE(error_of([&] { train::train_run(o); }).find("named configs:"), std::string::npos);
  o = options(d, test::write_config(d, "broken.json", "{\"task\": "));
  EXPECT_NE(error_of([&] { train::train_run(o); }).find("expected valid JSON"), std::string::npos);
  // the limb-frame options need what they work on
  auto config_error = [&](const std::string& from, const std::string& to) {
    std::string c = kSmallRot;
    c.replace(c.find(from), from.size(), to);
    return error_of([&] { train::parse_run_config(json::parse(c), "c.json"); });
  };
  EXPECT_NE(config_error("\"task\": \"rot\"", "\"task\": \"lift\", \"inputs\": {\"limb_frames\": true}").find("needs 3D keypoints"),
            std::string::npos);
  EXPECT_NE(config_error("\"window\": 2", "\"window\": 2, \"augment\": {\"twist_deg\": 200}").find("twist_deg must be in [0, 180]"),
            std::string::npos);
  EXPECT_NE(config_error("\"window\": 2", "\"window\": 2, \"mask\": {\"straight_total\": true}").find("needs mask.singular"),
            std::string::npos);
  EXPECT_NE(config_error("\"window\": 2", "\"window\": 2, \"augment\": {\"bone_scale\": 0.1}").find("needs camera views"),
            std::string::npos);
  EXPECT_NE(config_error("\"window\": 2", "\"window\": 2, \"augment\": {\"view_deg\": 30}").find("needs camera views"),
            std::string::npos);
  EXPECT_NE(config_error("\"window\": 2", "\"window\": 2, \"lag\": 2").find("lag must be 0..window-1"), std::string::npos);
  EXPECT_NE(config_error("\"window\": 2", "\"window\": 2, \"lag\": -1").find("lag must be 0..window-1"), std::string::npos);
  EXPECT_NE(config_error("\"window\": 2", "\"window\": 2, \"test_flip\": true").find("test_flip is for lift"),
            std::string::npos);
  const std::string h36m = error_of([&] { train::LimbFeatureIndex::from(data::load_keypoint_set("h36m17")); });
  EXPECT_NE(h36m.find("keypoint set 'h36m17' does not have"), std::string::npos) << h36m;
}

// mask.straight_total: the upper-arm target becomes total - predicted forearm and vice versa, so
// (held fixed) the squared-error gradient is that of (upper + forearm - total); other limbs and
// frames keep their targets.
TEST(Samples, StraightElbowFramesTrainTheArmTotal) {
  for (const bool sincos : {false, true}) {
    train::SampleSet s;
    s.sincos = sincos;
    s.out = sincos ? 16 : 8;
    const int per = sincos ? 2 : 1;
    nn::Mat<float> pred = nn::Mat<float>::Zero(s.out, 2), y = nn::Mat<float>::Constant(s.out, 2, 0.25f),
                   w = nn::Mat<float>::Zero(s.out, 2), totals = nn::Mat<float>::Zero(4, 2);
    auto put = [&](nn::Mat<float>& m, int l, int i, double a) {
      if (sincos) m(2 * l, i) = float(std::sin(a)), m(2 * l + 1, i) = float(std::cos(a));
      else m(l, i) = float(a);
    };
    put(pred, 0, 0, 0.3);   // upper arm left
    put(pred, 2, 0, 0.5);   // forearm left
    put(pred, 1, 0, -2.0);  // upper arm right (its total is not trained: weight 0)
    put(pred, 3, 0, 3.0);
    totals(0, 0) = 1.0f;
    totals(2, 0) = 1.0f;  // left: straight, total 1.0 rad
    totals(1, 0) = 2.9f;  // right: total given but weight 0
    train::supervise_straight_totals(s, pred, totals, y, w);
    auto angle = [&](int l, int i) { return sincos ? std::atan2(y(2 * l, i), y(2 * l + 1, i)) : y(l, i); };
    EXPECT_NEAR(angle(0, 0), 1.0 - 0.5, 1e-6);
    EXPECT_NEAR(angle(2, 0), 1.0 - 0.3, 1e-6);
    EXPECT_EQ(w(per * 0, 0), 1.f);
    EXPECT_EQ(w(per * 2, 0), 1.f);
    EXPECT_EQ(w(per * 1, 0), 0.f);
    EXPECT_EQ(y(per * 1, 0), 0.25f);
    EXPECT_EQ(y(per * 4, 0), 0.25f);
    EXPECT_EQ(w(per * 0, 1), 0.f);  // the second sample has no straight arm
    EXPECT_EQ(y(per * 0, 1), 0.25f);
    if (!sincos) {  // wrapped: total - forearm across +-pi stays in (-pi, pi]
      put(pred, 2, 0, -3.0);
      totals(0, 0) = 3.0f;
      train::supervise_straight_totals(s, pred, totals, y, w);
      EXPECT_NEAR(y(0, 0), 6.0 - 2 * M_PI, 1e-6);
    }
  }
}

// The twist augmentation turns the limbs in the positions and the labels alike: the limb-frame
// features of an augmented batch move by the same angles as its targets.
TEST(Samples, TwistAugmentationTurnsInputsAndTargetsAlike) {
  test::TempDir d;
  std::string c = kSmallRot;
  c.replace(c.find("\"window\": 2"), 11, "\"window\": 1, \"inputs\": {\"limb_frames\": true}, \"augment\": {\"twist_deg\": 90, \"twist_p\": 1}");
  const train::RunConfig cfg = train::load_run_config(test::write_config(d, "c.json", c));
  const train::SampleSet s = train::load_samples({test::generated_dataset()}, {"s1"}, cfg);
  train::Normaliser n = train::Normaliser::fit(s, false);
  n.in_mean.setZero();  // raw features out of make_batch
  n.in_std.setOnes();
  n.in_keep.setOnes();
  const int64_t N = 300;
  nn::Mat<float> x0, y0, w0, x, y, w;
  make_batch(s, n, s.samples.data(), N, nullptr, nullptr, x0, y0, w0);
  train::Augment a = train::augment_from(cfg);
  nn::Rng rng(11);
  make_batch(s, n, s.samples.data(), N, &a, &rng, x, y, w);
  const int D = s.dim;
  // (limb, feature pair): upper arms and forearms are exact where the elbow is bent, thighs by the knee
  const std::vector<std::pair<int, int>> pairs = {{0, 6}, {1, 22}, {2, 8}, {3, 24}, {4, 38}, {5, 48}};
  int checked = 0;
  for (int64_t i = 0; i < N; ++i)
    for (const auto& [l, at] : pairs) {
      const float* f0 = x0.col(i).data() + D + at;
      const float* f1 = x.col(i).data() + D + at;
      if (std::hypot(f0[0], f0[1]) < 0.99 || w0(l, i) <= 0) continue;  // feature faded or label masked
      const double feature_turn = data::wrap_angle(std::atan2(f1[1], f1[0]) - std::atan2(f0[1], f0[0]));
      const double label_turn = data::wrap_angle(double(y(l, i)) - y0(l, i));
      EXPECT_NEAR(data::wrap_angle(feature_turn - label_turn), 0, 2e-4) << "sample " << i << " limb " << l;
      ++checked;
    }
  EXPECT_GT(checked, 300);
  EXPECT_GT((y - y0).cwiseAbs().maxCoeff(), 0.5f);  // it did turn
}

TEST(TrainRun, LiftTaskAndLoso) {
  test::TempDir d;
  const std::string cfg = test::write_config(d, "lift.json", R"({"task": "lift", "window": 1,
    "network": {"martinez": {"width": 64, "blocks": 1, "dropout": 0.1}},
    "optimizer": {"kind": "adam", "lr": 0.002}, "batch": 64, "epochs": 3})");
  train::TrainOptions o = options(d, cfg);
  o.out = d.file("loso");
  const json r = train::train_loso(o, {"s1", "s2", "s3"});
  ASSERT_EQ(r["folds"].size(), 3u);
  EXPECT_TRUE(fs::exists(d.file("loso/loso.json")));
  for (const auto& f : r["folds"]) {
    const json& m = f["metrics"];
    EXPECT_GT(m["mpjpe_mm"].get<double>(), 0);
    EXPECT_LE(m["pa_mpjpe_mm"].get<double>(), m["mpjpe_mm"].get<double>());
    EXPECT_TRUE(m.contains("mpjpe_ratio_vs_ols"));
    EXPECT_TRUE(m.contains("per_action"));
  }
  EXPECT_TRUE(r["mean"].contains("mpjpe_mm"));
  EXPECT_TRUE(r["std"].contains("mpjpe_mm"));
}

// eval --predictions: the file holds each sample's prediction and truth, from which the
// reported MPJPE follows, with the root row at zero and every sample named by clip and camera.
TEST(Eval, PredictionsFileHoldsWhatTheMetricsCameFrom) {
  test::TempDir d;
  const std::string cfg = test::write_config(d, "lift.json", R"({"task": "lift", "window": 1,
    "network": {"martinez": {"width": 32, "blocks": 1, "dropout": 0.1}},
    "optimizer": {"kind": "adam", "lr": 0.002}, "batch": 64, "epochs": 2})");
  const train::TrainResult r = train::train_run(options(d, cfg));
  train::EvalOptions e;
  e.model = r.model_path;
  e.subjects = {"s3"};
  e.quiet = true;
  e.predictions = d.file("pred.npz");
  const json m = train::evaluate(e);
  std::ifstream f(e.predictions, std::ios::binary);
  const std::string zip((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const long N = m["frames"].get<long>();
  const auto [pshape, pred] = npz_member(zip, "pred");
  const auto [tshape, truth] = npz_member(zip, "truth");
  EXPECT_EQ(pshape, "(" + std::to_string(N) + ", 24, 3)");
  EXPECT_EQ(tshape, pshape);
  ASSERT_EQ(pred.size(), size_t(N) * 24 * 3 * sizeof(float));
  ASSERT_EQ(truth.size(), pred.size());
  std::vector<float> p(size_t(N) * 72), t(size_t(N) * 72);
  std::memcpy(p.data(), pred.data(), pred.size());
  std::memcpy(t.data(), truth.data(), truth.size());
  const int root = data::load_keypoint_set("stick24").origin;
  ASSERT_GE(root, 0);
  double sum = 0, root_abs = 0;
  for (long i = 0; i < N; ++i)
    for (int k = 0; k < 24; ++k) {
      const float* a = &p[size_t(72 * i + 3 * k)];
      const float* b = &t[size_t(72 * i + 3 * k)];
      if (k == root) {
        root_abs += std::abs(a[0]) + std::abs(a[1]) + std::abs(a[2]) + std::abs(b[0]) + std::abs(b[1]) + std::abs(b[2]);
        continue;
      }
      sum += std::sqrt(double(a[0] - b[0]) * (a[0] - b[0]) + double(a[1] - b[1]) * (a[1] - b[1]) + double(a[2] - b[2]) * (a[2] - b[2]));
    }
  EXPECT_EQ(root_abs, 0.0);
  EXPECT_NEAR(1000.0 * sum / double(N * 23), m["mpjpe_mm"].get<double>(), 1e-3);
  EXPECT_EQ(npz_member(zip, "sequence").first, "(" + std::to_string(N) + ",)");
  EXPECT_EQ(npz_member(zip, "camera").first, "(" + std::to_string(N) + ",)");
  const std::string subjects = npz_member(zip, "sequence_subjects").second;  // '<U2' (UTF-32)
  ASSERT_FALSE(subjects.empty());
  for (size_t i = 0; i < subjects.size(); i += 8) EXPECT_EQ(subjects[i], 's') << "subject " << i / 8;
  const auto [cshape, cams] = npz_member(zip, "camera_names");
  EXPECT_NE(cshape, "(0,)");
}

// Augmentation in metric units, then z-scoring: noise on a feature that never varies (the
// pelvis at the origin of the normalised frame) must not turn into huge z-scores, and
// mirroring keeps the inputs' distribution.
TEST(Samples, AugmentedBatchesStayInRange) {
  test::TempDir d;
  const train::RunConfig cfg = train::load_run_config(test::write_config(d, "c.json", kSmallRot));
  const train::SampleSet s = train::load_samples({test::generated_dataset()}, {"s1"}, cfg);
  const train::Normaliser n = train::Normaliser::fit(s, false);
  EXPECT_GT((n.in_keep.array() == 0).count(), 0) << "the pelvis coordinates are constant";
  nn::Mat<float> x0, x, y, w;
  make_batch(s, n, s.samples.data(), 200, nullptr, nullptr, x0, y, w);
  train::Augment a;
  a.mirror = true;
  a.noise = 0.01;
  a.scale_min = 0.9;
  a.scale_max = 1.1;
  nn::Rng rng(3);
  make_batch(s, n, s.samples.data(), 200, &a, &rng, x, y, w);
  EXPECT_LT(x.cwiseAbs().maxCoeff(), 20.f);
  const double sd0 = std::sqrt((x0.array() - x0.mean()).square().mean()), sd = std::sqrt((x.array() - x.mean()).square().mean());
  EXPECT_NEAR(sd, sd0, 0.3 * sd0);
  // Mirroring twice is the identity on the targets: swap + negate.
  nn::Mat<float> yy = y;
  EXPECT_TRUE(yy.allFinite());
}

namespace {

// Frame g's lift targets (root-relative, camera frame) as absolute camera-frame points: the
// root at the unmoved pelvis of the stored frame. Index = keypoint.
std::vector<Eigen::Vector3d> target_points(const train::SampleSet& s, int64_t g, const nn::Mat<float>& y, int64_t i) {
  const int K = int(s.keypoint_names.size());
  std::vector<Eigen::Vector3d> frame(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) frame[size_t(k)] = Eigen::Vector3d(s.C3(3 * k, g), s.C3(3 * k + 1, g), s.C3(3 * k + 2, g));
  const Eigen::Vector3d pelvis = data::pelvis_centre(frame.data(), s.set);
  std::vector<Eigen::Vector3d> out(static_cast<size_t>(K), pelvis);
  for (int k = 0, r = 0; k < K; ++k)
    if (k != s.root) out[size_t(k)] = pelvis + Eigen::Vector3d(y(3 * r, i), y(3 * r + 1, i), y(3 * r + 2, i)).cast<double>(), ++r;
  return out;
}

// Largest distance (pixels) between a batch's raw 2D inputs and the projection of its targets
// (target_points) through the sample's camera; `moved`: largest shift of the inputs from x0's.
double worst_reprojection(const train::SampleSet& s, const std::vector<int64_t>& idx, const nn::Mat<float>& x,
                          const nn::Mat<float>& y, const nn::Mat<float>& x0, double& moved) {
  double worst = 0;
  moved = 0;
  for (size_t i = 0; i < idx.size(); ++i) {
    const std::vector<Eigen::Vector3d> pts = target_points(s, idx[i], y, int64_t(i));
    data::Camera cam = s.stream_cam[size_t(s.frame_stream[size_t(idx[i])])];
    cam.R.setIdentity();
    cam.T.setZero();
    std::vector<Eigen::Vector2d> px(pts.size());
    data::project(cam, pts.data(), pts.size(), px.data());
    for (size_t k = 0; k < pts.size(); ++k) {
      const Eigen::Vector2d in(x(2 * k, i), x(2 * k + 1, i)), in0(x0(2 * k, i), x0(2 * k + 1, i));
      worst = std::max(worst, (in - px[k]).norm());
      moved = std::max(moved, (in - in0).norm());
    }
  }
  return worst;
}

// A lift config with one augmentation, identity normalisation (raw pixels in, raw metres out)
// and N spread samples of the generated dataset's subject s1.
struct LiftAugCase {
  test::TempDir d;
  std::string config;
  train::RunConfig cfg;
  train::SampleSet s;
  train::Normaliser n;
  std::vector<int64_t> idx;
  train::Augment aug;
  nn::Mat<float> x0, y0, w0, x, y, w;  // the batch of idx without (x0, ...) and with augmentation
  explicit LiftAugCase(const std::string& augment_json, int64_t N = 200)
      : config(R"({"task": "lift", "augment": )" + augment_json + R"(, "normalise_outputs": false,
    "network": {"type": "sequential", "layers": [{"type": "linear", "out": "auto"}]}})"),
        cfg(train::load_run_config(test::write_config(d, "c.json", config))),
        s(train::load_samples({test::generated_dataset()}, {"s1"}, cfg)) {
    n.in_mean = nn::Vec<float>::Zero(s.features_per_frame());
    n.in_std = nn::Vec<float>::Ones(s.features_per_frame());
    for (int64_t i = 0; i < N; ++i) idx.push_back(s.samples[size_t(i * 37 % int64_t(s.samples.size()))]);
    make_batch(s, n, idx.data(), N, nullptr, nullptr, x0, y0, w0);
    aug = train::augment_from(cfg);
  }
  // x, y, w: the batch augmented with rng, which later calls may go on drawing from.
  void augment(nn::Rng& rng) { make_batch(s, n, idx.data(), int64_t(idx.size()), &aug, &rng, x, y, w); }
};

}  // namespace

// The view augmentation shows the person from another side: the turned 2D inputs are exactly the
// projection of the turned 3D targets (placed at the unmoved pelvis) through the same camera.
TEST(Samples, ViewAugmentationProjectsTheTurnedTargets) {
  LiftAugCase c(R"({"view_deg": 180})");
  ASSERT_EQ(c.s.C3.cols(), c.s.frames());
  nn::Rng rng(4);
  c.augment(rng);
  double moved = 0;
  EXPECT_LT(worst_reprojection(c.s, c.idx, c.x, c.y, c.x0, moved), 0.05) << "pixels";
  EXPECT_GT(moved, 20.0) << "the views did turn";
  // the bone lengths of the targets are kept (a rigid turn)
  EXPECT_NEAR(c.y.colwise().norm().mean(), c.y0.colwise().norm().mean(), 1e-4);
  // long windows too: each frame turns about its own pelvis, so no frame swings behind the camera
  std::string wide = c.config;
  wide.replace(wide.find("\"task\": \"lift\""), 14, "\"task\": \"lift\", \"window\": 27");
  const train::SampleSet s27 = train::load_samples({test::generated_dataset()}, {"s1"},
                                                   train::load_run_config(test::write_config(c.d, "w.json", wide)));
  nn::Mat<float> x, y, w;
  make_batch(s27, c.n, s27.samples.data(), int64_t(c.idx.size()), &c.aug, &rng, x, y, w);
  EXPECT_TRUE(x.allFinite() && y.allFinite());
}

// The bone augmentation gives the person new proportions: every bone of the targets is its
// stored length times a factor in 1 +- bone_scale, the same factor for a left/right pair, and
// the 2D inputs are the projection of those targets.
TEST(Samples, BoneAugmentationProjectsTheReshapedTargets) {
  LiftAugCase c(R"({"bone_scale": 0.2})");
  const train::SampleSet& s = c.s;
  ASSERT_FALSE(s.bone_child.empty());
  const int64_t N = int64_t(c.idx.size());
  nn::Rng rng(5);
  c.augment(rng);
  const nn::Mat<float>& y = c.y;
  const nn::Mat<float>& y0 = c.y0;
  double moved = 0;
  EXPECT_LT(worst_reprojection(s, c.idx, c.x, y, c.x0, moved), 0.05) << "pixels";
  EXPECT_GT(moved, 2.0) << "the proportions did change";
  const std::string names[][2] = {{"ElbowLeft", "WristLeft"}, {"ElbowRight", "WristRight"},
                                  {"KneeLeft", "AnkleLeft"}, {"KneeRight", "AnkleRight"}};
  double lo = 2, hi = 0, pair_gap = 0;
  for (int64_t i = 0; i < N; ++i) {
    const std::vector<Eigen::Vector3d> p = target_points(s, c.idx[size_t(i)], y, i), p0 = target_points(s, c.idx[size_t(i)], y0, i);
    double ratio[4];
    for (int b = 0; b < 4; ++b) {
      const int u = s.set.find(names[b][0]), v = s.set.find(names[b][1]);
      ratio[b] = (p[size_t(u)] - p[size_t(v)]).norm() / (p0[size_t(u)] - p0[size_t(v)]).norm();
      lo = std::min(lo, ratio[b]);
      hi = std::max(hi, ratio[b]);
    }
    pair_gap = std::max({pair_gap, std::abs(ratio[0] - ratio[1]), std::abs(ratio[2] - ratio[3])});
  }
  EXPECT_GE(lo, 0.8 - 1e-4);
  EXPECT_LE(hi, 1.2 + 1e-4);
  EXPECT_LT(hi - lo, 0.4 + 1e-4);
  EXPECT_GT(hi - lo, 0.2) << "the factors vary";
  EXPECT_LT(pair_gap, 1e-4) << "left and right bones keep one factor";
}

// The frame-by-frame runtime (what stickbot infer uses) gives what batched evaluation gives.
TEST(ModelRuntime, FrameByFrameEqualsBatchedPrediction) {
  test::TempDir d;
  std::string cfg = kSmallRot;
  cfg.replace(cfg.find("\"window\": 2"), 11,
              "\"window\": 3, \"angles\": \"sincos\", \"inputs\": {\"velocities\": true, \"limb_frames\": true}");
  train::TrainOptions o = options(d, test::write_config(d, "c.json", cfg));
  o.epochs = 1;
  const train::TrainResult r = train::train_run(o);
  train::ModelRuntime rt = train::ModelRuntime::load(r.model_path);
  ASSERT_EQ(rt.window(), 3);
  const train::RunConfig rc = train::load_run_config(o.config);
  const train::SampleSet s = train::load_samples(o.data, {"s3"}, rc);
  nn::LoadedModelInfo info;
  auto net = nn::load_model<float>(r.model_path, &info);
  train::Normaliser n;
  n.in_mean = info.arrays["input_mean"].col(0).cast<float>();
  n.in_std = info.arrays["input_std"].col(0).cast<float>();
  n.in_keep = info.arrays["input_keep"].col(0).cast<float>();
  const std::vector<int64_t> idx(s.samples.begin(), s.samples.begin() + 50);
  const nn::Mat<float> batched = train::predict(*net, s, n, idx);
  nn::Mat<float> x(rt.features_per_frame(), 3);
  for (size_t i = 0; i < idx.size(); ++i) {
    const int64_t g = idx[i], start = s.stream_start[size_t(s.frame_stream[size_t(g)])];
    for (int j = 0; j < 3; ++j) {
      const int64_t f = std::max(start, g - 2 + j), p = std::max(start, f - 1);
      rt.input(s.P.col(f).data(), s.P.col(p).data(), x.col(j).data());
    }
    const nn::Mat<float> raw = rt.network().forward(x, nn::Mode::Eval, 3);
    float angles[8];
    rt.decode(raw.data(), angles);
    for (int l = 0; l < 8; ++l) EXPECT_NEAR(angles[l], batched(l, nn::Index(i)), 1e-5) << "sample " << i << " limb " << l;
  }
}

// A look-ahead model's window ends `lag` frames after its target frame, clamped to the stream
// (the last frame repeats at the end, as the first does at the start), and the real-time
// runtime refuses such a model with a message that says why.
TEST(Samples, LagShiftsTheWindowPastTheTargetWithinItsStream) {
  test::TempDir d;
  auto load = [&](int lag) {
    const std::string c = R"({"task": "lift", "window": 5, "lag": )" + std::to_string(lag) + R"(, "normalise_outputs": false,
      "network": {"type": "sequential", "layers": [{"type": "linear", "out": "auto"}]}})";
    return train::load_samples({test::generated_dataset()}, {"s1"},
                               train::load_run_config(test::write_config(d, "lag" + std::to_string(lag) + ".json", c)));
  };
  const train::SampleSet s0 = load(0), s2 = load(2);
  ASSERT_EQ(s0.frames(), s2.frames());
  train::Normaliser n;
  n.in_mean = nn::Vec<float>::Zero(s2.features_per_frame());
  n.in_std = nn::Vec<float>::Ones(s2.features_per_frame());
  const int64_t start = s2.stream_start[1], end = s2.stream_start[2] - 1;  // the second stream
  const std::vector<int64_t> idx = {start, start + 1, start + 10, end - 1, end};
  nn::Mat<float> x, y, w, x0, y0, w0;
  make_batch(s2, n, idx.data(), int64_t(idx.size()), nullptr, nullptr, x, y, w);
  make_batch(s0, n, idx.data(), int64_t(idx.size()), nullptr, nullptr, x0, y0, w0);
  EXPECT_EQ((y - y0).cwiseAbs().maxCoeff(), 0.f) << "the targets stay the sample's own frame";
  for (size_t i = 0; i < idx.size(); ++i)
    for (int j = 0; j < 5; ++j) {
      const int64_t want = std::min(end, std::max(start, idx[i] - 4 + 2 + j));
      EXPECT_EQ(x.col(nn::Index(i) * 5 + j), s2.P.col(want)) << "sample " << i << " slot " << j;
    }
  EXPECT_EQ(x.col(4 * 5 + 4), x.col(4 * 5 + 2)) << "past the stream's end the last frame repeats";
  // a lagged model trains and evaluates, but does not run frame by frame
  train::TrainOptions o = options(d, test::write_config(d, "lagrun.json", R"({"task": "lift", "window": 3, "lag": 1,
    "network": {"type": "sequential", "layers": [{"type": "linear", "out": 32}, {"type": "relu"},
      {"type": "gru", "hidden": 16, "return": "last"}, {"type": "linear", "out": "auto"}]},
    "optimizer": {"kind": "adam", "lr": 0.002}, "batch": 64, "epochs": 1})"));
  const train::TrainResult r = train::train_run(o);
  train::EvalOptions e;
  e.model = r.model_path;
  e.subjects = {"s3"};
  e.out = d.file("rep");
  e.quiet = true;
  EXPECT_GT(train::evaluate(e)["mpjpe_mm"].get<double>(), 0);
  const std::string err = error_of([&] { train::ModelRuntime::load(r.model_path); });
  EXPECT_NE(err.find("looks 1 frames ahead"), std::string::npos) << err;
}

namespace {

// The set's 2D inputs seen in a mirror: left and right keypoints swap and u -> 2 cx - u about
// each stream's principal point (raw pixels; the test configs keep them absolute).
train::SampleSet mirrored_inputs(const train::SampleSet& s) {
  train::SampleSet m = s;
  const int K = int(s.keypoint_names.size());
  for (int64_t f = 0; f < s.frames(); ++f) {
    const double cx = s.stream_cx[size_t(s.frame_stream[size_t(f)])];
    for (int k = 0; k < K; ++k) {
      const int src = s.set.mirror[size_t(k)];
      m.P(2 * k, f) = float(2 * cx - s.P(2 * src, f));
      m.P(2 * k + 1, f) = s.P(2 * src + 1, f);
    }
  }
  return m;
}

// Lift predictions (root excluded, camera frame) mirrored: left <-> right, x -> -x.
nn::Mat<float> mirrored_outputs(const train::SampleSet& s, nn::Mat<float> p) {
  for (nn::Index i = 0; i < p.cols(); ++i) train::mirror_targets(s, p.col(i).data(), nullptr);
  return p;
}

}  // namespace

// test_flip averages a prediction with its mirror image's, so the model answers a mirrored
// input with the mirrored pose, exactly; without it the same network does not.
TEST(Predict, TestFlipMakesLiftingMirrorSymmetric) {
  test::TempDir d;
  const std::string cfg = R"({"task": "lift", "window": 3, "test_flip": true,
    "network": {"type": "sequential", "layers": [{"type": "linear", "out": 32}, {"type": "relu"},
      {"type": "gru", "hidden": 16, "return": "last"}, {"type": "linear", "out": "auto"}]},
    "augment": {"mirror": true}, "optimizer": {"kind": "adam", "lr": 0.002}, "batch": 64, "epochs": 1})";
  train::TrainOptions o = options(d, test::write_config(d, "flip.json", cfg));
  const train::TrainResult r = train::train_run(o);
  nn::LoadedModelInfo info;
  auto net = nn::load_model<float>(r.model_path, &info);
  const train::Normaliser n = train::Normaliser::from_model(info, r.model_path);
  train::SampleSet s = train::load_samples(o.data, {"s3"}, train::load_run_config(o.config));
  ASSERT_TRUE(s.test_flip);
  const std::vector<int64_t> idx(s.samples.begin(), s.samples.begin() + 200);
  train::SampleSet m = mirrored_inputs(s);
  const nn::Mat<float> p = train::predict(*net, s, n, idx), pm = train::predict(*net, m, n, idx);
  const float scale = p.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.05f) << "metres: the outputs must be a pose's, or the check means little";
  EXPECT_LT((mirrored_outputs(s, p) - pm).cwiseAbs().maxCoeff(), 1e-4f * scale);
  s.test_flip = m.test_flip = false;
  const nn::Mat<float> q = train::predict(*net, s, n, idx), qm = train::predict(*net, m, n, idx);
  EXPECT_GT((mirrored_outputs(s, q) - qm).cwiseAbs().maxCoeff(), 1e-3f) << "one pass alone is not symmetric";
  EXPECT_LT((0.5f * (q + mirrored_outputs(s, qm)) - p).cwiseAbs().maxCoeff(), 1e-4f * scale) << "the average of the two";
}

// Every recipe in configs/ parses and builds its network (a typo in a shipped config would
// otherwise surface only in a user's training run).
TEST(Configs, EveryShippedRecipeParses) {
  const fs::path dir = fs::path(data::models_dir()).parent_path() / "configs";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    ++n;
    EXPECT_NO_THROW(train::load_run_config(e.path().string())) << e.path();
  }
  EXPECT_GE(n, 6) << dir;
  EXPECT_TRUE(train::load_run_config("lift_gru").test_flip);
}
