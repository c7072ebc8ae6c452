// `stickbot demo`: the main job, end to end, on the embedded default data (or a folder of
// recordings): dataset -> STONES-style rotation model and lifting model (training with
// progress bars) -> evaluation reports on a held-out subject -> retargeting of a held-out clip
// to a robot, with the rotation model's predicted limb twists -> trajectory files and retarget
// metrics -> rendering (side-by-side MP4 + contact sheet of the human and the robot, the lifting
// model's prediction over one camera's 2D keypoints) -> a summary on stdout and summary.json.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "cli/commands.h"
#include "data/atomic_file.h"
#include "data/build.h"
#include "data/dataset.h"
#include "data/keypoint_set.h"
#include "data/motion_generator.h"
#include "infer/render/render.h"
#include "infer/retarget/human_from_dataset.h"
#include "infer/retarget/metrics.h"
#include "infer/retarget/retargeter.h"
#include "infer/retarget/trajectory_io.h"
#include "infer/robot/robot_library.h"
#include "nn/gemm.h"
#include "nn/model_io.h"
#include "train/evaluate.h"
#include "train/config.h"
#include "train/predict.h"
#include "train/run.h"
#include "train/samples.h"

namespace stickbot::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct DemoOptions {
  std::string out = "demo";
  std::string data;             // folder of recordings; empty = generated
  std::string robot = "g1_29dof";
  std::string rot_config = "stones_fast", lift_config = "martinez_fast";
  int epochs = 0;               // > 0 overrides both configs
  bool quick = false;           // tiny data and models (tests)
  bool render = true;           // the MP4s and contact sheets
  bool twists = true;           // retarget with the rotation model's predicted twists
  int threads = 0;
  uint64_t seed = 1;
};

using clock_type = std::chrono::steady_clock;

double since(clock_type::time_point t0) { return std::chrono::duration<double>(clock_type::now() - t0).count(); }

// Subjects of a dataset, sorted: the last is held out for testing, the one before validates,
// the rest train.
struct Split {
  std::vector<std::string> train, val, test;
};

Split split_subjects(const std::string& dataset) {
  std::vector<std::string> s = train::dataset_subjects({dataset});
  if (s.size() < 3) throw std::invalid_argument(dataset + ": the demo needs at least 3 subjects (train, validate, test); found " +
                                                std::to_string(s.size()));
  Split sp;
  sp.test = {s.back()};
  sp.val = {s[s.size() - 2]};
  sp.train.assign(s.begin(), s.end() - 2);
  return sp;
}

std::string join(const std::vector<std::string>& v) {
  std::string r;
  for (const auto& x : v) r += (r.empty() ? "" : ",") + x;
  return r;
}

// The held-out clip to retarget: an arm-rich exercise of the test subject if there is one.
std::string pick_sequence(const std::string& dataset, const std::string& subject) {
  std::string first;
  for (const std::string& name : data::list_sequences(dataset)) {
    const data::Sequence q = data::read_sequence(dataset, name, false, false);
    if (q.meta.subject != subject) continue;
    if (first.empty()) first = name;
    for (const char* a : {"wave", "armRaise", "reach", "grabHighR", "throwBasketball"})
      if (q.meta.action == a) return name;
  }
  return first;
}


// A trained model's predictions for every frame of one held-out sequence (2D tasks: one
// camera's stream), in the targets' units: out x frames, NaN columns for frames the sample set
// dropped (non-finite inputs). limb_names / root: of the sample set (rot limb order, lift root).
struct ClipPrediction {
  nn::Mat<float> values;
  std::vector<std::string> limb_names;
  int root = -1;
};

ClipPrediction predict_clip(const std::string& model_path, const std::string& dataset, const std::string& subject,
                            const std::string& sequence, const std::string& camera, int frames) {
  nn::LoadedModelInfo info;
  auto net = nn::load_model<float>(model_path, &info);
  const train::RunConfig cfg = train::parse_run_config(info.metadata.at("config"), model_path + " (stored config)");
  const train::SampleSet s = train::load_samples({dataset}, {subject}, cfg);
  const train::Normaliser norm = train::Normaliser::from_model(info, model_path);
  std::vector<int64_t> idx;
  std::vector<int> at;
  for (const int64_t g : s.samples) {
    if (s.seqs[size_t(s.frame_seq[size_t(g)])].name != sequence) continue;
    if (!camera.empty() && s.stream_camera[size_t(s.frame_stream[size_t(g)])] != camera) continue;
    idx.push_back(g);
    at.push_back(s.frame_index[size_t(g)]);
  }
  if (idx.empty()) throw std::runtime_error(model_path + ": no usable frames of " + sequence + " to predict");
  const nn::Mat<float> p = train::predict(*net, s, norm, idx);
  ClipPrediction r;
  r.values.setConstant(p.rows(), frames, NAN);
  for (size_t i = 0; i < at.size(); ++i)
    if (at[i] >= 0 && at[i] < frames) r.values.col(at[i]) = p.col(nn::Index(i));
  r.limb_names = s.limb_names;
  r.root = s.root;
  return r;
}

// data/ limb name (upperarm_l) -> the retargeter's twist name (l_upperarm; infer/retarget/human_motion.h).
std::string twist_name(const std::string& limb) {
  const size_t u = limb.rfind('_');
  return u == std::string::npos || u + 2 != limb.size() ? limb : limb.substr(u + 1) + "_" + limb.substr(0, u);
}

// The rotation model's twists as HumanMotion twists (frames it could not predict take the
// nearest predicted frame's values). Returns false (motion untouched) when nothing was predicted.
bool attach_predicted_twists(infer::HumanMotion& motion, const ClipPrediction& rot) {
  const int T = motion.frames, L = int(rot.values.rows());
  if (rot.values.cols() != T || L != int(rot.limb_names.size())) return false;
  std::vector<int> valid;
  for (int t = 0; t < T; ++t)
    if (rot.values.col(t).allFinite()) valid.push_back(t);
  if (valid.empty()) return false;
  motion.twist_names.clear();
  for (const auto& l : rot.limb_names) motion.twist_names.push_back(twist_name(l));
  motion.twists.assign(size_t(T) * L, 0.0);
  size_t v = 0;
  for (int t = 0; t < T; ++t) {
    while (v + 1 < valid.size() && std::abs(valid[v + 1] - t) <= std::abs(valid[v] - t)) ++v;
    for (int i = 0; i < L; ++i) motion.twists[size_t(t) * L + i] = rot.values(i, valid[v]);
  }
  return true;
}

// The motion without the keypoints the predicted twists stand in for: the retargeter takes a
// limb's roll from keypoints when it has them (infer/retarget/human_scaler.h), so the thumbs go
// and the forearm roll comes from the rotation model, as for a stick figure whose thumbs are not
// tracked. Returns the names dropped.
std::vector<std::string> drop_keypoints(infer::HumanMotion& m, const std::vector<std::string>& drop) {
  std::vector<int> keep;
  std::vector<std::string> dropped;
  for (int k = 0; k < m.num_keypoints(); ++k)
    if (std::find(drop.begin(), drop.end(), m.names[size_t(k)]) == drop.end()) keep.push_back(k);
    else dropped.push_back(m.names[size_t(k)]);
  if (dropped.empty()) return dropped;
  std::vector<std::string> names;
  for (int k : keep) names.push_back(m.names[size_t(k)]);
  std::vector<Eigen::Vector3d> pos;
  pos.reserve(size_t(m.frames) * keep.size());
  for (int t = 0; t < m.frames; ++t)
    for (int k : keep) pos.push_back(m.at(t, k));
  m.names = std::move(names);
  m.positions = std::move(pos);
  return dropped;
}

struct RetargetOutput {
  json metrics;
  infer::RobotModel model;
  infer::Trajectory trajectory;
};

RetargetOutput retarget_clip(const DemoOptions& o, const infer::HumanMotion& motion, const std::string& sequence,
                             const std::string& dir) {
  const infer::RobotSpec spec = infer::resolve_robot(o.robot);
  if (spec.map.empty()) throw std::invalid_argument("robot '" + o.robot + "' has no default retargeting map in models/retarget");
  infer::RetargetMap map = infer::load_map_file(spec.map);
  RetargetOutput out;
  out.model = infer::load_urdf_file(spec.urdf, {map.floating_base});
  const infer::RobotModel& model = out.model;
  map.bind(model);
  infer::RetargetOptions ro;
  ro.fps = motion.fps;
  infer::RetargetResult res = infer::retarget_sequence(model, map, motion, ro);
  const infer::Retargeter layout(model, map, motion.names, motion.twist_names, ro.fps);
  json m = infer::compute_metrics(model, layout.tasks(), res.record, res.trajectory, res.seconds);
  m["robot"] = model.name;
  m["sequence"] = sequence;
  m["twists"] = motion.twist_names.empty() ? "none" : "rotation model (predicted)";
  fs::create_directories(dir);
  infer::write_trajectory(dir + "/trajectory_unitree.csv", res.trajectory, infer::TrajectoryFormat::UnitreeCsv);
  infer::write_trajectory(dir + "/trajectory.csv", res.trajectory, infer::TrajectoryFormat::Csv);
  data::write_file_atomic(dir + "/metrics.json", m.dump(2) + "\n");
  m["frames"] = res.trajectory.frames();
  out.metrics = std::move(m);
  out.trajectory = std::move(res.trajectory);
  return out;
}

// The pictures: the held-out clip beside the robot, and the lifting model over one camera.
json render_outputs(const DemoOptions& o, const data::Sequence& seq, const RetargetOutput& rt, const ClipPrediction* lift,
                    const std::string& dir) {
  fs::create_directories(dir);
  const std::string& clip = seq.meta.name;
  const data::KeypointSet set = data::load_keypoint_set(seq.keypoint_set);
  infer::render::RenderOptions ro;
  if (o.quick) ro.width = 640, ro.height = 360;
  ro.progress = true;
  json r = json::object();
  {
    infer::render::HumanFrames human = infer::render::human_frames_from_sequence(seq, set);
    ro.title = clip + " -> " + rt.model.name;
    ro.human_label = "human (held-out " + seq.meta.subject + ")";
    const std::string mp4 = dir + "/side_by_side.mp4", png = dir + "/side_by_side.png";
    std::fprintf(stderr, "demo: rendering %s\n", mp4.c_str());
    const infer::render::RenderSummary s = infer::render::render_side_by_side(human, rt.model, rt.trajectory, ro, mp4, png);
    r["side_by_side"] = {{"mp4", s.video}, {"png", png}, {"frames", s.frames}, {"width", s.width}, {"height", s.height},
                         {"fps", s.fps}, {"codec", s.codec}, {"seconds", s.seconds}};
  }
  if (lift && !seq.cameras.empty()) {
    const data::SequenceCamera& cam = seq.cameras[0];
    const int T = seq.frames, K = seq.K();
    infer::render::LiftingOverlayInput in;
    in.set = set;
    in.camera = cam.camera;
    in.fps = seq.fps;
    in.frames = T;
    in.keypoints2d = cam.keypoints2d;
    in.truth = cam.keypoints3d_cam;
    // The lift targets leave the root out (it is the origin): put it back as (0, 0, 0).
    if (lift->values.rows() != 3 * (K - (lift->root >= 0 ? 1 : 0)) || lift->values.cols() != T)
      throw std::runtime_error("lifting model: " + std::to_string(lift->values.rows()) + " outputs for " +
                               std::to_string(K) + " keypoints");
    in.predicted.assign(size_t(T) * K * 3, NAN);
    for (int t = 0; t < T; ++t) {
      if (!lift->values.col(t).allFinite()) continue;
      for (int k = 0, row = 0; k < K; ++k) {
        float* p = &in.predicted[(size_t(t) * K + k) * 3];
        if (k == lift->root) {
          p[0] = p[1] = p[2] = 0.f;
          continue;
        }
        for (int d = 0; d < 3; ++d) p[d] = lift->values(3 * row + d, t);
        ++row;
      }
    }
    in.label = clip + ", camera " + cam.camera.name;
    ro.title = "lifting model: " + in.label;
    const std::string mp4 = dir + "/lifting_" + cam.camera.name + ".mp4", png = dir + "/lifting_" + cam.camera.name + ".png";
    std::fprintf(stderr, "demo: rendering %s\n", mp4.c_str());
    const infer::render::RenderSummary s = infer::render::render_lifting_overlay(in, ro, mp4, png);
    r["lifting"] = {{"mp4", s.video}, {"png", png}, {"camera", cam.camera.name}, {"frames", s.frames}, {"width", s.width},
                    {"height", s.height}, {"fps", s.fps}, {"codec", s.codec}, {"seconds", s.seconds}};
  }
  return r;
}

double num(const json& j, const char* k) { return j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN; }

void run_demo(const DemoOptions& o) {
  const auto t0 = clock_type::now();
  nn::set_threads(o.threads);
  fs::create_directories(o.out);
  const std::string data_dir = o.out + "/data";
  fs::create_directories(data_dir);

  // 1. Data.
  std::string dataset = data_dir + (o.data.empty() ? "/generated.h5" : "/recordings.h5");
  data::SequenceOptions seq;
  seq.set = data::load_keypoint_set("stick24");
  seq.fps = 30;
  seq.virtual_cameras.count = o.quick ? 2 : 4;
  seq.seed = o.seed;
  if (o.data.empty()) {
    data::GeneratorOptions g;
    g.seed = o.seed;
    if (o.quick) { g.subjects = 3; g.takes = 1; g.reps = 2; }
    seq.map = data::load_map("acclaim");
    std::fprintf(stderr, "demo: generating exercise motion (%d subjects x %zu exercises x %d takes)\n", g.subjects,
                 g.exercises.size(), g.takes);
    data::write_generated_dataset(dataset, g, seq);
  } else {
    data::BuildOptions b;
    b.sequence = seq;
    b.sequence.map = data::load_map(data::default_map_name(data::expand_inputs({o.data})));
    std::fprintf(stderr, "demo: building a dataset from %s\n", o.data.c_str());
    data::build_dataset({o.data}, dataset, b, [](const std::string& w) { std::fprintf(stderr, "demo: %s\n", w.c_str()); });
  }
  const Split sp = split_subjects(dataset);
  std::fprintf(stderr, "demo: train on %s, validate on %s, test on %s\n", join(sp.train).c_str(), join(sp.val).c_str(),
               join(sp.test).c_str());

  // 2. Models.
  json summary = {{"data", dataset}, {"train_subjects", sp.train}, {"val_subjects", sp.val}, {"test_subject", sp.test[0]}};
  auto train_and_eval = [&](const std::string& task, const std::string& config) {
    train::TrainOptions t;
    t.config = config;
    t.data = {dataset};
    t.train_subjects = sp.train;
    t.val_subjects = sp.val;
    t.out = o.out + "/" + task;
    t.seed = o.seed;
    t.epochs = o.epochs > 0 ? o.epochs : (o.quick ? (task == "rot" ? 15 : 6) : 0);
    std::fprintf(stderr, "demo: training the %s model (%s)\n", task.c_str(), config.c_str());
    const train::TrainResult r = train::train_run(t);
    train::EvalOptions e;
    e.model = r.model_path;
    e.data = {dataset};
    e.subjects = sp.test;
    e.out = t.out + "/report";
    e.quiet = true;
    json m = train::evaluate(e);
    m["epochs"] = r.epochs;
    m["train_seconds"] = r.seconds;
    m["report"] = e.out + "/report.html";
    return m;
  };
  const json rot = train_and_eval("rot", o.rot_config);
  const json lift = train_and_eval("lift", o.lift_config);

  // 3. Retargeting of a held-out clip, with the limb twists the rotation model predicts for it.
  const std::string clip = pick_sequence(dataset, sp.test[0]);
  infer::HumanMotion motion = infer::human_motion_from_dataset(dataset, clip);
  const std::string rot_model = o.out + "/rot/model.h5", lift_model = o.out + "/lift/model.h5";
  json twist_info = {{"source", "none"}};
  if (o.twists) {
    const ClipPrediction rp = predict_clip(rot_model, dataset, sp.test[0], clip, "", motion.frames);
    if (attach_predicted_twists(motion, rp)) {
      const std::vector<std::string> dropped = drop_keypoints(motion, {"l_thumb", "r_thumb"});
      twist_info = {{"source", "rotation model"}, {"limbs", motion.twist_names}, {"keypoints_replaced", dropped}};
    }
  }
  std::fprintf(stderr, "demo: retargeting %s to %s (%s twists)\n", clip.c_str(), o.robot.c_str(),
               motion.twist_names.empty() ? "no" : "predicted");
  const RetargetOutput rto = retarget_clip(o, motion, clip, o.out + "/retarget");
  const json& rt = rto.metrics;

  // 4. Pictures.
  json pictures;
  if (o.render) {
    const data::Sequence q = data::read_sequence(dataset, clip, true, false);
    std::optional<ClipPrediction> lp;
    if (!q.cameras.empty()) lp = predict_clip(lift_model, dataset, sp.test[0], clip, q.cameras[0].camera.name, q.frames);
    pictures = render_outputs(o, q, rto, lp ? &*lp : nullptr, o.out + "/render");
  }

  summary["rot"] = {{"rmse_deg_mean", rot["rmse_deg_mean"]}, {"r2_mean", rot["r2_mean"]}, {"mplae_deg", rot["mplae_deg"]},
                    {"mse_ratio_vs_ols", rot["mse_ratio_vs_ols"]}, {"ols_rmse_deg_mean", rot["baselines"]["ols"]["rmse_deg_mean"]},
                    {"report", rot["report"]}, {"model", rot_model}};
  summary["lift"] = {{"mpjpe_mm", lift["mpjpe_mm"]}, {"pa_mpjpe_mm", lift["pa_mpjpe_mm"]},
                     {"mpjpe_ratio_vs_ols", lift["mpjpe_ratio_vs_ols"]}, {"ols_mpjpe_mm", lift["baselines"]["ols"]["mpjpe_mm"]},
                     {"report", lift["report"]}, {"model", lift_model}};
  summary["retarget"] = {{"robot", rt["robot"]}, {"sequence", clip}, {"frames", rt["frames"]},
                         {"keypoint_err_m_mean", rt["keypoint_err_m_mean"]}, {"hand_err_m_mean", rt["hand_err_m_mean"]},
                         {"limit_violations", rt["limit_violations"]}, {"velocity_violations", rt["velocity_violations"]},
                         {"com_inside_support_share", rt.value("com_inside_support_share", json())},
                         {"twists", twist_info},
                         {"trajectory", o.out + "/retarget/trajectory_unitree.csv"}, {"metrics", o.out + "/retarget/metrics.json"}};
  if (o.render) summary["render"] = pictures;
  summary["seconds"] = since(t0);
  data::write_file_atomic(o.out + "/summary.json", summary.dump(2) + "\n");

  std::printf("stickbot demo: %.0f s on %d threads (%s)\n", since(t0), nn::threads(), nn::gemm_backend_name().c_str());
  std::printf("  data      %s — train %s, validate %s, test %s\n", dataset.c_str(), join(sp.train).c_str(), join(sp.val).c_str(),
              sp.test[0].c_str());
  std::printf("  rotation  held-out %s: RMSE %.1f deg (OLS %.1f), R2 %.2f, MPLAE %.1f deg, MSE %.1fx lower than OLS\n",
              sp.test[0].c_str(), num(rot, "rmse_deg_mean"), num(rot["baselines"]["ols"], "rmse_deg_mean"), num(rot, "r2_mean"),
              num(rot, "mplae_deg"), num(rot, "mse_ratio_vs_ols"));
  std::printf("            report %s\n", rot["report"].get<std::string>().c_str());
  std::printf("  lifting   held-out %s: MPJPE %.1f mm, PA-MPJPE %.1f mm (OLS %.1f mm: %.1fx)\n", sp.test[0].c_str(),
              num(lift, "mpjpe_mm"), num(lift, "pa_mpjpe_mm"), num(lift["baselines"]["ols"], "mpjpe_mm"),
              num(lift, "mpjpe_ratio_vs_ols"));
  std::printf("            report %s\n", lift["report"].get<std::string>().c_str());
  std::printf("  retarget  %s -> %s, %d frames: keypoint error %.1f cm, hand %.1f cm, %lld limit / %lld velocity violations\n",
              clip.c_str(), rt["robot"].get<std::string>().c_str(), rt["frames"].get<int>(), 100 * num(rt, "keypoint_err_m_mean"),
              100 * num(rt, "hand_err_m_mean"), rt["limit_violations"].get<long long>(), rt["velocity_violations"].get<long long>());
  std::printf("            trajectory %s/retarget/trajectory_unitree.csv (and .csv), metrics %s/retarget/metrics.json\n",
              o.out.c_str(), o.out.c_str());
  std::printf("            twists %s\n", motion.twist_names.empty() ? "none (keypoints only)" : "predicted by the rotation model");
  for (const char* k : {"side_by_side", "lifting"}) {
    if (!pictures.contains(k)) continue;
    const json& p = pictures[k];
    std::printf("  %-9s %s (%d frames %dx%d, %s), sheet %s\n", k == std::string("lifting") ? "lifting" : "video",
                p["mp4"].get<std::string>().c_str(), p["frames"].get<int>(), p["width"].get<int>(), p["height"].get<int>(),
                p["codec"].get<std::string>().c_str(), p["png"].get<std::string>().c_str());
  }
  std::printf("  summary   %s/summary.json\n", o.out.c_str());
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  auto* cmd = app.add_subcommand("demo", "The main job end to end: data -> models -> held-out evaluation -> robot trajectory -> video");
  cmd->add_option("--out", o->out, "output folder");
  cmd->add_option("--data", o->data, "a folder of recordings (default: generated exercise motion)");
  cmd->add_option("--robot", o->robot, "robot: g1_29dof, g1_23dof, h1, nao, pepper or a URDF");
  cmd->add_option("--rot-config", o->rot_config, "rotation model recipe");
  cmd->add_option("--lift-config", o->lift_config, "lifting model recipe");
  cmd->add_option("--epochs", o->epochs, "override the recipes' epochs")->check(CLI::PositiveNumber);
  cmd->add_flag("!--no-render", o->render, "skip the videos and contact sheets");
  cmd->add_flag("!--no-twists", o->twists, "retarget from the keypoints alone (no predicted twists)");
  cmd->add_flag("--quick", o->quick, "tiny data and few epochs (tests; about 30 s)");
  cmd->add_option("--threads", o->threads, "threads (default: STICKBOT_THREADS or all cores)");
  cmd->add_option("--seed", o->seed, "seed for data and models");
  cmd->callback([o] { run_demo(*o); });
}

}  // namespace stickbot::cli
