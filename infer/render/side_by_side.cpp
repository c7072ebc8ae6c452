// render_side_by_side / render_human / render_robot (contract: infer/render/render.h).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>

#include "infer/kinematics/forward_kinematics.h"
#include "infer/render/draw.h"
#include "infer/render/limit_proximity.h"
#include "infer/render/render.h"
#include "infer/render/render_loop.h"
#include "infer/render/style.h"

namespace stickbot::infer::render {

namespace {

constexpr double kGap = 0.5;          // metres between the two figures' extents
constexpr double kGridSpacing = 0.5;  // metres

// Number of output frames covering a stream of `frames` at `fps` when drawn at `out_fps`.
int frames_at(int frames, double fps, double out_fps) {
  return int(std::floor((frames - 1) / fps * out_fps + 1e-6)) + 1;
}
int nearest(double t, int frames, double fps) { return std::clamp(int(std::lround(t * fps)), 0, frames - 1); }

struct RobotStream {
  const RobotModel* model = nullptr;
  int frames = 0;
  double fps = 30;
  std::vector<Eigen::Vector3d> link;  // frames x links, world (lifted, offset)
  std::vector<float> proximity;       // frames x nq
  std::string label;
  const Eigen::Vector3d& at(int t, int l) const { return link[size_t(t) * model->links.size() + l]; }
};

// lift: set to the upward shift applied so the robot stands on the floor.
RobotStream robot_stream(const RobotModel& model, const Trajectory& tr, Eigen::Vector3d& lift) {
  if (tr.frames() <= 0) throw std::invalid_argument("render: the robot trajectory has no frames");
  if (tr.q.rows() != model.nq() || tr.q.cols() != tr.frames())
    throw std::invalid_argument("render: the trajectory has " + std::to_string(tr.q.rows()) + " joints x " +
                                std::to_string(tr.q.cols()) + " frames; " + model.name + " has " +
                                std::to_string(model.nq()) + " joints and the trajectory " + std::to_string(tr.frames()) +
                                " root poses");
  if (!(tr.fps > 0) || !std::isfinite(tr.fps)) throw std::invalid_argument("render: the trajectory's fps must be positive");
  RobotStream r;
  r.model = &model;
  r.frames = tr.frames();
  r.fps = tr.fps;
  r.label = model.name;
  RobotData data(model);
  Eigen::VectorXd q(model.nq());
  const size_t L = model.links.size();
  r.link.resize(size_t(r.frames) * L);
  r.proximity.resize(size_t(r.frames) * model.nq());
  for (int t = 0; t < r.frames; ++t) {
    q = tr.q.col(t);
    if (!q.allFinite() || !tr.base[t].p.allFinite() || !tr.base[t].R.allFinite())
      throw std::invalid_argument("render: trajectory frame " + std::to_string(t) + " is not finite");
    forward_kinematics(model, data, tr.base[t], q);
    for (size_t l = 0; l < L; ++l) r.link[t * L + l] = data.link_pose[l].p;
    for (int j = 0; j < model.nq(); ++j) r.proximity[size_t(t) * model.nq() + j] = float(limit_proximity(model.joints[j], q[j]));
  }
  // Fixed-base robots hang from the identity root: stand them on the floor.
  double lowest = INFINITY;
  for (const auto& p : r.link) lowest = std::min(lowest, p.z());
  lift = Eigen::Vector3d(0, 0, lowest < 0 ? -lowest : 0.0);
  for (auto& p : r.link) p += lift;
  return r;
}

void y_extent(const std::vector<Eigen::Vector3d>& pts, double& lo, double& hi) {
  lo = INFINITY, hi = -INFINITY;
  for (const auto& p : pts)
    if (p.allFinite()) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
}

class SideBySidePainter : public FramePainter {
 public:
  SideBySidePainter(const HumanFrames* human, const RobotModel* robot, const Trajectory* trajectory, const RenderOptions& o)
      : o_(o), size_(o.height) {
    if (human) human_ = aligned_to_robot_world(*human);
    if (robot) {
      if (!trajectory) throw std::invalid_argument("render: a robot needs a trajectory");
      robot_ = robot_stream(*robot, *trajectory, robot_offset_);
      if (!o.robot_label.empty()) robot_->label = o.robot_label;
    }
    // Human on the image's left (world -y as the camera looks from +x), robot on its right.
    if (human_ && robot_) {
      double hl, hh, rl, rh;
      y_extent(human_->positions, hl, hh);
      y_extent(robot_->link, rl, rh);
      human_offset_ = Eigen::Vector3d(0, -0.5 * kGap - hh, 0);
      robot_offset_ += Eigen::Vector3d(0, 0.5 * kGap - rl, 0);
      for (auto& p : human_->positions) p += human_offset_;
      for (auto& p : robot_->link) p += Eigen::Vector3d(0, 0.5 * kGap - rl, 0);
    }
    frames_ = 0;
    if (human_) frames_ = std::max(frames_, frames_at(human_->frames, human_->fps, o.fps));
    if (robot_) frames_ = std::max(frames_, frames_at(robot_->frames, robot_->fps, o.fps));

    std::vector<Eigen::Vector3d> all;
    if (human_) all.insert(all.end(), human_->positions.begin(), human_->positions.end());
    if (robot_) all.insert(all.end(), robot_->link.begin(), robot_->link.end());
    Eigen::Vector2d lo(INFINITY, INFINITY), hi = -lo;
    for (const auto& p : all)
      if (p.allFinite()) lo = lo.cwiseMin(p.head<2>()), hi = hi.cwiseMax(p.head<2>());
    // The floor under the figures (their shadows) is part of the picture; the grid around it
    // is drawn wherever it falls, so it does not push the figures into a corner.
    const size_t n_fig = all.size();
    for (size_t i = 0; i < n_fig; ++i)
      if (all[i].allFinite()) all.emplace_back(all[i].x(), all[i].y(), 0.0);
    for (double x : {lo.x() - 0.1, hi.x() + 0.1})
      for (double y : {lo.y() - 0.1, hi.y() + 0.1}) all.emplace_back(x, y, 0.0);
    const Sizes s(o.height);
    video_cam_ = frame_points(all, o.view, cv::Rect(0, s.header(), o.width, o.height - s.header() - s.footer()), o.width,
                              o.height, s.margin());
    // Tiles: the top band is left to the sheet's "frame i  t s" stamp (infer/render/render_loop.h).
    const int stamp = tile_stamp_band(o.height);
    tile_cam_ = frame_points(all, o.view, cv::Rect(0, stamp, o.width, o.height - stamp), o.width, o.height, s.margin() / 2);
    double dmin = INFINITY, dmax = -INFINITY;
    for (const auto& p : all)
      if (p.allFinite()) dmin = std::min(dmin, view_depth(video_cam_, p)), dmax = std::max(dmax, view_depth(video_cam_, p));
    depth_near_ = dmin, depth_far_ = dmax;
    const double radius = 0.5 * (hi - lo).norm(), pad = std::clamp(0.5 * radius, 0.5, 1.0);
    grid_lo_ = lo.array() - pad, grid_hi_ = hi.array() + pad;
    video_bg_ = background(video_cam_);
    tile_bg_ = background(tile_cam_);
    // Labels sit on the floor in front of each figure's footprint.
    if (human_) human_anchor_ = footprint_front(human_->positions);
    if (robot_) robot_anchor_ = footprint_front(robot_->link);
  }

  int frames() const override { return frames_; }
  double time_of(int i) const override { return i / o_.fps; }
  const data::Camera& video_camera() const { return video_cam_; }
  const Eigen::Vector3d& human_offset() const { return human_offset_; }
  const Eigen::Vector3d& robot_offset() const { return robot_offset_; }

  void frame(int i, cv::Mat& out) override {
    video_bg_.copyTo(out);
    figures(i, out, video_cam_, 1.0);
    const Sizes s(o_.height);
    darken(out, cv::Rect(0, 0, out.cols, s.header()), 0.45);
    darken(out, cv::Rect(0, out.rows - s.footer(), out.cols, s.footer()), 0.45);
    const int base = int(std::lround(s.header() * 0.66));
    if (!o_.title.empty()) draw_text(out, o_.title, {s.margin() / 2, base}, s.title(), pal_.text, 0, true);
    char right[96];
    std::snprintf(right, sizeof right, "frame %d / %d    %.2f s", i, frames_ - 1, time_of(i));
    draw_text(out, right, {out.cols - s.margin() / 2, base}, s.text() * 1.1, pal_.text, 1.0);
    cv::Mat band = out(cv::Rect(0, out.rows - s.footer(), out.cols, s.footer()));
    legend(band);
  }

  void tile(int i, cv::Mat& out) override {
    tile_bg_.copyTo(out);
    figures(i, out, tile_cam_, 2.0);
  }

  void sheet_header(cv::Mat& band, int shown) override {
    band.setTo(cv::Scalar(30, 26, 24));
    const double sc = band.rows / 60.0;
    const int base = int(std::lround(band.rows * 0.64));
    int x = int(16 * sc);
    if (!o_.title.empty()) x += draw_text(band, o_.title, {x, base}, 0.85 * sc, pal_.text, 0, true) + int(24 * sc);
    char info[128];
    std::snprintf(info, sizeof info, "%d of %d frames, %.1f s at %g fps", shown, frames_, (frames_ - 1) / o_.fps, o_.fps);
    draw_text(band, info, {x, base}, 0.6 * sc, pal_.muted);
  }

  void sheet_legend(cv::Mat& band) override {
    band.setTo(cv::Scalar(30, 26, 24));
    legend(band);
  }

 private:
  RenderOptions o_;
  Sizes size_;
  Palette pal_;
  std::optional<HumanFrames> human_;
  std::optional<RobotStream> robot_;
  int frames_ = 0;
  Eigen::Vector3d human_offset_ = Eigen::Vector3d::Zero(), robot_offset_ = Eigen::Vector3d::Zero();
  data::Camera video_cam_, tile_cam_;
  double depth_near_ = 0, depth_far_ = 0;
  Eigen::Array2d grid_lo_, grid_hi_;
  cv::Mat video_bg_, tile_bg_;
  Eigen::Vector3d human_anchor_, robot_anchor_;
  Scene3d scene_, shadows_;

  cv::Mat background(const data::Camera& cam) const {
    cv::Mat bg(o_.height, o_.width, CV_8UC3);
    fill_gradient(bg, pal_.background_top, pal_.background_bottom);
    draw_floor_grid(bg, cam, grid_lo_.x(), grid_hi_.x(), grid_lo_.y(), grid_hi_.y(), kGridSpacing, pal_.grid,
                    pal_.grid_major, 2);
    return bg;
  }

  static Eigen::Vector3d footprint_front(const std::vector<Eigen::Vector3d>& pts) {
    double xmax = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (const auto& p : pts)
      if (p.allFinite()) xmax = std::max(xmax, p.x()), ylo = std::min(ylo, p.y()), yhi = std::max(yhi, p.y());
    return {xmax + 0.15, 0.5 * (ylo + yhi), 0.0};
  }

  cv::Scalar human_colour(int a, int b) const {
    const int side = human_->side.empty() ? 0 : (human_->side[a] != 0 ? human_->side[a] : human_->side[b]);
    return side > 0 ? pal_.human_left : side < 0 ? pal_.human_right : pal_.human_centre;
  }

  // Both figures at output frame i; label_scale enlarges the labels of tiles (they are shrunk).
  void figures(int i, cv::Mat& out, const data::Camera& cam, double label_scale) {
    const double t = time_of(i);
    const Sizes s(o_.height);
    scene_.clear();
    shadows_.clear();
    scene_.depth_near = depth_near_, scene_.depth_far = depth_far_, scene_.far_dim = 0.72;
    shadows_.depth_near = shadows_.depth_far = 0;
    auto floor_of = [](Eigen::Vector3d p) { return p.z() = 0, p; };
    if (human_) {
      const int f = nearest(t, human_->frames, human_->fps);
      std::vector<char> used(human_->num_keypoints(), 0);
      for (const auto& [a, b] : human_->edges) {
        const Eigen::Vector3d &pa = human_->at(f, a), &pb = human_->at(f, b);
        scene_.segments.push_back({pa, pb, human_colour(a, b), s.line()});
        shadows_.segments.push_back({floor_of(pa), floor_of(pb), pal_.shadow, s.line() + 2});
        used[a] = used[b] = 1;
      }
      for (int k = 0; k < human_->num_keypoints(); ++k)
        if (used[k]) scene_.dots.push_back({human_->at(f, k), human_colour(k, k), s.dot(), pal_.joint_outline, 0});
    }
    if (robot_) {
      const RobotModel& m = *robot_->model;
      const int f = nearest(t, robot_->frames, robot_->fps);
      for (size_t l = 1; l < m.links.size(); ++l) {
        const int p = m.links[l].parent;
        if (p < 0) continue;
        const Eigen::Vector3d &a = robot_->at(f, p), &b = robot_->at(f, int(l));
        if ((a - b).squaredNorm() < 1e-8) continue;
        scene_.segments.push_back({a, b, pal_.robot_link, s.line() + 1});
        shadows_.segments.push_back({floor_of(a), floor_of(b), pal_.shadow, s.line() + 3});
      }
      for (int j = 0; j < m.nq(); ++j) {
        const double prox = robot_->proximity[size_t(f) * m.nq() + j];
        scene_.dots.push_back({robot_->at(f, m.joints[j].link), proximity_colour(prox), s.joint(), pal_.joint_outline, 2});
      }
    }
    shadows_.draw(out, cam);
    scene_.draw(out, cam);
    std::vector<Eigen::Vector2d> px;
    std::vector<Eigen::Vector3d> anchors;
    std::vector<std::string> labels;
    if (human_) anchors.push_back(human_anchor_), labels.push_back(o_.human_label);
    if (robot_) anchors.push_back(robot_anchor_), labels.push_back(robot_->label);
    project_points(cam, anchors, px);
    for (size_t k = 0; k < px.size(); ++k) {
      if (!px[k].allFinite()) continue;
      const int bottom = label_scale > 1 ? out.rows : out.rows - s.footer();  // tiles have no legend band
      const int y = std::min(int(px[k].y() + 26 * s.k * label_scale), bottom - int(8 * s.k * label_scale));
      draw_text(out, labels[k], {int(px[k].x()), y}, s.text() * 1.1 * label_scale, pal_.text, 0.5);
    }
  }

  // Left to right: the human's side colours, the robot's links, the limit-proximity scale, the grid.
  void legend(cv::Mat& band) const {
    const double sc = band.rows / 48.0, ts = 0.5 * sc;
    const int mid = band.rows / 2, base = mid + int(6 * sc), sw = int(26 * sc), pad = int(10 * sc);
    int x = int(16 * sc);
    auto swatch = [&](const cv::Scalar& c, int thick) {
      cv::line(band, {x, mid}, {x + sw, mid}, c, thick, cv::LINE_AA);
      x += sw + pad / 2;
    };
    auto text = [&](const std::string& s, const cv::Scalar& c) { x += draw_text(band, s, {x, base}, ts, c) + pad; };
    if (human_) {
      swatch(pal_.human_left, std::max(2, int(4 * sc)));
      text("human left", pal_.text);
      swatch(pal_.human_right, std::max(2, int(4 * sc)));
      text("right", pal_.text);
      x += pad;
    }
    if (robot_) {
      swatch(pal_.robot_link, std::max(2, int(5 * sc)));
      text("robot links", pal_.text);
      x += pad;
      text("joint limit proximity:", pal_.text);
      text("mid-range", pal_.muted);
      const int bw = int(120 * sc);
      draw_proximity_bar(band, cv::Rect(x, mid - int(7 * sc), bw, int(14 * sc)));
      x += bw + pad;
      text("at limit", pal_.muted);
      x += pad;
    }
    text("grid 0.5 m", pal_.muted);
  }
};

}  // namespace

FrameView side_by_side_frame(const HumanFrames* human, const RobotModel* robot, const Trajectory* trajectory,
                             const RenderOptions& options, int frame) {
  if (!human && !robot) throw std::invalid_argument("render: nothing to draw (no human, no robot)");
  validate_sizes(options);  // no file is written
  SideBySidePainter painter(human, robot, trajectory, options);
  FrameView v;
  v.frames = painter.frames();
  v.image = cv::Mat(options.height, options.width, CV_8UC3);
  painter.frame(std::clamp(frame, 0, v.frames - 1), v.image);
  v.camera = painter.video_camera();
  v.human_offset = painter.human_offset();
  v.robot_offset = painter.robot_offset();
  return v;
}

RenderSummary render_side_by_side(const HumanFrames& human, const RobotModel& robot, const Trajectory& trajectory,
                                  const RenderOptions& options, const std::string& mp4_path, const std::string& png_path) {
  validate_options(options, mp4_path, png_path);
  SideBySidePainter painter(&human, &robot, &trajectory, options);
  return run_render(painter, options, mp4_path, png_path);
}

RenderSummary render_human(const HumanFrames& human, const RenderOptions& options, const std::string& mp4_path,
                           const std::string& png_path) {
  validate_options(options, mp4_path, png_path);
  SideBySidePainter painter(&human, nullptr, nullptr, options);
  return run_render(painter, options, mp4_path, png_path);
}

RenderSummary render_robot(const RobotModel& robot, const Trajectory& trajectory, const RenderOptions& options,
                           const std::string& mp4_path, const std::string& png_path) {
  validate_options(options, mp4_path, png_path);
  SideBySidePainter painter(nullptr, &robot, &trajectory, options);
  return run_render(painter, options, mp4_path, png_path);
}

}  // namespace stickbot::infer::render
