// `stickbot demo`: the main job, end to end, on the embedded default data (or a folder of
// recordings): dataset -> STONES-style rotation model and lifting model (training with
// progress bars) -> evaluation reports on a held-out subject -> retargeting of a held-out clip
// to a robot -> trajectory files and retarget metrics -> a summary on stdout.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "cli/commands.h"
#include "data/atomic_file.h"
#include "data/build.h"
#include "data/dataset.h"
#include "data/keypoint_set.h"
#include "data/motion_generator.h"
#include "infer/retarget/human_from_dataset.h"
#include "infer/retarget/metrics.h"
#include "infer/retarget/retargeter.h"
#include "infer/retarget/trajectory_io.h"
#include "infer/robot/robot_library.h"
#include "nn/gemm.h"
#include "train/evaluate.h"
#include "train/predict.h"
#include "train/run.h"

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

json retarget_clip(const DemoOptions& o, const std::string& dataset, const std::string& sequence, const std::string& dir) {
  const infer::RobotSpec spec = infer::resolve_robot(o.robot);
  if (spec.map.empty()) throw std::invalid_argument("robot '" + o.robot + "' has no default retargeting map in models/retarget");
  infer::RetargetMap map = infer::load_map_file(spec.map);
  const infer::RobotModel model = infer::load_urdf_file(spec.urdf, {map.floating_base});
  map.bind(model);
  const infer::HumanMotion motion = infer::human_motion_from_dataset(dataset, sequence);
  infer::RetargetOptions ro;
  ro.fps = motion.fps;
  const infer::RetargetResult res = infer::retarget_sequence(model, map, motion, ro);
  const infer::Retargeter layout(model, map, motion.names, motion.twist_names, ro.fps);
  json m = infer::compute_metrics(model, layout.tasks(), res.record, res.trajectory, res.seconds);
  m["robot"] = model.name;
  m["sequence"] = sequence;
  fs::create_directories(dir);
  infer::write_trajectory(dir + "/trajectory_unitree.csv", res.trajectory, infer::TrajectoryFormat::UnitreeCsv);
  infer::write_trajectory(dir + "/trajectory.csv", res.trajectory, infer::TrajectoryFormat::Csv);
  data::write_file_atomic(dir + "/metrics.json", m.dump(2) + "\n");
  m["frames"] = res.trajectory.frames();
  return m;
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

  // 3. Retargeting of a held-out clip.
  const std::string clip = pick_sequence(dataset, sp.test[0]);
  std::fprintf(stderr, "demo: retargeting %s to %s\n", clip.c_str(), o.robot.c_str());
  const json rt = retarget_clip(o, dataset, clip, o.out + "/retarget");

  summary["rot"] = {{"rmse_deg_mean", rot["rmse_deg_mean"]}, {"r2_mean", rot["r2_mean"]}, {"mplae_deg", rot["mplae_deg"]},
                    {"mse_ratio_vs_ols", rot["mse_ratio_vs_ols"]}, {"ols_rmse_deg_mean", rot["baselines"]["ols"]["rmse_deg_mean"]},
                    {"report", rot["report"]}, {"model", o.out + "/rot/model.h5"}};
  summary["lift"] = {{"mpjpe_mm", lift["mpjpe_mm"]}, {"pa_mpjpe_mm", lift["pa_mpjpe_mm"]},
                     {"mpjpe_ratio_vs_ols", lift["mpjpe_ratio_vs_ols"]}, {"ols_mpjpe_mm", lift["baselines"]["ols"]["mpjpe_mm"]},
                     {"report", lift["report"]}, {"model", o.out + "/lift/model.h5"}};
  summary["retarget"] = {{"robot", rt["robot"]}, {"sequence", clip}, {"frames", rt["frames"]},
                         {"keypoint_err_m_mean", rt["keypoint_err_m_mean"]}, {"hand_err_m_mean", rt["hand_err_m_mean"]},
                         {"limit_violations", rt["limit_violations"]}, {"velocity_violations", rt["velocity_violations"]},
                         {"com_inside_support_share", rt.value("com_inside_support_share", json())},
                         {"trajectory", o.out + "/retarget/trajectory_unitree.csv"}, {"metrics", o.out + "/retarget/metrics.json"}};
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
  std::printf("  summary   %s/summary.json\n", o.out.c_str());
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  auto* cmd = app.add_subcommand("demo", "The main job end to end: data -> models -> held-out evaluation -> robot trajectory");
  cmd->add_option("--out", o->out, "output folder");
  cmd->add_option("--data", o->data, "a folder of recordings (default: generated exercise motion)");
  cmd->add_option("--robot", o->robot, "robot: g1_29dof, g1_23dof, h1, nao, pepper or a URDF");
  cmd->add_option("--rot-config", o->rot_config, "rotation model recipe");
  cmd->add_option("--lift-config", o->lift_config, "lifting model recipe");
  cmd->add_option("--epochs", o->epochs, "override the recipes' epochs")->check(CLI::PositiveNumber);
  cmd->add_flag("--quick", o->quick, "tiny data and few epochs (tests; about 30 s)");
  cmd->add_option("--threads", o->threads, "threads (default: STICKBOT_THREADS or all cores)");
  cmd->add_option("--seed", o->seed, "seed for data and models");
  cmd->callback([o] { run_demo(*o); });
}

}  // namespace stickbot::cli
