// infer/render/view_camera.h — the virtual camera the renderer looks through.
//
// Contract
//   frame_points(points, view, area): a pinhole data::Camera (no distortion) looking at the
//   points from the direction given by azimuth/elevation (z-up world; azimuth 0 looks from +x
//   towards -x, positive azimuth swings the camera towards +y; elevation lifts it), at
//   `distance_factor` times the points' bounding radius, with the focal length and principal
//   point chosen so every point lands inside `area` (pixels of the output image) less `margin`,
//   centred. The camera's width/height are the whole image's. Non-finite points are ignored;
//   no finite point, or an empty area, throws std::invalid_argument.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "data/camera.h"

namespace stickbot::infer::render {

struct ViewDirection {
  double azimuth_deg = 20, elevation_deg = 14;
  double distance_factor = 3.2;  // larger = flatter perspective
};

data::Camera frame_points(const std::vector<Eigen::Vector3d>& points, const ViewDirection& view, const cv::Rect& area,
                          int image_width, int image_height, int margin);

// Camera-frame depth (metres along the viewing axis) of a world point.
double view_depth(const data::Camera& camera, const Eigen::Vector3d& world);

}  // namespace stickbot::infer::render
