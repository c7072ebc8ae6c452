// `stickbot data generate`: the embedded default data (data/motion_generator.h) as a dataset.
#include <cstdio>

#include "cli/commands.h"
#include "data/keypoint_set.h"
#include "data/motion_generator.h"

namespace stickbot::cli {

namespace {
struct GenerateFlags {
  std::string out, keypoints = "stick24", bvh_dir;
  int subjects = 4, takes = 2, reps = 3, cameras = 4;
  double fps = 30, noise_px = 0;
  uint64_t seed = 1;
};
}  // namespace

void add_data_generate_command(CLI::App& app) {
  CLI::App* data_cmd = app.get_subcommand("data");
  auto g = std::make_shared<GenerateFlags>();
  auto* cmd = data_cmd->add_subcommand(
      "generate", "Generated exercise motion (squat, lunge, arm raise, reach, wave, kick, trunk rotation) -> dataset");
  cmd->add_option("--out,-o", g->out, "output dataset (.h5)")->required();
  cmd->add_option("--keypoints", g->keypoints, "keypoint set: stick24, h36m17, coco17, blazepose33 or a JSON path");
  cmd->add_option("--subjects", g->subjects, "subjects s1..sN of distinct proportions")->check(CLI::Range(1, 4));
  cmd->add_option("--takes", g->takes, "takes per subject and exercise")->check(CLI::Range(1, 100));
  cmd->add_option("--reps", g->reps, "repetitions per take")->check(CLI::Range(1, 100));
  cmd->add_option("--cameras", g->cameras, "virtual cameras per sequence")->check(CLI::Range(0, 64));
  cmd->add_option("--fps", g->fps, "frame rate of the dataset (generated at 120)")->check(CLI::PositiveNumber);
  cmd->add_option("--noise-px", g->noise_px, "Gaussian noise on the 2D keypoints (pixels)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", g->seed, "seed (the same seed gives the same data)");
  cmd->add_option("--bvh", g->bvh_dir, "also write each take as BVH into this folder");
  cmd->callback([g] {
    data::GeneratorOptions o;
    o.subjects = g->subjects;
    o.takes = g->takes;
    o.reps = g->reps;
    o.seed = g->seed;
    data::SequenceOptions s;
    s.set = data::load_keypoint_set(g->keypoints);
    s.map = data::load_map("acclaim");
    s.fps = g->fps;
    s.virtual_cameras.count = g->cameras;
    s.noise_px = g->noise_px;
    s.seed = g->seed;
    const long frames = data::write_generated_dataset(g->out, o, s, g->bvh_dir);
    std::fprintf(stderr, "wrote %s: %d subjects x %zu exercises x %d takes, %ld frames at %g fps\n", g->out.c_str(),
                 o.subjects, o.exercises.size(), o.takes, frames, g->fps);
  });
}

}  // namespace stickbot::cli
