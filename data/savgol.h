// data/savgol.h — Savitzky-Golay smoothing (least-squares polynomial of `order` over an odd
// `window` of samples).
//
// Contract
//   savgol_weights(window, order)[pos * window + i]: weight of window sample i for the value at
//   window position pos (pos = window/2 is the centred filter; the others serve the edges, which
//   are fitted over the first/last full window, like scipy's mode="interp").
//   savgol_points smooths every coordinate of points[t * K + k] in place; runs containing NaN are
//   smoothed piecewise (a window never spans a missing sample; runs shorter than the window are
//   left as they are). window odd, order < window; otherwise DataError.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace stickbot::data {

std::vector<double> savgol_weights(int window, int order);
void savgol_series(double* x, int n, int stride, const std::vector<double>& weights, int window, double* scratch);
void savgol_points(std::vector<Eigen::Vector3d>& points, int frames, int K, int window, int order);

}  // namespace stickbot::data
