#include "data/camera.h"

#include <Eigen/Dense>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <random>

#include "data/error.h"

using nlohmann::json;

namespace stickbot::data {

Eigen::Vector3d to_camera(const Camera& cam, const Eigen::Vector3d& X) { return cam.R * (X - cam.T); }

double view_limit(const Camera& cam) {
  return kViewMargin * 0.5 * std::hypot(double(cam.width), double(cam.height)) / std::min(cam.f[0], cam.f[1]);
}

void project(const Camera& cam, const Eigen::Vector3d* world, size_t n, Eigen::Vector2d* out) {
  std::vector<cv::Point3d> obj;
  std::vector<size_t> idx;
  obj.reserve(n);
  idx.reserve(n);
  const double r_max = view_limit(cam);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d x = to_camera(cam, world[i]);
    out[i].setConstant(NAN);
    if (!x.allFinite() || x.z() <= 1e-6) continue;
    // Far outside the image the distortion polynomial no longer models a lens (it grows without
    // bound and folds back): a camera does not see such a point.
    if (x.head<2>().squaredNorm() > r_max * r_max * x.z() * x.z()) continue;
    obj.emplace_back(x.x(), x.y(), x.z());  // already in camera coordinates
    idx.push_back(i);
  }
  if (obj.empty()) return;
  const cv::Matx33d K(cam.f[0], 0, cam.c[0], 0, cam.f[1], cam.c[1], 0, 0, 1);
  const cv::Vec<double, 5> dist(cam.k[0], cam.k[1], cam.p[0], cam.p[1], cam.k[2]);
  std::vector<cv::Point2d> img;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, img);
  for (size_t j = 0; j < idx.size(); ++j) out[idx[j]] = Eigen::Vector2d(img[j].x, img[j].y);
}

Camera VirtualCameraOptions::default_intrinsics() {
  Camera c;  // close to Human3.6M's camera 54138969 (1000 x 1002 px, f ~ 1145 px)
  c.f[0] = 1145.0, c.f[1] = 1144.0;
  c.c[0] = 512.5, c.c[1] = 515.5;
  c.k[0] = -0.207, c.k[1] = 0.248, c.k[2] = -0.0031;
  c.p[0] = -0.00098, c.p[1] = -0.0018;
  c.width = 1000, c.height = 1002;
  return c;
}

std::vector<Camera> sample_virtual_cameras(const Eigen::Vector3d& target, int up, double floor,
                                           const VirtualCameraOptions& o, uint64_t seed) {
  if (o.count < 0 || o.count > 64) fail("camera count must be 0..64, got " + std::to_string(o.count));
  if (!(o.distance_min > 0) || o.distance_max < o.distance_min) fail("camera distance range must be positive and ordered");
  if (o.height_max < o.height_min) fail("camera height range must be ordered");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  const int a = (up + 1) % 3, b = (up + 2) % 3;
  Eigen::Vector3d upv = Eigen::Vector3d::Zero();
  upv[up] = 1;
  const double phase = U(rng) * 2 * M_PI;
  std::vector<Camera> cams;
  for (int i = 0; i < o.count; ++i) {
    Camera c = o.intrinsics;
    c.name = "cam" + std::to_string(i);
    const double az = phase + 2 * M_PI * i / std::max(1, o.count) + (2 * U(rng) - 1) * o.azimuth_jitter;
    const double d = o.distance_min + U(rng) * (o.distance_max - o.distance_min);
    const double h = o.height_min + U(rng) * (o.height_max - o.height_min);
    Eigen::Vector3d pos = target;
    pos[a] += d * std::cos(az);
    pos[b] += d * std::sin(az);
    pos[up] = floor + h;
    const Eigen::Vector3d zc = (target - pos).normalized();   // forward
    const Eigen::Vector3d xc = zc.cross(upv).normalized();    // right
    const Eigen::Vector3d yc = zc.cross(xc);                  // down
    c.R.row(0) = xc.transpose();
    c.R.row(1) = yc.transpose();
    c.R.row(2) = zc.transpose();
    c.T = pos;
    cams.push_back(c);
  }
  return cams;
}

namespace {
template <size_t N>
void read_array(const json& j, const char* key, double (&out)[N], const std::string& where, bool required) {
  if (!j.contains(key)) {
    if (required) fail(where + ": expected \"" + key + "\"");
    return;
  }
  const json& a = j[key];
  if (!a.is_array() || a.size() < (key[0] == 'k' ? 2 : N) || a.size() > N)
    fail(where + ": expected \"" + key + "\" as an array of " + std::to_string(N) + " numbers");
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number()) fail(where + ": expected numbers in \"" + key + "\"");
    out[i] = a[i].get<double>();
  }
}
}  // namespace

std::vector<Camera> parse_cameras(const std::string& source, const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    fail(source + ": byte " + std::to_string(e.byte) + ": expected valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("cameras") || !j["cameras"].is_array() || j["cameras"].empty())
    fail(source + ": expected {\"cameras\": [ ... ]} with at least one camera");
  std::vector<Camera> cams;
  for (size_t i = 0; i < j["cameras"].size(); ++i) {
    const json& c = j["cameras"][i];
    const std::string where = source + ": cameras[" + std::to_string(i) + "]";
    Camera cam;
    cam.name = c.value("name", "cam" + std::to_string(i));
    if (!c.contains("R") || !c["R"].is_array() || c["R"].size() != 3) fail(where + ": expected \"R\" as a 3x3 array");
    for (int r = 0; r < 3; ++r) {
      if (!c["R"][r].is_array() || c["R"][r].size() != 3) fail(where + ": expected \"R\" as a 3x3 array");
      for (int q = 0; q < 3; ++q) cam.R(r, q) = c["R"][r][q].get<double>();
    }
    if ((cam.R * cam.R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-4 || cam.R.determinant() < 0)
      fail(where + ": \"R\" is not a rotation matrix");
    double T[3];
    read_array(c, "T", T, where, true);
    cam.T = Eigen::Vector3d(T[0], T[1], T[2]);
    read_array(c, "f", cam.f, where, true);
    read_array(c, "c", cam.c, where, true);
    cam.k[0] = cam.k[1] = cam.k[2] = 0;
    read_array(c, "k", cam.k, where, false);
    read_array(c, "p", cam.p, where, false);
    cam.width = c.value("width", 1000);
    cam.height = c.value("height", 1000);
    if (!(cam.f[0] > 0 && cam.f[1] > 0)) fail(where + ": expected positive focal lengths");
    cams.push_back(cam);
  }
  return cams;
}

std::vector<Camera> load_cameras(const std::string& path) { return parse_cameras(path, read_file(path)); }

std::string cameras_to_json(const std::vector<Camera>& cams) {
  json arr = json::array();
  for (const auto& c : cams) {
    json R = json::array();
    for (int r = 0; r < 3; ++r) R.push_back({c.R(r, 0), c.R(r, 1), c.R(r, 2)});
    arr.push_back({{"name", c.name}, {"R", R}, {"T", {c.T.x(), c.T.y(), c.T.z()}}, {"f", {c.f[0], c.f[1]}},
                   {"c", {c.c[0], c.c[1]}}, {"k", {c.k[0], c.k[1], c.k[2]}}, {"p", {c.p[0], c.p[1]}},
                   {"width", c.width}, {"height", c.height}});
  }
  return json{{"cameras", arr}}.dump(1);
}

}  // namespace stickbot::data
