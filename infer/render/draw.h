// infer/render/draw.h — drawing primitives shared by the renderer's pictures (OpenCV, BGR,
// anti-aliased): 3D segments and dots seen through a data::Camera (painter's order, far first,
// dimmed with depth), a floor grid, text with a drop shadow, legend swatches.
//
// Contract
//   project_points: data::project of many points at once (NaN or behind the camera -> NaN).
//   Scene3d collects coloured segments and dots in world coordinates; draw() projects them with
//   one call, draws the segments by camera depth (far first, so near limbs cover far ones),
//   then the dots on top (far first; joint markers stay visible), and dims each
//   colour linearly from 100% at depth_near to `far_dim` at depth_far. Items with a NaN end are
//   skipped. Nothing here allocates per pixel; a frame's items are reused between frames.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "data/camera.h"

namespace stickbot::infer::render {

void project_points(const data::Camera& camera, const std::vector<Eigen::Vector3d>& world, std::vector<Eigen::Vector2d>& px);

struct Scene3d {
  struct Segment {
    Eigen::Vector3d a, b;
    cv::Scalar colour;
    int thickness;
  };
  struct Dot {
    Eigen::Vector3d p;
    cv::Scalar fill;
    int radius;
    cv::Scalar outline;  // drawn 1.5 px wide around the fill when outline_width > 0
    int outline_width = 0;
  };
  std::vector<Segment> segments;
  std::vector<Dot> dots;
  double depth_near = 0, depth_far = 0, far_dim = 0.7;

  void clear() { segments.clear(), dots.clear(); }
  void draw(cv::Mat& image, const data::Camera& camera);

 private:
  std::vector<Eigen::Vector3d> world_;
  std::vector<Eigen::Vector2d> px_;
  std::vector<std::pair<double, int>> order_;
};

// Vertical gradient from `top` to `bottom`.
void fill_gradient(cv::Mat& image, const cv::Scalar& top, const cv::Scalar& bottom);
// Lines every `spacing` metres on z = 0 over [x0, x1] x [y0, y1], brighter every `major` lines.
void draw_floor_grid(cv::Mat& image, const data::Camera& camera, double x0, double x1, double y0, double y1,
                     double spacing, const cv::Scalar& colour, const cv::Scalar& major_colour, int major);

cv::Scalar scaled(const cv::Scalar& colour, double factor);

// Text (Hershey simplex; duplex when bold) with a 1-2 px dark shadow. anchor_x: 0 left edge at
// `at`, 0.5 centred, 1 right edge. `at` is the baseline. Returns the text's width in pixels.
int draw_text(cv::Mat& image, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour,
              double anchor_x = 0, bool bold = false);
int text_width(const std::string& text, double scale, bool bold = false);

// A horizontal colour bar from proximity 0 to 1 (infer/render/limit_proximity.h) inside `box`.
void draw_proximity_bar(cv::Mat& image, const cv::Rect& box);
// A darkened band (alpha blend towards black) behind headers and legends.
void darken(cv::Mat& image, const cv::Rect& box, double alpha);

}  // namespace stickbot::infer::render
