// infer/render/render_loop.h — the part every picture shares: draw each frame, feed the MP4,
// keep the frames the contact sheet needs, lay the sheet out, write both files atomically.
//
// Contract
//   A FramePainter draws frame i (0 <= i < frames()) at the options' size: frame() is the video
//   frame (with header and legend), tile() the same moment for a contact-sheet tile (no header
//   or legend, the figures larger); sheet_header/sheet_legend fill the sheet's bands.
//   run_render checks both paths before drawing anything (check_output_path), then draws every
//   frame once into the MP4 and sheet_frames evenly spaced ones (first and last included) into
//   the sheet: tiles are drawn at full size and shrunk with area averaging (smooth lines), and
//   stamped "frame i  t s". Sheet: sheet_columns x rows tiles, a header band above, a legend
//   band below. Returns the summary (infer/render/render.h).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "infer/render/render.h"

namespace stickbot::infer::render {

class FramePainter {
 public:
  virtual ~FramePainter() = default;
  virtual int frames() const = 0;
  virtual double time_of(int frame) const = 0;  // seconds
  virtual void frame(int i, cv::Mat& out) = 0;
  virtual void tile(int i, cv::Mat& out) = 0;
  virtual void sheet_header(cv::Mat& band, int frames_shown) = 0;
  virtual void sheet_legend(cv::Mat& band) = 0;
};

RenderSummary run_render(FramePainter& painter, const RenderOptions& options, const std::string& mp4_path,
                         const std::string& png_path);

// validate_options (infer/render/render.h) without the paths: sizes, fps, sheet layout.
void validate_sizes(const RenderOptions& options);

// Height (pixels of a full-size tile of `frame_height`) of the band at a tile's top that the
// sheet's "frame i  t s" stamp covers: painters keep their figures below it.
int tile_stamp_band(int frame_height);

// Evenly spaced frame indices, first and last included (n clamped to [1, frames]).
std::vector<int> sheet_indices(int frames, int n);

}  // namespace stickbot::infer::render
