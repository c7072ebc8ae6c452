// infer/render/style.h — the renderer's look in one place: colours (BGR) and sizes that scale
// with the frame height (tuned at 720 px), so every picture agrees with its legend.
#pragma once

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

namespace stickbot::infer::render {

struct Palette {
  cv::Scalar background_top{58, 44, 36}, background_bottom{24, 20, 18};  // dark slate
  cv::Scalar grid{78, 68, 60}, grid_major{112, 100, 90};
  cv::Scalar shadow{16, 13, 11};
  cv::Scalar human_left{245, 170, 60}, human_right{60, 150, 250}, human_centre{236, 236, 236};
  cv::Scalar robot_link{205, 196, 188}, joint_outline{28, 28, 28};
  cv::Scalar text{242, 242, 242}, muted{175, 175, 175};
  cv::Scalar input2d{250, 230, 80}, predicted{230, 90, 255}, error_curve{80, 200, 255};
};

struct Sizes {
  explicit Sizes(int height) : k(height / 720.0) {}
  double k;
  int header() const { return std::max(28, int(std::lround(54 * k))); }
  int footer() const { return std::max(26, int(std::lround(48 * k))); }
  int margin() const { return std::max(8, int(std::lround(36 * k))); }
  int line() const { return std::max(2, int(std::lround(4 * k))); }
  int dot() const { return std::max(2, int(std::lround(4 * k))); }
  int joint() const { return std::max(3, int(std::lround(7 * k))); }
  double title() const { return 0.85 * k; }
  double text() const { return 0.55 * k; }
};

}  // namespace stickbot::infer::render
