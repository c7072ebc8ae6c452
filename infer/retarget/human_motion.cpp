#include "infer/retarget/human_motion.h"

#include <cmath>
#include <stdexcept>

namespace stickbot::infer {

int HumanMotion::find(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return int(i);
  return -1;
}

int HumanMotion::find_twist(const std::string& name) const {
  for (size_t i = 0; i < twist_names.size(); ++i)
    if (twist_names[i] == name) return int(i);
  return -1;
}

void HumanMotion::validate() const {
  const std::string where = source.empty() ? std::string("human motion") : source;
  if (!(fps > 0) || !std::isfinite(fps)) throw std::invalid_argument(where + ": frame rate must be positive");
  if (frames <= 0) throw std::invalid_argument(where + ": no frames");
  if (names.empty()) throw std::invalid_argument(where + ": no keypoints");
  if (positions.size() != size_t(frames) * names.size())
    throw std::invalid_argument(where + ": keypoint array does not match frames x keypoints");
  if (!twist_names.empty() && twists.size() != size_t(frames) * twist_names.size())
    throw std::invalid_argument(where + ": twist array does not match frames x limbs");
  for (int t = 0; t < frames; ++t) {
    for (size_t k = 0; k < names.size(); ++k)
      if (!at(t, int(k)).allFinite())
        throw std::invalid_argument(where + ": frame " + std::to_string(t) + " keypoint '" + names[k] +
                                    "' is not finite (NaN or infinite)");
    for (size_t i = 0; i < twist_names.size(); ++i)
      if (!std::isfinite(twist(t, int(i))))
        throw std::invalid_argument(where + ": frame " + std::to_string(t) + " twist '" + twist_names[i] +
                                    "' is not finite");
  }
}

HumanMotion HumanMotion::decimated(int step) const {
  HumanMotion out = *this;
  if (step <= 1) return out;
  out.fps = fps / step;
  out.frames = (frames + step - 1) / step;
  out.positions.clear();
  out.twists.clear();
  for (int t = 0; t < frames; t += step) {
    for (size_t k = 0; k < names.size(); ++k) out.positions.push_back(at(t, int(k)));
    for (size_t i = 0; i < twist_names.size(); ++i) out.twists.push_back(twist(t, int(i)));
  }
  return out;
}

HumanMotion HumanMotion::resampled(double new_fps) const {
  if (!(new_fps > 0)) throw std::invalid_argument("resampling needs a positive frame rate");
  if (std::abs(new_fps - fps) < 1e-9) return *this;
  HumanMotion out = *this;
  const double duration = (frames - 1) / fps;
  out.fps = new_fps;
  out.frames = int(std::floor(duration * new_fps + 1e-9)) + 1;
  out.positions.assign(size_t(out.frames) * names.size(), Eigen::Vector3d::Zero());
  out.twists.assign(size_t(out.frames) * twist_names.size(), 0.0);
  for (int t = 0; t < out.frames; ++t) {
    const double s = t / new_fps * fps;
    const int a = std::min(int(std::floor(s)), frames - 1), b = std::min(a + 1, frames - 1);
    const double w = s - a;
    for (size_t k = 0; k < names.size(); ++k) out.at(t, int(k)) = (1 - w) * at(a, int(k)) + w * at(b, int(k));
    for (size_t i = 0; i < twist_names.size(); ++i) {
      // angles: along the shorter way round, back into (-pi, pi] (a label crossing +-pi must
      // not sweep through 0)
      const double ta = twist(a, int(i)), d = std::remainder(twist(b, int(i)) - ta, 2 * M_PI);
      out.twists[size_t(t) * twist_names.size() + i] = std::remainder(ta + w * d, 2 * M_PI);
    }
  }
  return out;
}

}  // namespace stickbot::infer
