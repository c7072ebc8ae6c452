#include "infer/render/draw.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "infer/render/limit_proximity.h"
#include "infer/render/view_camera.h"

namespace stickbot::infer::render {

namespace {

// Pixel coordinates -> cv::Point with 4 fractional bits (cv::line's `shift`), for sub-pixel
// anti-aliased lines; clamped so a point far off screen cannot overflow.
constexpr int kShift = 4;
cv::Point fixed_point(const Eigen::Vector2d& p) {
  const double lim = 1e6;
  return {int(std::lround(std::clamp(p.x(), -lim, lim) * (1 << kShift))),
          int(std::lround(std::clamp(p.y(), -lim, lim) * (1 << kShift)))};
}

}  // namespace

void project_points(const data::Camera& camera, const std::vector<Eigen::Vector3d>& world, std::vector<Eigen::Vector2d>& px) {
  px.resize(world.size());
  if (!world.empty()) data::project(camera, world.data(), world.size(), px.data());
}

cv::Scalar scaled(const cv::Scalar& c, double f) { return cv::Scalar(c[0] * f, c[1] * f, c[2] * f); }

void Scene3d::draw(cv::Mat& image, const data::Camera& camera) {
  world_.clear();
  for (const auto& s : segments) world_.push_back(s.a), world_.push_back(s.b);
  for (const auto& d : dots) world_.push_back(d.p);
  project_points(camera, world_, px_);
  order_.clear();
  for (size_t i = 0; i < segments.size(); ++i)
    order_.emplace_back(view_depth(camera, 0.5 * (segments[i].a + segments[i].b)), int(i));
  // Dots after every segment (each group far to near): a joint marker is never hidden behind
  // a limb, so every joint's limit colour stays readable.
  const auto far_first = [](const auto& a, const auto& b) { return a.first > b.first; };
  std::sort(order_.begin(), order_.end(), far_first);
  const size_t first_dot = order_.size();
  for (size_t i = 0; i < dots.size(); ++i) order_.emplace_back(view_depth(camera, dots[i].p), int(segments.size() + i));
  std::sort(order_.begin() + first_dot, order_.end(), far_first);
  const double span = depth_far - depth_near;
  for (const auto& [depth, item] : order_) {
    if (!std::isfinite(depth)) continue;
    const double dim = span > 0 ? 1.0 - (1.0 - far_dim) * std::clamp((depth - depth_near) / span, 0.0, 1.0) : 1.0;
    if (item < int(segments.size())) {
      const Eigen::Vector2d& a = px_[2 * item];
      const Eigen::Vector2d& b = px_[2 * item + 1];
      if (!a.allFinite() || !b.allFinite()) continue;
      const auto& s = segments[item];
      cv::line(image, fixed_point(a), fixed_point(b), scaled(s.colour, dim), s.thickness, cv::LINE_AA, kShift);
    } else {
      const int i = item - int(segments.size());
      const Eigen::Vector2d& p = px_[2 * segments.size() + i];
      if (!p.allFinite()) continue;
      const auto& d = dots[i];
      if (d.outline_width > 0)
        cv::circle(image, fixed_point(p), (d.radius + d.outline_width) << kShift, scaled(d.outline, dim), cv::FILLED,
                   cv::LINE_AA, kShift);
      cv::circle(image, fixed_point(p), d.radius << kShift, scaled(d.fill, dim), cv::FILLED, cv::LINE_AA, kShift);
    }
  }
}

void fill_gradient(cv::Mat& image, const cv::Scalar& top, const cv::Scalar& bottom) {
  for (int y = 0; y < image.rows; ++y) {
    const double t = image.rows > 1 ? double(y) / (image.rows - 1) : 0;
    image.row(y).setTo(top * (1 - t) + bottom * t);
  }
}

void draw_floor_grid(cv::Mat& image, const data::Camera& camera, double x0, double x1, double y0, double y1,
                     double spacing, const cv::Scalar& colour, const cv::Scalar& major_colour, int major) {
  std::vector<Eigen::Vector3d> ends;
  std::vector<char> is_major;
  const long i0 = long(std::floor(x0 / spacing)), i1 = long(std::ceil(x1 / spacing));
  const long j0 = long(std::floor(y0 / spacing)), j1 = long(std::ceil(y1 / spacing));
  for (long i = i0; i <= i1; ++i) {
    ends.emplace_back(i * spacing, j0 * spacing, 0.0);
    ends.emplace_back(i * spacing, j1 * spacing, 0.0);
    is_major.push_back(major > 0 && i % major == 0);
  }
  for (long j = j0; j <= j1; ++j) {
    ends.emplace_back(i0 * spacing, j * spacing, 0.0);
    ends.emplace_back(i1 * spacing, j * spacing, 0.0);
    is_major.push_back(major > 0 && j % major == 0);
  }
  std::vector<Eigen::Vector2d> px;
  project_points(camera, ends, px);
  for (size_t k = 0; k < is_major.size(); ++k) {
    if (!px[2 * k].allFinite() || !px[2 * k + 1].allFinite()) continue;
    cv::line(image, fixed_point(px[2 * k]), fixed_point(px[2 * k + 1]), is_major[k] ? major_colour : colour, 1,
             cv::LINE_AA, kShift);
  }
}

int text_width(const std::string& text, double scale, bool bold) {
  int base = 0;
  return cv::getTextSize(text, bold ? cv::FONT_HERSHEY_DUPLEX : cv::FONT_HERSHEY_SIMPLEX, scale,
                         std::max(1, int(std::lround(scale * 2))), &base)
      .width;
}

int draw_text(cv::Mat& image, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour,
              double anchor_x, bool bold) {
  const int font = bold ? cv::FONT_HERSHEY_DUPLEX : cv::FONT_HERSHEY_SIMPLEX;
  const int thick = std::max(1, int(std::lround(scale * 2)));
  const int w = text_width(text, scale, bold);
  const cv::Point p(at.x - int(std::lround(anchor_x * w)), at.y);
  const int off = std::max(1, int(std::lround(scale * 2)));
  cv::putText(image, text, p + cv::Point(off, off), font, scale, cv::Scalar(0, 0, 0), thick, cv::LINE_AA);
  cv::putText(image, text, p, font, scale, colour, thick, cv::LINE_AA);
  return w;
}

void draw_proximity_bar(cv::Mat& image, const cv::Rect& box) {
  for (int x = 0; x < box.width; ++x) {
    const double p = box.width > 1 ? double(x) / (box.width - 1) : 0;
    cv::line(image, {box.x + x, box.y}, {box.x + x, box.y + box.height - 1}, proximity_colour(p), 1);
  }
  cv::rectangle(image, box, cv::Scalar(20, 20, 20), 1);
}

void darken(cv::Mat& image, const cv::Rect& box, double alpha) {
  const cv::Rect r = box & cv::Rect(0, 0, image.cols, image.rows);
  if (r.empty()) return;
  cv::Mat roi = image(r);
  roi.convertTo(roi, -1, 1.0 - alpha, 0);
}

}  // namespace stickbot::infer::render
