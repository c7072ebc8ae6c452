#include "tests/train/fixture.h"

#include <fstream>
#include <memory>

#include "data/keypoint_set.h"
#include "data/motion_generator.h"

namespace stickbot::test {

const std::string& generated_dataset() {
  static std::unique_ptr<TempDir> dir;
  static std::string path;
  if (path.empty()) {
    dir = std::make_unique<TempDir>();
    path = dir->file("generated.h5");
    data::GeneratorOptions g;
    g.subjects = 3;
    g.takes = 1;
    g.reps = 2;
    g.seed = 11;
    data::SequenceOptions s;
    s.set = data::load_keypoint_set("stick24");
    s.map = data::load_map("acclaim");
    s.fps = 30;
    s.virtual_cameras.count = 2;
    s.seed = 3;
    data::write_generated_dataset(path, g, s);
  }
  return path;
}

std::string write_config(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string p = dir.file(name);
  std::ofstream(p) << text;
  return p;
}

}  // namespace stickbot::test
