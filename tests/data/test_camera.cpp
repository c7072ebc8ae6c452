// Cameras: OpenCV projection against an independent pinhole + Brown-Conrady implementation,
// virtual camera placement, camera JSON.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "data/camera.h"
#include "data/error.h"

using namespace stickbot::data;

namespace {
Eigen::Vector2d by_hand(const Camera& c, const Eigen::Vector3d& X) {
  const Eigen::Vector3d x = c.R * (X - c.T);
  const double a = x.x() / x.z(), b = x.y() / x.z(), r2 = a * a + b * b;
  const double radial = 1 + c.k[0] * r2 + c.k[1] * r2 * r2 + c.k[2] * r2 * r2 * r2;
  const double xd = a * radial + 2 * c.p[0] * a * b + c.p[1] * (r2 + 2 * a * a);
  const double yd = b * radial + c.p[0] * (r2 + 2 * b * b) + 2 * c.p[1] * a * b;
  return {c.f[0] * xd + c.c[0], c.f[1] * yd + c.c[1]};
}
}  // namespace

TEST(Camera, ProjectionMatchesTheDistortionModel) {
  Camera c = VirtualCameraOptions::default_intrinsics();
  c.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  c.T = Eigen::Vector3d(0.5, 1.2, -4);
  std::vector<Eigen::Vector3d> pts = {{0, 1, 0}, {0.3, 1.5, 0.2}, {-0.4, 0.2, -0.3}, {0.5, 1.8, 0.5}};
  pts.push_back(c.T - 2 * c.R.row(2).transpose());  // behind the camera
  pts.push_back(Eigen::Vector3d::Constant(NAN));
  std::vector<Eigen::Vector2d> px(pts.size());
  project(c, pts.data(), pts.size(), px.data());
  for (size_t i = 0; i < 4; ++i) EXPECT_LT((px[i] - by_hand(c, pts[i])).norm(), 1e-6) << i;
  EXPECT_FALSE(px[4].allFinite());
  EXPECT_FALSE(px[5].allFinite());
}

// Beyond view_limit the distortion polynomial is no lens model: the default camera's radial
// factor at tan 2 maps a ray to 8x its angle. Such points are not seen.
TEST(Camera, PointsFarOutsideTheViewAreNotSeen) {
  const Camera c = VirtualCameraOptions::default_intrinsics();
  const double lim = view_limit(c);
  EXPECT_NEAR(lim, kViewMargin * 0.5 * std::hypot(1000.0, 1002.0) / 1144.0, 1e-12);  // 1000 x 1002 px, fy 1144
  std::vector<Eigen::Vector3d> pts = {{0.98 * lim * 2, 0, 2}, {0, -0.98 * lim * 3, 3}, {1.02 * lim * 2, 0, 2},
                                      {0.75 * lim * 2, 0.75 * lim * 2, 2}, {2, 0, 1}};
  std::vector<Eigen::Vector2d> px(pts.size());
  project(c, pts.data(), pts.size(), px.data());
  EXPECT_LT((px[0] - by_hand(c, pts[0])).norm(), 1e-6);
  EXPECT_LT((px[1] - by_hand(c, pts[1])).norm(), 1e-6);
  EXPECT_FALSE(px[2].allFinite());
  EXPECT_FALSE(px[3].allFinite()) << "the limit is on the ray's angle, not per axis";
  EXPECT_FALSE(px[4].allFinite());
}

TEST(Camera, VirtualCamerasLookAtTheSubjectFromTheGivenRanges) {
  VirtualCameraOptions o;
  const Eigen::Vector3d target(1, 0.9, -2);
  const auto cams = sample_virtual_cameras(target, 1, 0.0, o, 7);
  ASSERT_EQ(cams.size(), 4u);
  for (const auto& c : cams) {
    EXPECT_LT((c.R * c.R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(c.R.determinant(), 1, 1e-12);
    const Eigen::Vector3d t = to_camera(c, target);
    EXPECT_NEAR(t.x(), 0, 1e-9);  // the target is on the optical axis
    EXPECT_NEAR(t.y(), 0, 1e-9);
    const double horiz = std::hypot(c.T.x() - target.x(), c.T.z() - target.z());
    EXPECT_GE(horiz, o.distance_min - 1e-9);
    EXPECT_LE(horiz, o.distance_max + 1e-9);
    EXPECT_GE(c.T.y(), o.height_min - 1e-9);
    EXPECT_LE(c.T.y(), o.height_max + 1e-9);
    // image "down" is world down
    EXPECT_LT(c.R.row(1).dot(Eigen::Vector3d::UnitY()), 0);
    Eigen::Vector2d px;
    project(c, &target, 1, &px);
    EXPECT_LT((px - Eigen::Vector2d(c.c[0], c.c[1])).norm(), 1e-6);
  }
  const auto again = sample_virtual_cameras(target, 1, 0.0, o, 7);
  EXPECT_EQ(again[2].T, cams[2].T);
}

TEST(Camera, JsonRoundTripAndErrors) {
  const auto cams = sample_virtual_cameras({0, 1, 0}, 1, 0, VirtualCameraOptions{}, 3);
  const auto back = parse_cameras("c.json", cameras_to_json(cams));
  ASSERT_EQ(back.size(), cams.size());
  for (size_t i = 0; i < cams.size(); ++i) {
    EXPECT_LT((back[i].R - cams[i].R).norm(), 1e-12);
    EXPECT_EQ(back[i].k[2], cams[i].k[2]);
    EXPECT_EQ(back[i].name, cams[i].name);
  }
  EXPECT_THROW(parse_cameras("c.json", "{\"cameras\": [{\"R\": [[1,0,0],[0,1,0],[0,0,2]], \"T\": [0,0,0], \"f\": [1,1], \"c\": [0,0]}]}"), DataError);
  EXPECT_THROW(parse_cameras("c.json", "{\"cameras\": [{\"R\": [[1,0,0],[0,1,0],[0,0,1]], \"f\": [1,1], \"c\": [0,0]}]}"), DataError);
  EXPECT_THROW(parse_cameras("c.json", "{\"cameras\": []}"), DataError);
  EXPECT_THROW(parse_cameras("c.json", "not json"), DataError);
}
