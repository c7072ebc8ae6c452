// data/camera.h — pinhole cameras with lens distortion: virtual ones around the subject, real
// ones from JSON, projection with OpenCV.
//
// Contract
//   Convention of Human3.6M: X_cam = R (X_world - T); R is world -> camera (rows = the camera's x
//   right, y down, z forward axes in world), T the camera centre in world (same length unit as the
//   points, metres in datasets). f = (fx, fy), c = (cx, cy) in pixels; k = (k1, k2, k3) radial and
//   p = (p1, p2) tangential distortion (OpenCV's model; cv::projectPoints does the projection).
//   project: n world points -> n pixels; NaN input, a point behind the camera, or one far outside
//   its view (the ray's angle tan > view_limit: kViewMargin times the image's half-diagonal over
//   f, where the distortion polynomial stops modelling a lens) gives NaN.
//   Camera JSON: {"cameras": [{"name", "R": 3x3, "T": [x,y,z], "f": [fx,fy], "c": [cx,cy],
//   "k": [k1,k2,k3], "p": [p1,p2], "width", "height"}]}; a missing k/p means no distortion.
//   sample_virtual_cameras: `count` cameras at azimuths spread evenly around the subject (random
//   phase and jitter), distance and height drawn uniformly from the given ranges (height above
//   the floor along `up`), looking at the target point; intrinsics of a real camera
//   (Human3.6M-like, 1000 x 1000, mild distortion) unless overridden. Deterministic from seed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace stickbot::data {

struct Camera {
  std::string name;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d T = Eigen::Vector3d::Zero();
  double f[2] = {1145.0, 1145.0}, c[2] = {500.0, 500.0};
  double k[3] = {0, 0, 0}, p[2] = {0, 0};
  int width = 1000, height = 1000;
};

constexpr double kViewMargin = 1.5;
double view_limit(const Camera& cam);  // tan of the widest ray angle project() accepts
void project(const Camera& cam, const Eigen::Vector3d* world, size_t n, Eigen::Vector2d* pixels);
Eigen::Vector3d to_camera(const Camera& cam, const Eigen::Vector3d& world);

std::vector<Camera> load_cameras(const std::string& path);
std::vector<Camera> parse_cameras(const std::string& source, const std::string& json_text);
std::string cameras_to_json(const std::vector<Camera>& cams);

struct VirtualCameraOptions {
  int count = 4;
  double distance_min = 3.0, distance_max = 5.0;   // metres from the target, horizontally
  double height_min = 0.8, height_max = 1.8;       // metres above the floor
  double azimuth_jitter = 20 * 3.14159265358979323846 / 180;
  Camera intrinsics = default_intrinsics();
  static Camera default_intrinsics();
};

// target: the point to look at (e.g. the mean pelvis); floor: the floor height along up.
std::vector<Camera> sample_virtual_cameras(const Eigen::Vector3d& target, int up, double floor,
                                           const VirtualCameraOptions& opt, uint64_t seed);

}  // namespace stickbot::data
