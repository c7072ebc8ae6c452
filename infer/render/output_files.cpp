#include "infer/render/output_files.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <vector>

namespace stickbot::infer::render {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// dir/.stem.tmp-<pid>-<n>.ext: hidden, unique per process and call, same extension.
std::string temp_beside(const std::string& path) {
  static std::atomic<int> counter{0};
  const fs::path p(path);
  const std::string name = "." + p.stem().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                           std::to_string(counter++) + p.extension().string();
  return (p.parent_path() / name).string();
}

void rename_into_place(const std::string& temp, const std::string& path) {
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(temp.c_str());
    throw std::runtime_error(path + ": cannot write: " + err);
  }
}

}  // namespace

void check_output_path(const std::string& path, const std::string& extension) {
  const fs::path p(path);
  if (path.empty()) throw std::invalid_argument("output path is empty");
  if (lower(p.extension().string()) != lower(extension))
    throw std::invalid_argument(path + ": expected a " + extension + " file name");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::invalid_argument(path + ": folder " + dir.string() + " does not exist");
  if (fs::is_directory(p, ec)) throw std::invalid_argument(path + ": is a folder");
}

struct Mp4Writer::Impl {
  cv::VideoWriter writer;
};

// The codecs tried, in order: STICKBOT_VIDEO_CODECS (comma-separated fourccs, e.g. "MJPG" to
// exercise the fallback) or avc1, mp4v, MJPG.
static std::vector<std::string> video_codecs() {
  std::vector<std::string> list;
  if (const char* env = std::getenv("STICKBOT_VIDEO_CODECS"); env && *env) {
    std::string cur;
    for (const char* c = env;; ++c) {
      if (*c == ',' || *c == 0) {
        if (cur.size() == 4) list.push_back(cur);
        cur.clear();
        if (*c == 0) break;
      } else {
        cur += *c;
      }
    }
  }
  if (list.empty()) list = {"avc1", "mp4v", "MJPG"};
  return list;
}

Mp4Writer::Mp4Writer(const std::string& path, double fps, cv::Size size)
    : path_(path), size_(size), impl_(std::make_unique<Impl>()) {
  check_output_path(path, ".mp4");
  if (!(fps > 0) || size.width <= 0 || size.height <= 0 || size.width % 2 || size.height % 2)
    throw std::invalid_argument(path + ": video needs fps > 0 and an even, positive width and height");
  std::string tried;
  for (const std::string& cc : video_codecs()) {
    // Motion JPEG goes in an AVI beside the requested name (x.mp4 -> x.avi).
    const bool avi = cc == "MJPG";
    const std::string target = avi ? fs::path(path).replace_extension(".avi").string() : path;
    temp_ = temp_beside(target);
    if (impl_->writer.open(temp_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc(cc[0], cc[1], cc[2], cc[3]), fps, size) ||
        (avi && impl_->writer.open(temp_, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, size))) {
      codec_ = cc;
      if (avi) {
        path_ = target;
        std::fprintf(stderr, "render: this OpenCV build cannot encode MP4 (tried %s); writing %s (Motion JPEG) instead\n",
                     tried.empty() ? "nothing" : tried.c_str(), target.c_str());
      }
      return;
    }
    std::remove(temp_.c_str());
    tried += (tried.empty() ? "" : ", ") + cc;
  }
  throw std::runtime_error(path + ": this OpenCV build cannot encode video (tried " + tried + ")");
}

Mp4Writer::~Mp4Writer() {
  impl_->writer.release();
  if (!committed_) std::remove(temp_.c_str());
}

void Mp4Writer::write(const cv::Mat& frame) {
  if (frame.size() != size_ || frame.type() != CV_8UC3)
    throw std::invalid_argument(path_ + ": frame of the wrong size or type");
  impl_->writer.write(frame);
  ++frames_;
}

void Mp4Writer::finish() {
  impl_->writer.release();
  cv::VideoCapture check(temp_);
  const int n = check.isOpened() ? int(check.get(cv::CAP_PROP_FRAME_COUNT)) : -1;
  const int w = check.isOpened() ? int(check.get(cv::CAP_PROP_FRAME_WIDTH)) : -1;
  const int h = check.isOpened() ? int(check.get(cv::CAP_PROP_FRAME_HEIGHT)) : -1;
  check.release();
  if (n != frames_ || w != size_.width || h != size_.height)
    throw std::runtime_error(path_ + ": the encoded video does not read back (" + std::to_string(n) + " of " +
                             std::to_string(frames_) + " frames)");
  finished_ = true;
}

void Mp4Writer::commit() {
  if (!finished_) finish();
  rename_into_place(temp_, path_);
  committed_ = true;
}

PendingPng::PendingPng(const std::string& path, const cv::Mat& image) : path_(path), temp_(temp_beside(path)) {
  check_output_path(path, ".png");
  bool ok = false;
  try {
    ok = cv::imwrite(temp_, image);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) {
    std::remove(temp_.c_str());
    throw std::runtime_error(path + ": cannot write the PNG");
  }
}

PendingPng::~PendingPng() {
  if (!committed_) std::remove(temp_.c_str());
}

void PendingPng::commit() {
  rename_into_place(temp_, path_);
  committed_ = true;
}

}  // namespace stickbot::infer::render
