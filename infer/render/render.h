// infer/render/render.h — pictures of stickbot's results, for people: the human stick figure
// beside the robot's kinematic skeleton, and a lifting model's 3D prediction over its 2D input.
// Each writes an MP4 and/or a contact-sheet PNG (a grid of evenly spaced frames).
//
// Contract
//   render_side_by_side(human, robot, trajectory, options, mp4_path, png_path)
//   render_human / render_robot: the same with one of the two.
//     human (infer/render/human_frames.h): T_h x K keypoints, metres, z-up world, any heading
//       and origin: it is turned to face +x at its first frame, its root put above the origin
//       and its lowest point on the floor (aligned_to_robot_world) — where the retargeter
//       starts the robot.
//     robot + trajectory (infer/retarget/trajectory.h): trajectory.q is robot.nq() x T_r in
//       robot q order (read_trajectory gives that), base poses in the robot world (z up, floor
//       z = 0 for floating-base robots; a robot whose links go below z = 0 is lifted onto it).
//       Links are drawn as lines between joint origins (forward kinematics); every independent
//       movable joint is a dot coloured by its joint-limit proximity (limit_proximity.h: green
//       at mid-range -> red at a limit).
//     Both stand on one floor grid (0.5 m squares), side by side along y — the human on the
//     image's left, the robot on its right, a fixed gap apart over the whole clip — seen by one
//     pinhole camera that frames every frame of both, so their sizes compare truthfully.
//     Time: output frame i shows time i / options.fps; each stream shows its nearest frame and
//     holds its last one; the video lasts as long as the longer stream.
//     Every frame has the title, frame number and time, labels under the figures and a legend.
//   render_lifting_overlay(input, options, mp4_path, png_path)
//     input.keypoints2d: T x K x 2 pixels of input.camera (NaN = missing): the network's input.
//     input.predicted:   T x K x 3 camera-frame metres (data/camera.h axes: x right, y down,
//       z forward), root-relative as the lift models give them (train/model_runtime.h): the
//       root is placed at the ground truth's root when input.truth is given, else at the
//       translation that best fits the 2D keypoints (least squares, pinhole); then projected
//       with data::project. input.truth (optional, T x K x 3 camera frame, absolute, e.g. a
//       dataset's keypoints3d_cam) adds the per-frame MPJPE (root-relative, mm, the root
//       excluded as in training) as a number and as a curve over the clip.
//     The picture is the camera's image cropped to where the person is, the 2D input in one
//     colour and the reprojected prediction in another, and the error panel.
//   Outputs: mp4_path ("" = none): H.264 ('avc1', else 'mp4v'; an OpenCV build that can encode
//     neither writes Motion JPEG to the same name with .avi instead, says so on stderr, and
//     RenderSummary::video names that file), options.width x options.height (even), options.fps; png_path ("" = none): a contact sheet of options.sheet_frames evenly
//     spaced frames in options.sheet_columns columns, each tile options.sheet_scale of a frame.
//     At least one path. Files are written to temp names beside the paths and renamed when
//     complete: on any error nothing is left behind (and an existing file is untouched).
//   Errors: std::invalid_argument for bad input (no frames, sizes that disagree, a trajectory
//     not for this robot, a path without .mp4/.png or in a missing folder, odd video size),
//     std::runtime_error when the encoder fails; messages name what was wrong.
//   Speed: drawing is a few milliseconds per 1280 x 720 frame; H.264 encoding dominates.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "data/camera.h"
#include "data/keypoint_set.h"
#include "infer/render/human_frames.h"
#include "infer/render/view_camera.h"
#include "infer/retarget/trajectory.h"
#include "infer/robot/robot_model.h"

namespace stickbot::infer::render {

struct RenderOptions {
  int width = 1280, height = 720;
  double fps = 30;
  std::string title;         // top-left of every frame and of the sheet; "" = none
  std::string human_label = "human";  // under the human figure
  std::string robot_label;   // under the robot; "" = the robot's name
  int sheet_frames = 12, sheet_columns = 4;
  double sheet_scale = 0.375;
  ViewDirection view;        // viewing direction (infer/render/view_camera.h)
  bool progress = false;     // a progress line on stderr
};

struct RenderSummary {
  int frames = 0;            // video frames (and the number of frames the sheet was drawn from)
  int width = 0, height = 0;
  double fps = 0;
  std::string codec;         // "avc1", "mp4v" or "MJPG"; "" when no video was written
  std::string video;         // the video file written (mp4_path, or its .avi for MJPG)
  int sheet_width = 0, sheet_height = 0;
  double seconds = 0;        // wall time of rendering + encoding
};

// The checks every entry point makes first (sizes even and in range, fps, sheet layout, at
// least one path, extensions, folders exist): callers can run them before loading inputs.
void validate_options(const RenderOptions& options, const std::string& mp4_path, const std::string& png_path);

RenderSummary render_side_by_side(const HumanFrames& human, const RobotModel& robot, const Trajectory& trajectory,
                                  const RenderOptions& options, const std::string& mp4_path, const std::string& png_path);
RenderSummary render_human(const HumanFrames& human, const RenderOptions& options, const std::string& mp4_path,
                           const std::string& png_path);
RenderSummary render_robot(const RobotModel& robot, const Trajectory& trajectory, const RenderOptions& options,
                           const std::string& mp4_path, const std::string& png_path);

// One video frame — what the MP4 holds at frame i — with the camera it was seen through and
// the shifts that placed the figures (human: added to aligned_to_robot_world(human); robot:
// added to the forward-kinematics positions, the floor lift included). For previews, posters
// and tests. human or robot+trajectory may be null, not both. frame is clamped to the clip.
struct FrameView {
  cv::Mat image;
  data::Camera camera;
  Eigen::Vector3d human_offset = Eigen::Vector3d::Zero(), robot_offset = Eigen::Vector3d::Zero();
  int frames = 0;  // frames the video would have
};
FrameView side_by_side_frame(const HumanFrames* human, const RobotModel* robot, const Trajectory* trajectory,
                             const RenderOptions& options, int frame);

struct LiftingOverlayInput {
  data::KeypointSet set;        // the K keypoints and their edges
  data::Camera camera;          // the camera the 2D keypoints were seen by
  double fps = 30;
  int frames = 0;
  std::vector<float> keypoints2d;  // T x K x 2
  std::vector<float> predicted;    // T x K x 3, camera frame, root-relative
  std::vector<float> truth;        // empty, or T x K x 3, camera frame, absolute
  std::string label;               // e.g. "s4_reach_01, camera 2"
};

RenderSummary render_lifting_overlay(const LiftingOverlayInput& input, const RenderOptions& options,
                                     const std::string& mp4_path, const std::string& png_path);

}  // namespace stickbot::infer::render
