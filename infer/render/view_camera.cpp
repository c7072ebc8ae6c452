#include "infer/render/view_camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stickbot::infer::render {

data::Camera frame_points(const std::vector<Eigen::Vector3d>& points, const ViewDirection& view, const cv::Rect& area,
                          int image_width, int image_height, int margin) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const auto& p : points)
    if (p.allFinite()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (!(lo.array() <= hi.array()).all()) throw std::invalid_argument("render: nothing to frame (no finite point)");
  if (area.width <= 2 * margin || area.height <= 2 * margin)
    throw std::invalid_argument("render: the drawing area is too small for the margins");
  const Eigen::Vector3d target = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 0.25);
  const double az = view.azimuth_deg * M_PI / 180, el = view.elevation_deg * M_PI / 180;
  const Eigen::Vector3d towards_camera(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));

  data::Camera cam;
  cam.name = "render";
  cam.width = image_width;
  cam.height = image_height;
  cam.T = target + view.distance_factor * radius * towards_camera;
  const Eigen::Vector3d forward = -towards_camera;
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();  // elevation < 90 deg
  const Eigen::Vector3d down = forward.cross(right);
  cam.R.row(0) = right.transpose();
  cam.R.row(1) = down.transpose();
  cam.R.row(2) = forward.transpose();

  // Normalised image extents (x/z, y/z) of the points; the focal length scales them into the
  // area and the principal point centres them.
  double umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d c = cam.R * (p - cam.T);
    if (c.z() <= 1e-6) continue;
    umin = std::min(umin, c.x() / c.z()), umax = std::max(umax, c.x() / c.z());
    vmin = std::min(vmin, c.y() / c.z()), vmax = std::max(vmax, c.y() / c.z());
  }
  const double span_u = std::max(umax - umin, 1e-6), span_v = std::max(vmax - vmin, 1e-6);
  const double f = std::min((area.width - 2.0 * margin) / span_u, (area.height - 2.0 * margin) / span_v);
  cam.f[0] = cam.f[1] = f;
  cam.c[0] = area.x + 0.5 * area.width - f * 0.5 * (umin + umax);
  cam.c[1] = area.y + 0.5 * area.height - f * 0.5 * (vmin + vmax);
  return cam;
}

double view_depth(const data::Camera& camera, const Eigen::Vector3d& world) {
  return camera.R.row(2).dot(world - camera.T);
}

}  // namespace stickbot::infer::render
