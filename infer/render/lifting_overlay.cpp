// render_lifting_overlay (contract: infer/render/render.h): a lifting model's 3D prediction
// reprojected over the 2D keypoints it was given, with the per-frame error.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "infer/render/draw.h"
#include "infer/render/render.h"
#include "infer/render/render_loop.h"
#include "infer/render/style.h"

namespace stickbot::infer::render {

namespace {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

// The root of the lift targets (train/samples.cpp): the set's origin, else the mid-hips.
Vec3 root_of(const Vec3* f, const data::KeypointSet& set) {
  if (set.origin >= 0) return f[set.origin];
  return 0.5 * (f[set.left_hip] + f[set.right_hip]);
}

// Camera-frame translation that best puts `rel` (root-relative, camera axes) onto the
// undistorted pixels `uv` of a pinhole (fx, fy, cx, cy): two linear equations per point.
Vec3 fit_root(const std::vector<Vec3>& rel, const std::vector<Vec2>& uv, const data::Camera& cam) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vec3 b = Vec3::Zero();
  int n = 0;
  for (size_t k = 0; k < rel.size(); ++k) {
    if (!rel[k].allFinite() || !uv[k].allFinite()) continue;
    const double du = uv[k].x() - cam.c[0], dv = uv[k].y() - cam.c[1];
    const Vec3 ru(cam.f[0], 0, -du), rv(0, cam.f[1], -dv);
    A += ru * ru.transpose() + rv * rv.transpose();
    b += ru * (du * rel[k].z() - cam.f[0] * rel[k].x()) + rv * (dv * rel[k].z() - cam.f[1] * rel[k].y());
    ++n;
  }
  if (n < 2) return Vec3::Constant(NAN);
  const Vec3 t = A.ldlt().solve(b);
  return t.allFinite() && t.z() > 0.05 ? t : Vec3::Constant(NAN);
}

class LiftingPainter : public FramePainter {
 public:
  LiftingPainter(const LiftingOverlayInput& in, const RenderOptions& o) : in_(in), o_(o) {
    const int K = in.set.size(), T = in.frames;
    if (K <= 0) throw std::invalid_argument("lifting overlay: the keypoint set is empty");
    if (T <= 0) throw std::invalid_argument("lifting overlay: no frames");
    if (!(in.fps > 0) || !std::isfinite(in.fps)) throw std::invalid_argument("lifting overlay: fps must be positive");
    if (in.set.origin < 0 && (in.set.left_hip < 0 || in.set.right_hip < 0))
      throw std::invalid_argument("lifting overlay: keypoint set " + in.set.name + " has no root (frame origin or hips)");
    auto check = [&](const std::vector<float>& v, int d, const char* what) {
      if (v.size() != size_t(T) * K * d)
        throw std::invalid_argument(std::string("lifting overlay: ") + what + " needs frames x " + std::to_string(K) +
                                    " x " + std::to_string(d) + " = " + std::to_string(size_t(T) * K * d) + " values, got " +
                                    std::to_string(v.size()));
    };
    check(in.keypoints2d, 2, "keypoints2d");
    check(in.predicted, 3, "predicted");
    has_truth_ = !in.truth.empty();
    if (has_truth_) check(in.truth, 3, "truth");
    if (in.camera.width <= 0 || in.camera.height <= 0 || !(in.camera.f[0] > 0) || !(in.camera.f[1] > 0))
      throw std::invalid_argument("lifting overlay: the camera needs a positive size and focal length");
    reproject();
    frames_ = std::max(1, int(std::floor((T - 1) / in.fps * o.fps + 1e-6)) + 1);
    layout();
  }

  int frames() const override { return frames_; }
  double time_of(int i) const override { return i / o_.fps; }

  void frame(int i, cv::Mat& out) override {
    const Sizes s(o_.height);
    out.setTo(cv::Scalar(26, 22, 20));
    const int f = source_frame(i);
    camera_view(out, panel_, f, 1.0);
    cv::Mat side = out(side_);
    side_panel(side, f);
    out(cv::Rect(0, 0, out.cols, s.header())).setTo(cv::Scalar(14, 12, 11));  // one band over both panels
    const int base = int(std::lround(s.header() * 0.66));
    const std::string title = o_.title.empty() ? in_.label : o_.title;
    if (!title.empty()) draw_text(out, title, {s.margin() / 2, base}, s.title(), pal_.text, 0, true);
    char right[96];
    std::snprintf(right, sizeof right, "frame %d / %d    %.2f s", i, frames_ - 1, time_of(i));
    draw_text(out, right, {out.cols - s.margin() / 2, base}, s.text() * 1.1, pal_.text, 1.0);
    cv::Mat band = out(cv::Rect(0, out.rows - s.footer(), out.cols, s.footer()));
    band.setTo(cv::Scalar(14, 12, 11));
    legend(band);
  }

  // A tile is shrunk for the sheet: thicker lines, larger text, no caption; the stamp band at
  // the top and the error line at the bottom are kept clear of the figure.
  void tile(int i, cv::Mat& out) override {
    out.setTo(cv::Scalar(26, 22, 20));
    const int f = source_frame(i);
    const Sizes s(o_.height);
    const int top = tile_stamp_band(o_.height), bottom = int(std::lround(0.13 * o_.height));
    camera_view(out, cv::Rect(0, top, out.cols, out.rows - top - bottom), f, 0.0, 2.0);
    char txt[64];
    if (has_truth_ && std::isfinite(mpjpe_[f])) std::snprintf(txt, sizeof txt, "MPJPE %.0f mm", mpjpe_[f]);
    else if (std::isfinite(reproj_[f])) std::snprintf(txt, sizeof txt, "reprojection %.1f px", reproj_[f]);
    else std::snprintf(txt, sizeof txt, "no prediction");
    draw_text(out, txt, {int(20 * s.k), out.rows - int(24 * s.k)}, s.text() * 3.0, pal_.error_curve);
  }

  void sheet_header(cv::Mat& band, int shown) override {
    band.setTo(cv::Scalar(30, 26, 24));
    const double sc = band.rows / 60.0;
    const int base = int(std::lround(band.rows * 0.64));
    int x = int(16 * sc);
    const std::string title = o_.title.empty() ? in_.label : o_.title;
    if (!title.empty()) x += draw_text(band, title, {x, base}, 0.85 * sc, pal_.text, 0, true) + int(24 * sc);
    char info[160];
    if (has_truth_)
      std::snprintf(info, sizeof info, "%d of %d frames; MPJPE %.1f mm mean over the clip", shown, frames_, mean_mpjpe_);
    else
      std::snprintf(info, sizeof info, "%d of %d frames; reprojection %.1f px mean", shown, frames_, mean_reproj_);
    draw_text(band, info, {x, base}, 0.6 * sc, pal_.muted);
  }

  void sheet_legend(cv::Mat& band) override {
    band.setTo(cv::Scalar(30, 26, 24));
    legend(band);
  }

 private:
  const LiftingOverlayInput& in_;
  RenderOptions o_;
  Palette pal_;
  bool has_truth_ = false;
  int frames_ = 0;
  std::vector<Vec2> input_px_, pred_px_;  // T x K
  std::vector<double> mpjpe_, reproj_;     // per source frame; NaN when not computable
  double mean_mpjpe_ = NAN, mean_reproj_ = NAN, curve_max_ = 1;
  cv::Rect panel_, side_;
  Eigen::Vector2d crop_lo_, crop_hi_;

  int source_frame(int i) const { return std::clamp(int(std::lround(time_of(i) * in_.fps)), 0, in_.frames - 1); }

  void reproject() {
    const int K = in_.set.size(), T = in_.frames;
    const data::Camera& cam = in_.camera;
    input_px_.resize(size_t(T) * K);
    for (size_t i = 0; i < input_px_.size(); ++i) input_px_[i] = Vec2(in_.keypoints2d[2 * i], in_.keypoints2d[2 * i + 1]);
    // Undistorted input pixels, for the root fit (the pinhole equations ignore distortion).
    std::vector<Vec2> undist(input_px_.size(), Vec2::Constant(NAN));
    {
      std::vector<cv::Point2d> src, dst;
      std::vector<size_t> where;
      for (size_t i = 0; i < input_px_.size(); ++i)
        if (input_px_[i].allFinite()) src.emplace_back(input_px_[i].x(), input_px_[i].y()), where.push_back(i);
      if (!src.empty()) {
        const cv::Matx33d Km(cam.f[0], 0, cam.c[0], 0, cam.f[1], cam.c[1], 0, 0, 1);
        const cv::Vec<double, 5> dist(cam.k[0], cam.k[1], cam.p[0], cam.p[1], cam.k[2]);
        cv::undistortPoints(src, dst, Km, dist, cv::noArray(), Km);
        for (size_t j = 0; j < where.size(); ++j) undist[where[j]] = Vec2(dst[j].x, dst[j].y);
      }
    }
    std::vector<Vec3> world(size_t(T) * K), rel(K), truth(K);
    mpjpe_.assign(T, NAN);
    reproj_.assign(T, NAN);
    for (int t = 0; t < T; ++t) {
      for (int k = 0; k < K; ++k) {
        const float* p = &in_.predicted[(size_t(t) * K + k) * 3];
        rel[k] = Vec3(p[0], p[1], p[2]);
        if (has_truth_) {
          const float* q = &in_.truth[(size_t(t) * K + k) * 3];
          truth[k] = Vec3(q[0], q[1], q[2]);
        }
      }
      const Vec3 pred_root = root_of(rel.data(), in_.set);
      for (auto& r : rel) r -= pred_root;  // a no-op for lift outputs, whose root is (0, 0, 0)
      Vec3 root = Vec3::Constant(NAN);
      if (has_truth_) {
        root = root_of(truth.data(), in_.set);
        double sum = 0;
        int n = 0;
        for (int k = 0; k < K; ++k) {
          if (k == in_.set.origin) continue;
          const double e = (rel[k] - (truth[k] - root)).norm();
          if (std::isfinite(e)) sum += e, ++n;
        }
        if (n) mpjpe_[t] = 1000 * sum / n;
      }
      if (!root.allFinite()) root = fit_root(rel, {undist.begin() + size_t(t) * K, undist.begin() + size_t(t + 1) * K}, cam);
      for (int k = 0; k < K; ++k) world[size_t(t) * K + k] = cam.R.transpose() * (rel[k] + root) + cam.T;
    }
    pred_px_.resize(world.size());
    data::project(cam, world.data(), world.size(), pred_px_.data());
    double msum = 0, rsum = 0;
    int mn = 0, rn = 0;
    for (int t = 0; t < T; ++t) {
      double sum = 0;
      int n = 0;
      for (int k = 0; k < K; ++k) {
        const double e = (pred_px_[size_t(t) * K + k] - input_px_[size_t(t) * K + k]).norm();
        if (std::isfinite(e)) sum += e, ++n;
      }
      if (n) reproj_[t] = sum / n, rsum += reproj_[t], ++rn;
      if (std::isfinite(mpjpe_[t])) msum += mpjpe_[t], ++mn;
    }
    mean_mpjpe_ = mn ? msum / mn : NAN;
    mean_reproj_ = rn ? rsum / rn : NAN;
    const std::vector<double>& curve = has_truth_ ? mpjpe_ : reproj_;
    curve_max_ = 1;
    for (double e : curve)
      if (std::isfinite(e)) curve_max_ = std::max(curve_max_, e);
  }

  void layout() {
    const Sizes s(o_.height);
    const int top = s.header(), bottom = o_.height - s.footer();
    const int pw = int(o_.width * 0.6);
    panel_ = cv::Rect(0, top, pw, bottom - top);
    side_ = cv::Rect(pw, top, o_.width - pw, bottom - top);
    // Where the person is in the camera image, over the whole clip (both drawings).
    Vec2 lo(INFINITY, INFINITY), hi = -lo;
    for (const auto* v : {&input_px_, &pred_px_})
      for (const auto& p : *v)
        if (p.allFinite()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    if (!(lo.array() <= hi.array()).all()) lo = Vec2(0, 0), hi = Vec2(in_.camera.width, in_.camera.height);
    const Vec2 centre = 0.5 * (lo + hi);
    const double half = 0.5 * std::max({(hi - lo).maxCoeff() * 1.15, 60.0});
    crop_lo_ = centre.array() - half;
    crop_hi_ = centre.array() + half;
  }

  // The camera image (cropped around the person) fitted into `box`; text_scale 0 = no caption,
  // line_scale thickens the skeletons (tiles).
  void camera_view(cv::Mat& out, const cv::Rect& box, int f, double text_scale, double line_scale = 1.0) {
    const Sizes s(o_.height);
    const Vec2 span = crop_hi_ - crop_lo_;
    const double scale = std::min(box.width / span.x(), box.height / span.y());
    const Vec2 origin(box.x + 0.5 * box.width - 0.5 * span.x() * scale, box.y + 0.5 * box.height - 0.5 * span.y() * scale);
    auto to_screen = [&](const Vec2& p) {
      const Vec2 q = origin + (p - crop_lo_) * scale;
      return cv::Point(int(std::lround(q.x() * 16)), int(std::lround(q.y() * 16)));
    };
    // The camera's image area, lighter than what lies outside it.
    const cv::Point a = to_screen(Vec2(0, 0)), b = to_screen(Vec2(in_.camera.width, in_.camera.height));
    cv::Mat view = out(box);
    view.setTo(cv::Scalar(20, 17, 15));
    cv::rectangle(out, a, b, cv::Scalar(46, 40, 36), cv::FILLED, cv::LINE_8, 4);
    cv::rectangle(out, a, b, cv::Scalar(90, 80, 72), 1, cv::LINE_AA, 4);
    const int K = in_.set.size();
    auto skeleton = [&](const std::vector<Vec2>& px, const cv::Scalar& colour, int thick, int radius) {
      for (const auto& [i, j] : in_.set.edges) {
        const Vec2 &p = px[size_t(f) * K + i], &q = px[size_t(f) * K + j];
        if (p.allFinite() && q.allFinite()) cv::line(out, to_screen(p), to_screen(q), colour, thick, cv::LINE_AA, 4);
      }
      for (int k = 0; k < K; ++k) {
        const Vec2& p = px[size_t(f) * K + k];
        if (p.allFinite()) cv::circle(out, to_screen(p), radius * 16, colour, cv::FILLED, cv::LINE_AA, 4);
      }
    };
    // Input underneath and wider, the prediction on top: both stay visible where they agree.
    const auto thick = [&](double px) { return std::max(1, int(std::lround(px * line_scale))); };
    skeleton(input_px_, pal_.input2d, thick(s.line() + 2), thick(s.dot() + 1));
    skeleton(pred_px_, pal_.predicted, thick(s.line()), thick(s.dot()));
    if (text_scale <= 0) return;
    char cap[96];
    std::snprintf(cap, sizeof cap, "camera %s, %d x %d px (crop)", in_.camera.name.c_str(), in_.camera.width, in_.camera.height);
    draw_text(out, cap, {box.x + int(12 * s.k), box.y + int(24 * s.k * text_scale)}, s.text() * 0.9 * text_scale, pal_.muted);
  }

  void side_panel(cv::Mat& p, int f) {
    const Sizes s(o_.height);
    const double ts = s.text();
    const int x = int(20 * s.k);
    int y = int(44 * s.k);
    char buf[128];
    const bool truth = has_truth_;
    const double now = truth ? mpjpe_[f] : reproj_[f];
    draw_text(p, truth ? "MPJPE this frame" : "reprojection error this frame", {x, y}, ts, pal_.muted);
    y += int(52 * s.k);
    if (std::isfinite(now)) std::snprintf(buf, sizeof buf, truth ? "%.1f mm" : "%.1f px", now);
    else std::snprintf(buf, sizeof buf, "-");
    draw_text(p, buf, {x, y}, ts * 2.6, pal_.error_curve, 0, true);
    y += int(40 * s.k);
    if (truth) std::snprintf(buf, sizeof buf, "clip mean %.1f mm;  reprojection %.1f px", mean_mpjpe_, std::isfinite(reproj_[f]) ? reproj_[f] : NAN);
    else std::snprintf(buf, sizeof buf, "clip mean %.1f px (no ground truth given)", mean_reproj_);
    draw_text(p, buf, {x, y}, ts * 0.9, pal_.text);
    y += int(30 * s.k);
    draw_text(p, truth ? "root-relative, root excluded; root placed at the true root" : "root fitted to the 2D keypoints",
              {x, y}, ts * 0.8, pal_.muted);
    // The curve over the clip, with the current frame marked.
    const int top = y + int(34 * s.k), left = x + int(44 * s.k), right = p.cols - int(24 * s.k),
              bottom = p.rows - int(40 * s.k);
    if (bottom - top < 40 || right - left < 40) return;
    cv::rectangle(p, {left, top}, {right, bottom}, cv::Scalar(70, 62, 56), 1, cv::LINE_AA);
    const std::vector<double>& curve = truth ? mpjpe_ : reproj_;
    const double ymax = curve_max_ * 1.1;
    auto pt = [&](int t, double v) {
      const double u = in_.frames > 1 ? double(t) / (in_.frames - 1) : 0.5;
      return cv::Point(int(std::lround((left + u * (right - left)) * 16)),
                       int(std::lround((bottom - std::clamp(v / ymax, 0.0, 1.0) * (bottom - top)) * 16)));
    };
    std::vector<cv::Point> run;
    auto flush = [&] {
      if (run.size() >= 2) cv::polylines(p, run, false, pal_.error_curve, std::max(1, int(2 * s.k)), cv::LINE_AA, 4);
      run.clear();
    };
    for (int t = 0; t < in_.frames; ++t) {
      if (std::isfinite(curve[t])) run.push_back(pt(t, curve[t]));
      else flush();
    }
    flush();
    const cv::Point cur = pt(f, std::isfinite(now) ? now : 0);
    cv::line(p, {cur.x, top * 16}, {cur.x, bottom * 16}, pal_.text, 1, cv::LINE_AA, 4);
    if (std::isfinite(now)) cv::circle(p, cur, int(5 * s.k) * 16, pal_.text, cv::FILLED, cv::LINE_AA, 4);
    std::snprintf(buf, sizeof buf, truth ? "%.0f" : "%.1f", ymax);
    draw_text(p, buf, {left - int(6 * s.k), top + int(10 * s.k)}, ts * 0.75, pal_.muted, 1.0);
    draw_text(p, "0", {left - int(6 * s.k), bottom}, ts * 0.75, pal_.muted, 1.0);
    draw_text(p, truth ? "MPJPE (mm) per frame" : "reprojection error (px) per frame", {left, bottom + int(24 * s.k)},
              ts * 0.8, pal_.muted);
  }

  void legend(cv::Mat& band) const {
    const double sc = band.rows / 48.0, ts = 0.5 * sc;
    const int mid = band.rows / 2, base = mid + int(6 * sc), sw = int(26 * sc), pad = int(10 * sc);
    int x = int(16 * sc);
    auto item = [&](const cv::Scalar& c, int thick, const std::string& s) {
      cv::line(band, {x, mid}, {x + sw, mid}, c, thick, cv::LINE_AA);
      x += sw + pad / 2;
      x += draw_text(band, s, {x, base}, ts, pal_.text) + 2 * pad;
    };
    item(pal_.input2d, std::max(2, int(5 * sc)), "2D keypoints (network input)");
    item(pal_.predicted, std::max(2, int(3 * sc)),
         has_truth_ ? "3D prediction reprojected (true root)" : "3D prediction reprojected (fitted root)");
    item(pal_.error_curve, std::max(1, int(2 * sc)), has_truth_ ? "MPJPE per frame" : "reprojection error per frame");
  }
};

}  // namespace

RenderSummary render_lifting_overlay(const LiftingOverlayInput& input, const RenderOptions& options,
                                     const std::string& mp4_path, const std::string& png_path) {
  validate_options(options, mp4_path, png_path);
  LiftingPainter painter(input, options);
  return run_render(painter, options, mp4_path, png_path);
}

}  // namespace stickbot::infer::render
