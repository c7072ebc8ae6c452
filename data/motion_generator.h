// data/motion_generator.h — procedural human motion: the embedded default data.
//
// Contract
//   A skeleton with CMU/HDM05 Acclaim bone names (models/maps/acclaim.json applies unchanged),
//   world-aligned rest frames in the Acclaim T-pose (+X the subject's left, +Y up, +Z forward),
//   metres, scaled per subject (height, arm, leg, torso and shoulder proportions). Motions are
//   exercise repetitions — squat, lunge, arm raise, reach, wave, kick, trunk rotation — with
//   human ranges of motion, smooth (cosine-eased) timing, per-take variation of amplitude,
//   tempo and heading, and slow random sway. Every segment's pose is "swing to a direction, then
//   twist about the segment's own axis", with the twists coupled to the motion as in people
//   (the humerus rotates externally when the arm rises above the shoulder, the forearm pronates
//   in a reach and turns while waving, hips rotate in squats and kicks), so the twist labels are
//   learnable from where the hand, thumb and foot points go. The knee and elbow are hinges (the
//   shank has no twist, as in HDM05). Feet stay on the floor (y = 0) except a kicking foot.
//   Deterministic: the same options give the same frames on every machine.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "data/sequence.h"
#include "data/skeleton.h"

namespace stickbot::data {

struct SubjectSpec {
  std::string name;
  double height = 1.75;                                   // metres
  double arm = 1, leg = 1, torso = 1, shoulders = 1;      // proportions relative to the height
};

enum class Exercise { Squat, Lunge, ArmRaise, Reach, Wave, Kick, TrunkRotation };
std::string exercise_name(Exercise e);                  // "squat", "lunge", "armRaise", ...
std::vector<Exercise> all_exercises();

// Four subjects of distinct size and proportions (1.62 - 1.88 m).
std::vector<SubjectSpec> default_subjects();

Skeleton generated_skeleton(const SubjectSpec& subject);

struct TakeSpec {
  Exercise exercise = Exercise::Squat;
  int reps = 3;
  double fps = 120;
  uint64_t seed = 0;
};

SkeletalClip generate_take(const SubjectSpec& subject, const TakeSpec& take);

struct GeneratedTake {
  SkeletalClip clip;
  SequenceMeta meta;  // name "<subject>_<exercise>_<take>", subject, action = exercise
};

struct GeneratorOptions {
  int subjects = 4;           // the first N of default_subjects() (at most 4)
  int takes = 2;              // per subject and exercise
  int reps = 3;               // repetitions per take
  double fps = 120;
  std::vector<Exercise> exercises = all_exercises();
  uint64_t seed = 1;
};

std::vector<GeneratedTake> generate_takes(const GeneratorOptions& options);

// The takes through the same pipeline as recordings (make_sequence with `seq`: keypoint set,
// map, cameras, fps, ...) into one dataset file (data/dataset.h), written atomically; and, when
// bvh_dir is not empty, one BVH file per take there. Returns the number of frames written.
long write_generated_dataset(const std::string& path, const GeneratorOptions& gen, const SequenceOptions& seq,
                             const std::string& bvh_dir = "");

}  // namespace stickbot::data
