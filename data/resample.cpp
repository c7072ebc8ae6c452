#include "data/resample.h"

#include <cmath>

#include "data/error.h"
#include "data/rotation.h"

namespace stickbot::data {

int resampled_frames(int frames, double fps_in, double fps_out) {
  if (!(fps_in > 0) || !(fps_out > 0)) fail("resampling needs positive frame rates");
  if (frames <= 0) return 0;
  return int(std::floor((frames - 1) * fps_out / fps_in + 1e-9)) + 1;
}

double source_position(int i, double fps_in, double fps_out) {
  const double ratio = fps_in / fps_out;
  const double r = std::round(ratio);
  if (std::abs(ratio - r) < 1e-9) return double(i) * r;  // exact frames for integer ratios
  return double(i) * ratio;
}

namespace {

struct Bracket {
  int a;
  double s;
};
Bracket bracket(int i, int frames, double fps_in, double fps_out) {
  double x = source_position(i, fps_in, fps_out);
  if (x > frames - 1) x = frames - 1;
  int a = int(std::floor(x));
  double s = x - a;
  if (a >= frames - 1) {
    a = frames - 1;
    s = 0;
  }
  if (s < 1e-12) s = 0;
  return {a, s};
}

}  // namespace

void resample_points(const std::vector<Eigen::Vector3d>& in, int T, int K, double fi, double fo, std::vector<Eigen::Vector3d>& out) {
  const int N = resampled_frames(T, fi, fo);
  out.resize(size_t(N) * K);
  auto P = [&](int t, int k) -> const Eigen::Vector3d& { return in[size_t(t) * K + k]; };
  for (int i = 0; i < N; ++i) {
    const Bracket b = bracket(i, T, fi, fo);
    for (int k = 0; k < K; ++k) {
      Eigen::Vector3d& o = out[size_t(i) * K + k];
      if (b.s == 0) {
        o = P(b.a, k);
        continue;
      }
      const Eigen::Vector3d &p1 = P(b.a, k), &p2 = P(b.a + 1, k);
      if (!p1.allFinite() || !p2.allFinite()) {
        o.setConstant(NAN);
        continue;
      }
      const bool h0 = b.a > 0 && P(b.a - 1, k).allFinite(), h3 = b.a + 2 < T && P(b.a + 2, k).allFinite();
      if (!h0 || !h3) {
        o = (1 - b.s) * p1 + b.s * p2;
        continue;
      }
      const Eigen::Vector3d &p0 = P(b.a - 1, k), &p3 = P(b.a + 2, k);
      const double s = b.s, s2 = s * s, s3 = s2 * s;
      o = 0.5 * ((2 * p1) + (-p0 + p2) * s + (2 * p0 - 5 * p1 + 4 * p2 - p3) * s2 + (-p0 + 3 * p1 - 3 * p2 + p3) * s3);
    }
  }
}

void resample_linear(const std::vector<double>& in, int T, int C, double fi, double fo, std::vector<double>& out) {
  const int N = resampled_frames(T, fi, fo);
  out.resize(size_t(N) * C);
  for (int i = 0; i < N; ++i) {
    const Bracket b = bracket(i, T, fi, fo);
    for (int c = 0; c < C; ++c) {
      const double x1 = in[size_t(b.a) * C + c];
      out[size_t(i) * C + c] = b.s == 0 ? x1 : (1 - b.s) * x1 + b.s * in[size_t(b.a + 1) * C + c];
    }
  }
}

void resample_angles(const std::vector<double>& in, int T, int C, double fi, double fo, std::vector<double>& out) {
  const int N = resampled_frames(T, fi, fo);
  out.resize(size_t(N) * C);
  for (int i = 0; i < N; ++i) {
    const Bracket b = bracket(i, T, fi, fo);
    for (int c = 0; c < C; ++c) {
      const double x1 = in[size_t(b.a) * C + c];
      out[size_t(i) * C + c] = b.s == 0 ? x1 : wrap_angle(x1 + b.s * wrap_angle(in[size_t(b.a + 1) * C + c] - x1));
    }
  }
}

void resample_rotations(const std::vector<Eigen::Quaterniond>& in, int T, int C, double fi, double fo,
                        std::vector<Eigen::Quaterniond>& out) {
  const int N = resampled_frames(T, fi, fo);
  out.resize(size_t(N) * C);
  for (int i = 0; i < N; ++i) {
    const Bracket b = bracket(i, T, fi, fo);
    for (int c = 0; c < C; ++c) {
      const Eigen::Quaterniond& q1 = in[size_t(b.a) * C + c];
      out[size_t(i) * C + c] = b.s == 0 ? q1 : q1.slerp(b.s, in[size_t(b.a + 1) * C + c]);
    }
  }
}

void resample_mask(const std::vector<uint8_t>& in, int T, int C, double fi, double fo, std::vector<uint8_t>& out) {
  const int N = resampled_frames(T, fi, fo);
  out.resize(size_t(N) * C);
  const double ratio = fi / fo;
  for (int i = 0; i < N; ++i) {
    // every source frame that this output frame stands for (its half-interval either side)
    const double x = source_position(i, fi, fo);
    const int lo = std::max(0, int(std::ceil(x - ratio / 2 + 1e-9)));
    const int hi = std::min(T - 1, int(std::floor(x + ratio / 2 - 1e-9)));
    for (int c = 0; c < C; ++c) {
      uint8_t m = in[size_t(std::min(T - 1, int(std::floor(x)))) * C + c];
      for (int t = lo; t <= hi; ++t) m |= in[size_t(t) * C + c];
      out[size_t(i) * C + c] = m;
    }
  }
}

}  // namespace stickbot::data
