// infer/runtime/camera_placement.h — from a lifting model's camera frame (x right, y down,
// z forward; root-relative metres) to the retargeter's world (z up, metres).
//
//   upright (default, no --camera): the camera stands level, looking horizontally at the
//     person: world x = camera z (forward from the camera), y = -camera x, z = -camera y. A
//     tilted camera tilts the person by the same angle: pass its extrinsics.
//   --camera FILE [--camera-index i] (data/camera.h JSON, X_cam = R (X_world - T)): world =
//     R^T X_cam in that file's world, whose vertical axis is --camera-up (x, y or z; the
//     datasets of stickbot data build are y-up), turned to z up like the 3D streams.
// Lifted poses are root-relative: the pelvis stays over the world origin, and each frame is
// lifted so its lowest keypoint touches the floor (z = 0); whole-body translation and jumps are
// not recovered from one camera.
#pragma once

#include <Eigen/Core>
#include <string>

namespace stickbot::infer {

struct CameraPlacement {
  Eigen::Matrix3d camera_to_world = Eigen::Matrix3d::Identity();
  std::string description;
};

CameraPlacement upright_camera();
CameraPlacement camera_from_file(const std::string& path, int index, const std::string& up);

}  // namespace stickbot::infer
