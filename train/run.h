// train/run.h — a training run: `stickbot train`.
//
// Contract
//   train_run reads the datasets, builds train and validation samples for the subjects given,
//   fits z-score statistics and an OLS baseline on the training samples, and trains the config's
//   network with early stopping on the validation metric (rot: mean RMSE in degrees over
//   non-constant limbs; lift: MPJPE in mm). In `out`:
//     model.h5   the best epoch (nn/model_io.h; metadata holds task, keypoint set, window,
//                config, subjects, statistics and history: eval and infer need nothing else)
//     last.h5    the latest epoch plus optimizer state, written atomically every epoch
//     log.csv    one row per epoch: epoch, step, train_loss, val_loss, val_metric, lr,
//                samples_per_s, seconds
//   resume = true continues from last.h5 (a kill -9 loses at most the epoch in progress); the
//   same seed gives the same run, resumed or not. A non-finite loss stops the run with
//   std::runtime_error; model.h5 keeps the best epoch so far.
//   Progress on stderr (unless quiet); nothing on stdout.
// Errors (std::invalid_argument): bad config, unknown subject (lists the available ones), an
// empty split, train and validation subjects overlapping.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stickbot::train {

struct TrainOptions {
  std::string config;                   // path, or a name in configs/
  std::vector<std::string> data;        // datasets (concatenated)
  std::vector<std::string> train_subjects, val_subjects;
  std::string out;
  uint64_t seed = 1;
  int epochs = 0;                       // > 0 overrides the config
  bool resume = false;
  bool quiet = false;
  double max_seconds = 0;               // stop training after this long (0 = no limit)
};

struct TrainResult {
  int epochs = 0, best_epoch = 0;
  bool early_stopped = false;
  double best_val_metric = 0;
  std::string metric, model_path;
  double seconds = 0;
  nlohmann::json summary;               // for --json
};

TrainResult train_run(const TrainOptions& opt);

// Leave-one-subject-out over `subjects`: fold i tests subject i, validates on subject i+1 (cyclic)
// and trains on the rest, in out/fold_<subject>/; then evaluates each fold's test subject.
// Returns {"folds": [...], "mean": {...}, "std": {...}} and writes out/loso.json.
nlohmann::json train_loso(const TrainOptions& opt, const std::vector<std::string>& subjects);

}  // namespace stickbot::train
