#include "infer/runtime/camera_placement.h"

#include <stdexcept>

#include "data/camera.h"
#include "infer/retarget/human_from_dataset.h"

namespace stickbot::infer {

CameraPlacement upright_camera() {
  CameraPlacement c;
  c.camera_to_world << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  c.description = "upright camera (level, looking horizontally)";
  return c;
}

CameraPlacement camera_from_file(const std::string& path, int index, const std::string& up) {
  const std::vector<data::Camera> cams = data::load_cameras(path);
  if (index < 0 || index >= int(cams.size()))
    throw std::invalid_argument(path + ": camera index " + std::to_string(index) + " out of range (" +
                                std::to_string(cams.size()) + " cameras)");
  if (up != "x" && up != "y" && up != "z") throw std::invalid_argument("--camera-up '" + up + "': expected x, y or z");
  const Eigen::Matrix3d Rt = cams[size_t(index)].R.transpose();  // camera -> that world
  CameraPlacement c;
  for (int j = 0; j < 3; ++j) c.camera_to_world.col(j) = to_z_up(Rt(0, j), Rt(1, j), Rt(2, j), up);
  c.description = path + " camera " + std::to_string(index) + " (" + cams[size_t(index)].name + ")";
  return c;
}

}  // namespace stickbot::infer
