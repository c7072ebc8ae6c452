// infer/runtime/pipeline_options.h — everything that configures the per-frame chain of
// infer/runtime/pipeline.h (stickbot infer's options map onto these one to one).
#pragma once

#include <string>

#include "infer/runtime/filter_settings.h"
#include "infer/runtime/safety_layer.h"

namespace stickbot::infer {

struct PipelineOptions {
  // the stream
  std::string keypoints = "stick24";  // keypoint set: a name in models/keypoints or a JSON path
  int dims = 3;                       // 3: world keypoints (metres), 2: pixels (needs lift_model)
  std::string up = "z";               // vertical axis of 3D streams: x, y or z
  double fps = 30;                    // input and command rate (Hz): the IK's and the safety layer's dt
  // validation
  double min_confidence = 0.3;        // below: the keypoint is missing this frame
  double max_abs_3d = 1e3;            // |coordinate| above (m): invalid
  double max_abs_2d = 1e5;            // |pixel| above: invalid
  int hold_frames = 6;                // hold / extrapolate a missing keypoint this many frames, then freeze its limbs
  // models
  std::string lift_model, rot_model;  // model.h5 of stickbot train ("" = none)
  std::string camera_file;            // extrinsics for lifted poses ("" = upright camera)
  int camera_index = 0;
  std::string camera_up = "y";        // vertical axis of the camera file's world
  bool carry_state = false;           // recurrent state carried across frames (else windows)
  bool half_weights = true;           // binary16 weight copies (infer/runtime/frame_network.h)
  double lookahead_s = 0;              // foot-lift look-ahead (s): commands delayed by it (pipeline.h)
  // smoothing, IK, safety
  FilterSettings filter;
  SafetySettings safety;
};

}  // namespace stickbot::infer
