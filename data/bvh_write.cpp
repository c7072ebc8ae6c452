#include <charconv>

#include "data/atomic_file.h"
#include "data/bvh.h"
#include "data/error.h"
#include "data/rotation.h"

namespace stickbot::data {

namespace {

void put_number(std::string& out, double v) {
  if (v == 0) v = 0;  // no "-0"
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

const char* kChannelNames[6] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};

}  // namespace

std::string format_bvh(const BvhClip& b, double mpu) {
  if (!(mpu > 0)) fail("BVH writer: metres per unit must be positive");
  const Skeleton& s = b.skeleton;
  const int J = s.size();
  const auto kids = s.children();
  std::string out = "HIERARCHY\n";
  // iterative depth-first writing with explicit close braces
  std::vector<std::pair<int, int>> stack{{0, 0}};  // joint, state (0 = open, 1 = close)
  std::vector<int> depth(J, 0);
  while (!stack.empty()) {
    auto [j, state] = stack.back();
    stack.pop_back();
    const std::string ind = std::string(size_t(depth[j]), '\t');
    if (state == 1) {
      out += ind + "}\n";
      continue;
    }
    if (j == 0) out += "ROOT " + s.joints[j].name + "\n";
    else if (b.end_site[j]) out += ind + "End Site\n";
    else out += ind + "JOINT " + s.joints[j].name + "\n";
    out += ind + "{\n" + ind + "\tOFFSET";
    for (int i = 0; i < 3; ++i) {
      out += ' ';
      put_number(out, s.joints[j].offset[i] / mpu);
    }
    out += '\n';
    if (!b.end_site[j]) {
      out += ind + "\tCHANNELS " + std::to_string(b.channels[j].size());
      for (int k : b.channels[j]) out += std::string(" ") + kChannelNames[k];
      out += '\n';
    }
    stack.push_back({j, 1});
    for (auto k = kids[j].rbegin(); k != kids[j].rend(); ++k) {
      depth[*k] = depth[j] + 1;
      stack.push_back({*k, 0});
    }
  }
  out += "MOTION\nFrames: " + std::to_string(b.frames) + "\nFrame Time: ";
  put_number(out, b.frame_time);
  out += '\n';
  std::vector<double> scale(b.num_channels);
  for (int j = 0; j < J; ++j)
    for (size_t i = 0; i < b.channels[j].size(); ++i)
      scale[b.first_channel[j] + i] = b.channels[j][i] < 3 ? 1.0 / mpu : 1.0 / kDeg;
  out.reserve(out.size() + size_t(b.frames) * b.num_channels * 12);
  for (int t = 0; t < b.frames; ++t) {
    const double* row = b.values.data() + size_t(t) * b.num_channels;
    for (int k = 0; k < b.num_channels; ++k) {
      if (k) out += ' ';
      put_number(out, row[k] * scale[k]);
    }
    out += '\n';
  }
  return out;
}

void write_bvh(const std::string& path, const BvhClip& b, double mpu) { write_file_atomic(path, format_bvh(b, mpu)); }

BvhClip bvh_from_clip(const SkeletalClip& clip, const std::string& order) {
  int axes[3];
  if (order.size() != 3) fail("BVH rotation order must be 3 letters such as ZXY, got '" + order + "'");
  for (int i = 0; i < 3; ++i) {
    const char ch = char(order[i] | 0x20);
    if (ch < 'x' || ch > 'z') fail("BVH rotation order must use X, Y, Z, got '" + order + "'");
    axes[i] = ch - 'x';
  }
  if (axes[0] == axes[1] || axes[1] == axes[2] || axes[0] == axes[2])
    fail("BVH rotation order must name three different axes, got '" + order + "'");
  const Skeleton& s = clip.skeleton;
  const Motion& m = clip.motion;
  const int J = s.size();
  if (m.joints != J) fail("BVH writer: motion and skeleton disagree on the joint count");
  if (!(m.fps > 0)) fail("BVH writer: motion has no frame rate");
  BvhClip b;
  b.source = clip.source;
  b.skeleton = s;
  b.frames = m.frames;
  b.frame_time = 1.0 / m.fps;
  const auto kids = s.children();
  const bool trans = !m.joint_translation.empty();
  b.channels.resize(J);
  b.end_site.resize(J);
  b.first_channel.resize(J);
  for (int j = 0; j < J; ++j) {
    b.end_site[j] = j > 0 && kids[j].empty();
    if (b.end_site[j]) continue;
    if (j == 0 || trans) b.channels[j] = {kXpos, kYpos, kZpos};
    for (int a : axes) b.channels[j].push_back(3 + a);
  }
  for (int j = 0; j < J; ++j) {
    b.first_channel[j] = b.num_channels;
    b.num_channels += int(b.channels[j].size());
  }
  b.values.assign(size_t(b.frames) * b.num_channels, 0.0);
  for (int j = 0; j < J; ++j) {
    if (b.end_site[j]) continue;
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    for (int t = 0; t < m.frames; ++t) {  // sequential per joint: Euler continuity follows the previous frame
      double* row = b.values.data() + size_t(t) * b.num_channels + b.first_channel[j];
      int k = 0;
      if (j == 0 || trans) {
        const Eigen::Vector3d tr = j == 0 ? m.root_translation[t] : m.joint_translation[size_t(t) * J + j];
        for (int i = 0; i < 3; ++i) row[k++] = tr[i];
      }
      prev = euler_from_matrix(m.at(t, j).toRotationMatrix(), axes, prev);
      for (int i = 0; i < 3; ++i) row[k++] = prev[i];
    }
  }
  return b;
}

}  // namespace stickbot::data
