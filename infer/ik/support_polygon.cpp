#include "infer/ik/support_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stickbot::infer {

namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double L2 = ab.squaredNorm();
  const double t = L2 > 0 ? std::clamp((p - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

void SupportPolygon::add(const Eigen::Vector2d& p) {
  if (n_ < kMaxPoints) pts_[n_++] = p;
}

void SupportPolygon::build() {
  std::sort(pts_, pts_ + n_, [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  int k = 0;
  for (int i = 0; i < n_; ++i) {  // lower hull
    while (k >= 2 && cross(hull_[k - 2], hull_[k - 1], pts_[i]) <= 0) --k;
    hull_[k++] = pts_[i];
  }
  for (int i = n_ - 2, t = k + 1; i >= 0; --i) {  // upper hull
    while (k >= t && cross(hull_[k - 2], hull_[k - 1], pts_[i]) <= 0) --k;
    hull_[k++] = pts_[i];
  }
  hull_n_ = n_ <= 1 ? n_ : k - 1;  // counter-clockwise, last point == first dropped
}

double SupportPolygon::margin(const Eigen::Vector2d& p) const {
  if (hull_n_ == 0) return -std::numeric_limits<double>::infinity();
  if (hull_n_ == 1) return -(p - hull_[0]).norm();
  if (hull_n_ == 2) return -segment_distance(p, hull_[0], hull_[1]);
  double inside = std::numeric_limits<double>::infinity();
  bool outside = false;
  double out_dist = std::numeric_limits<double>::infinity();
  for (int i = 0; i < hull_n_; ++i) {
    const Eigen::Vector2d& a = hull_[i];
    const Eigen::Vector2d& b = hull_[(i + 1) % hull_n_];
    const Eigen::Vector2d e = b - a;
    const double d = (e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x())) / e.norm();  // > 0 left = inside
    inside = std::min(inside, d);
    if (d < 0) outside = true;
    out_dist = std::min(out_dist, segment_distance(p, a, b));
  }
  return outside ? -out_dist : inside;
}

Eigen::Vector2d SupportPolygon::centre() const {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int i = 0; i < hull_n_; ++i) c += hull_[i];
  return hull_n_ ? Eigen::Vector2d(c / hull_n_) : c;
}

double SupportPolygon::inscribed_radius() const { return hull_n_ >= 3 ? std::max(0.0, margin(centre())) : 0.0; }

Eigen::Vector2d SupportPolygon::pull_inside(const Eigen::Vector2d& p, double min_margin) const {
  const Eigen::Vector2d c = centre();
  if (hull_n_ < 3 || margin(c) <= min_margin) return c;
  if (margin(p) >= min_margin) return p;
  // margin() is concave along the segment p -> c and reaches >= min_margin at c: bisect.
  double lo = 0, hi = 1;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (margin(p + mid * (c - p)) >= min_margin ? hi : lo) = mid;
  }
  return p + hi * (c - p);
}

}  // namespace stickbot::infer
