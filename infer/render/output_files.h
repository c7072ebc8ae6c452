// infer/render/output_files.h — the renderer's files appear whole or not at all.
//
// Contract
//   check_output_path(path, ".mp4"): fails early (std::invalid_argument, naming the path) when
//   the extension is not the expected one (case-insensitive) or the folder does not exist, so
//   a bad path costs no rendering time.
//   Mp4Writer: encodes to a temp file beside the target that keeps the .mp4 extension (FFmpeg
//   picks the container from it) with fourcc 'avc1' (H.264; browsers play it), falling back to
//   'mp4v' (MPEG-4 part 2) when this OpenCV/FFmpeg build has no H.264 encoder, and last to
//   Motion JPEG in an AVI beside it (x.mp4 -> x.avi; a line on stderr says so; path() is the
//   file actually written). STICKBOT_VIDEO_CODECS="MJPG" (fourccs, comma-separated) replaces
//   the list, e.g. to check the fallback. finish() closes
//   it and reopens it with cv::VideoCapture to check the frame count and size; commit() renames
//   it into place. A writer destroyed before commit() (an exception) removes the temp file.
//   PendingPng: cv::imwrite to a temp .png beside the target at construction, renamed by
//   commit(), removed if never committed. Finishing every file before committing any lets a
//   picture's MP4 and PNG appear together or not at all.
//   Encoder failures throw std::runtime_error naming the path.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace stickbot::infer::render {

void check_output_path(const std::string& path, const std::string& extension);

class Mp4Writer {
 public:
  Mp4Writer(const std::string& path, double fps, cv::Size size);
  ~Mp4Writer();
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  void write(const cv::Mat& frame);  // BGR 8-bit, exactly `size`
  void finish();
  void commit();
  const std::string& codec() const { return codec_; }
  const std::string& path() const { return path_; }
  int frames() const { return frames_; }

 private:
  std::string path_, temp_, codec_;
  cv::Size size_;
  int frames_ = 0;
  bool committed_ = false, finished_ = false;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class PendingPng {
 public:
  PendingPng(const std::string& path, const cv::Mat& image);
  ~PendingPng();
  PendingPng(const PendingPng&) = delete;
  PendingPng& operator=(const PendingPng&) = delete;
  void commit();

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

}  // namespace stickbot::infer::render
