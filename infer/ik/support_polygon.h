// infer/ik/support_polygon.h — the floor support region of the feet in contact.
//
// Points are floor (x, y) coordinates in metres (world, z up). The region is the convex hull of
// the contact points, optionally shrunk to a circle inscribed in it (HUMROB Eq. 28 uses the
// inscribed circle C_SP as the stricter region: here the largest circle centred at the hull's
// vertex centroid). Fixed capacity, no allocation.
#pragma once

#include <Eigen/Core>

namespace stickbot::infer {

class SupportPolygon {
 public:
  static constexpr int kMaxPoints = 32;

  void clear() { n_ = 0, hull_n_ = 0; }
  void add(const Eigen::Vector2d& p);  // ignored past kMaxPoints
  void build();                        // convex hull (Andrew's monotone chain)

  bool empty() const { return hull_n_ == 0; }
  int size() const { return hull_n_; }
  const Eigen::Vector2d& vertex(int i) const { return hull_[i]; }

  // Signed distance from p to the boundary: > 0 inside (distance to the nearest edge), < 0
  // outside. A degenerate hull (1-2 points) gives minus the distance to the point/segment.
  double margin(const Eigen::Vector2d& p) const;
  // Centre and radius of the inscribed circle option.
  Eigen::Vector2d centre() const;
  double inscribed_radius() const;
  // The point nearest to p whose margin is at least `min_margin` (or the centre when the
  // polygon is too small for that margin).
  Eigen::Vector2d pull_inside(const Eigen::Vector2d& p, double min_margin) const;

 private:
  Eigen::Vector2d pts_[kMaxPoints];
  Eigen::Vector2d hull_[kMaxPoints + 1];
  int n_ = 0, hull_n_ = 0;
};

}  // namespace stickbot::infer
