// infer/runtime/input_frame.h — one frame of the keypoint stream as a parser read it, before
// validation (docs/formats-stream.md).
//
// Contract
//   Sized once for the declared keypoint set (resize(K)); parsers fill it without allocating.
//   values[k * 3 + d]: d = 0, 1 for 2D (pixels) or 0, 1, 2 for 3D (metres, the stream's axes);
//   NaN where the stream gave null or nothing. confidence[k]: the stream's confidence, 1 when it
//   gave none, 0 for a null keypoint. count: how many keypoints the line held — it may exceed K
//   (only the first K are stored; the pipeline rejects the frame for its count). dims: 2 or 3,
//   0 when the line had no keypoints at all (an empty frame: nobody in view).
#pragma once

#include <cmath>
#include <vector>

namespace stickbot::infer {

struct InputFrame {
  double t = NAN;  // seconds, NaN when the line gave none
  int dims = 0;
  int count = 0;
  std::vector<double> values;
  std::vector<double> confidence;

  void resize(int keypoints) {
    values.assign(size_t(keypoints) * 3, NAN);
    confidence.assign(size_t(keypoints), 1.0);
  }
  int capacity() const { return int(confidence.size()); }
  // Ready for the next line (no allocation).
  void clear() {
    t = NAN;
    dims = 0;
    count = 0;
    for (double& v : values) v = NAN;
    for (double& c : confidence) c = 1.0;
  }
};

// Why a line was not a frame. Reasons are static text: counting them allocates nothing.
enum class ParseStatus { Ok, Blank, Malformed };

struct ParseResult {
  ParseStatus status = ParseStatus::Ok;
  const char* reason = "";
};

}  // namespace stickbot::infer
