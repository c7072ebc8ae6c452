#include "data/savgol.h"

#include <Eigen/Dense>
#include <cmath>

#include "data/error.h"

namespace stickbot::data {

std::vector<double> savgol_weights(int window, int order) {
  if (window < 1 || window % 2 == 0) fail("Savitzky-Golay window must be odd and positive, got " + std::to_string(window));
  if (order < 0 || order >= window) fail("Savitzky-Golay order must be in [0, window), got " + std::to_string(order));
  const int half = window / 2;
  Eigen::MatrixXd A(window, order + 1);
  for (int i = 0; i < window; ++i)
    for (int p = 0; p <= order; ++p) A(i, p) = std::pow(double(i - half) / std::max(1, half), p);
  // coefficients c = pinv(A) y; the value at position x is v(x)^T c
  const Eigen::MatrixXd pinv = A.completeOrthogonalDecomposition().pseudoInverse();
  std::vector<double> w(size_t(window) * window);
  for (int pos = 0; pos < window; ++pos) {
    Eigen::RowVectorXd v(order + 1);
    for (int p = 0; p <= order; ++p) v[p] = std::pow(double(pos - half) / std::max(1, half), p);
    const Eigen::RowVectorXd row = v * pinv;
    for (int i = 0; i < window; ++i) w[size_t(pos) * window + i] = row[i];
  }
  return w;
}

void savgol_series(double* x, int n, int stride, const std::vector<double>& w, int window, double* y) {
  if (n < window) return;
  const int half = window / 2;
  for (int t = 0; t < n; ++t) {
    int first = t - half, pos = half;
    if (first < 0) {
      pos = t;
      first = 0;
    } else if (first + window > n) {
      first = n - window;
      pos = t - first;
    }
    const double* wr = w.data() + size_t(pos) * window;
    double s = 0;
    for (int i = 0; i < window; ++i) s += wr[i] * x[size_t(first + i) * stride];
    y[t] = s;
  }
  for (int t = 0; t < n; ++t) x[size_t(t) * stride] = y[t];
}

void savgol_points(std::vector<Eigen::Vector3d>& P, int T, int K, int window, int order) {
  const std::vector<double> w = savgol_weights(window, order);
  std::vector<double> scratch(static_cast<size_t>(T));
  for (int k = 0; k < K; ++k) {
    int t = 0;
    while (t < T) {  // smooth each run of valid samples on its own
      while (t < T && !P[size_t(t) * K + k].allFinite()) ++t;
      const int start = t;
      while (t < T && P[size_t(t) * K + k].allFinite()) ++t;
      if (t - start < window) continue;
      for (int a = 0; a < 3; ++a)
        savgol_series(P[size_t(start) * K + k].data() + a, t - start, 3 * K, w, window, scratch.data());
    }
  }
}

}  // namespace stickbot::data
