#include "infer/render/render_loop.h"

#include <chrono>
#include <memory>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "data/progress.h"
#include "infer/render/draw.h"
#include "infer/render/output_files.h"

namespace stickbot::infer::render {

void validate_sizes(const RenderOptions& o) {
  if (o.width < 64 || o.height < 64 || o.width > 7680 || o.height > 4320 || o.width % 2 || o.height % 2)
    throw std::invalid_argument("render: width and height must be even and between 64 and 7680 x 4320, got " +
                                std::to_string(o.width) + " x " + std::to_string(o.height));
  if (!(o.fps > 0) || !std::isfinite(o.fps) || o.fps > 1000) throw std::invalid_argument("render: fps must be in (0, 1000]");
  if (o.sheet_frames < 1 || o.sheet_frames > 400 || o.sheet_columns < 1 || o.sheet_columns > 40)
    throw std::invalid_argument("render: sheet needs 1..400 frames in 1..40 columns");
  if (!(o.sheet_scale > 0.05) || !(o.sheet_scale <= 1)) throw std::invalid_argument("render: sheet scale must be in (0.05, 1]");
}

void validate_options(const RenderOptions& o, const std::string& mp4, const std::string& png) {
  if (mp4.empty() && png.empty()) throw std::invalid_argument("render: give an .mp4 and/or a .png output");
  validate_sizes(o);
  if (!mp4.empty()) check_output_path(mp4, ".mp4");
  if (!png.empty()) check_output_path(png, ".png");
}

int tile_stamp_band(int frame_height) { return int(std::lround(0.14 * frame_height)); }

std::vector<int> sheet_indices(int frames, int n) {
  n = std::max(1, std::min(n, frames));
  std::vector<int> idx;
  for (int k = 0; k < n; ++k) idx.push_back(n == 1 ? 0 : int(std::lround(double(k) * (frames - 1) / (n - 1))));
  return idx;
}

RenderSummary run_render(FramePainter& painter, const RenderOptions& o, const std::string& mp4_path,
                         const std::string& png_path) {
  validate_options(o, mp4_path, png_path);
  const auto t0 = std::chrono::steady_clock::now();
  const int N = painter.frames();
  if (N <= 0) throw std::invalid_argument("render: no frames to render");
  RenderSummary sum;
  sum.frames = N;
  sum.width = o.width;
  sum.height = o.height;
  sum.fps = o.fps;

  const std::vector<int> shown = sheet_indices(N, o.sheet_frames);
  const int tw = 2 * int(std::lround(o.width * o.sheet_scale / 2)), th = 2 * int(std::lround(o.height * o.sheet_scale / 2));
  const int cols = std::min(o.sheet_columns, int(shown.size()));
  const int rows = int((shown.size() + cols - 1) / cols);
  const int header = std::max(40, th / 5), legend = std::max(36, th / 6), gap = 2;
  cv::Mat sheet;
  if (!png_path.empty()) sheet = cv::Mat(header + rows * th + (rows + 1) * gap + legend, cols * tw + (cols + 1) * gap, CV_8UC3,
                                         cv::Scalar(12, 12, 12));

  std::unique_ptr<Mp4Writer> video;
  if (!mp4_path.empty()) video = std::make_unique<Mp4Writer>(mp4_path, o.fps, cv::Size(o.width, o.height));
  data::Progress bar("render", N, o.progress);
  cv::Mat frame(o.height, o.width, CV_8UC3), tile(o.height, o.width, CV_8UC3), small;
  size_t next = 0;
  try {
    for (int i = 0; i < N; ++i) {
      if (video) {
        painter.frame(i, frame);
        video->write(frame);
      }
      while (!sheet.empty() && next < shown.size() && shown[next] == i) {
        painter.tile(i, tile);
        cv::resize(tile, small, cv::Size(tw, th), 0, 0, cv::INTER_AREA);
        char label[64];
        std::snprintf(label, sizeof label, "frame %d  %.2f s", i, painter.time_of(i));
        const double ts = std::max(0.4, th / 500.0);
        draw_text(small, label, {8, int(std::lround(22 * ts / 0.5))}, ts, cv::Scalar(230, 230, 230));
        const int r = int(next) / cols, c = int(next) % cols;
        small.copyTo(sheet(cv::Rect(gap + c * (tw + gap), header + gap + r * (th + gap), tw, th)));
        ++next;
      }
      bar.tick();
    }
  } catch (...) {
    bar.abandon();
    throw;
  }
  bar.finish();
  if (video) video->finish();
  std::unique_ptr<PendingPng> png;
  if (!sheet.empty()) {
    cv::Mat head = sheet(cv::Rect(0, 0, sheet.cols, header));
    painter.sheet_header(head, int(shown.size()));
    cv::Mat leg = sheet(cv::Rect(0, sheet.rows - legend, sheet.cols, legend));
    painter.sheet_legend(leg);
    png = std::make_unique<PendingPng>(png_path, sheet);
    sum.sheet_width = sheet.cols;
    sum.sheet_height = sheet.rows;
  }
  // Both files are complete: only now do they take their names.
  if (video) video->commit(), sum.codec = video->codec(), sum.video = video->path();
  if (png) png->commit();
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace stickbot::infer::render
