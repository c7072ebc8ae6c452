// `stickbot train` and `stickbot eval`: training runs and evaluation reports (train/).
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.h"
#include "nn/gemm.h"
#include "train/evaluate.h"
#include "train/run.h"
#include "train/samples.h"

namespace stickbot::cli {

namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

struct TrainCli {
  train::TrainOptions o;
  std::string train_subjects, val_subjects;
  bool loso = false, json = false;
  int threads = 0;
};

struct EvalCli {
  train::EvalOptions o;
  std::string subjects;
  bool json = false;
  int threads = 0;
};

}  // namespace

void add_train_command(CLI::App& app) {
  auto t = std::make_shared<TrainCli>();
  auto* cmd = app.add_subcommand("train", "Train a model on datasets (stickbot data build) with early stopping");
  cmd->add_option("--config", t->o.config, "recipe: a JSON file or a name in configs/ (stones, martinez, ...)")->required();
  cmd->add_option("--data", t->o.data, "dataset .h5 (repeat to concatenate)")->required();
  cmd->add_option("--train-subjects", t->train_subjects, "comma-separated subjects to train on");
  cmd->add_option("--val-subjects", t->val_subjects, "comma-separated subjects for early stopping");
  cmd->add_option("--out", t->o.out, "run folder: model.h5 (best), last.h5, log.csv")->required();
  cmd->add_option("--seed", t->o.seed, "seed (same seed and threads: the same run)");
  cmd->add_option("--epochs", t->o.epochs, "override the config's epochs")->check(CLI::PositiveNumber);
  cmd->add_option("--max-seconds", t->o.max_seconds, "stop after this much training time");
  cmd->add_flag("--resume", t->o.resume, "continue from OUT/last.h5");
  cmd->add_flag("--loso", t->loso, "leave-one-subject-out over --train-subjects (each fold validates on the next subject)");
  cmd->add_option("--threads", t->threads, "threads (default: STICKBOT_THREADS or all cores)");
  cmd->add_flag("-q,--quiet", t->o.quiet, "no progress on stderr");
  cmd->add_flag("--json", t->json, "a JSON summary on stdout");
  cmd->callback([t] {
    nn::set_threads(t->threads);
    t->o.train_subjects = split_list(t->train_subjects);
    t->o.val_subjects = split_list(t->val_subjects);
    if (t->loso) {
      std::vector<std::string> subjects = t->o.train_subjects;
      for (const auto& v : t->o.val_subjects) subjects.push_back(v);
      if (subjects.empty()) subjects = train::dataset_subjects(t->o.data);
      const nlohmann::json r = train::train_loso(t->o, subjects);
      if (t->json) std::printf("%s\n", r.dump().c_str());
      else std::printf("loso over %zu subjects: mean %s, std %s\n", subjects.size(), r["mean"].dump().c_str(), r["std"].dump().c_str());
      return;
    }
    const train::TrainResult r = train::train_run(t->o);
    if (t->json) std::printf("%s\n", r.summary.dump().c_str());
    else std::printf("%s: best %s %.4g at epoch %d of %d (%s)\n", r.model_path.c_str(), r.metric.c_str(), r.best_val_metric,
                     r.best_epoch, r.epochs, r.early_stopped ? "early stopping" : "epoch limit");
  });
}

void add_eval_command(CLI::App& app) {
  auto e = std::make_shared<EvalCli>();
  auto* cmd = app.add_subcommand("eval", "Evaluate a trained model on held-out subjects: metrics.json and report.html");
  cmd->add_option("--model", e->o.model, "model.h5 from stickbot train")->required();
  cmd->add_option("--data", e->o.data, "dataset .h5 (repeatable; default: the training data recorded in the model)");
  cmd->add_option("--subjects", e->subjects, "comma-separated subjects to evaluate")->required();
  cmd->add_option("--out", e->o.out, "report folder (metrics.json, report.html)");
  cmd->add_option("--predictions", e->o.predictions, "also write every sample's prediction and truth to this .npz");
  cmd->add_option("--threads", e->threads, "threads");
  cmd->add_flag("-q,--quiet", e->o.quiet, "no progress on stderr");
  cmd->add_flag("--json", e->json, "the metrics as one JSON object on stdout");
  cmd->callback([e] {
    nn::set_threads(e->threads);
    e->o.subjects = split_list(e->subjects);
    const nlohmann::json m = train::evaluate(e->o);
    if (e->json) {
      std::printf("%s\n", m.dump().c_str());
      return;
    }
    if (m["task"] == "lift")
      std::printf("%s on %s: MPJPE %.1f mm, PA-MPJPE %.1f mm (OLS %.1f mm: %.2fx)\n", m["task"].get<std::string>().c_str(),
                  e->subjects.c_str(), m["mpjpe_mm"].get<double>(), m["pa_mpjpe_mm"].get<double>(),
                  m["baselines"]["ols"]["mpjpe_mm"].get<double>(), m["mpjpe_ratio_vs_ols"].get<double>());
    else
      std::printf("%s on %s: RMSE %.2f deg, R2 %.3f, MPLAE %.2f deg; OLS MSE / model MSE %.2f\n",
                  m["task"].get<std::string>().c_str(), e->subjects.c_str(), m.value("rmse_deg_mean", 0.0),
                  m.value("r2_mean", 0.0), m.value("mplae_deg", 0.0), m.value("mse_ratio_vs_ols", 0.0));
    if (!e->o.out.empty()) std::printf("report: %s/report.html\n", e->o.out.c_str());
  });
}

}  // namespace stickbot::cli
