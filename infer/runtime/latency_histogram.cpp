#include "infer/runtime/latency_histogram.h"

#include <algorithm>
#include <cmath>

namespace stickbot::infer {

namespace {

constexpr double kLow = 0.1, kRatio = 1.01;
const double kLogRatio = std::log(kRatio);
constexpr int kBins = 2100;  // 0.1 us * 1.01^2100 > 100 s

}  // namespace

LatencyHistogram::LatencyHistogram() : bins_(kBins + 1, 0) {}

void LatencyHistogram::add(double us) {
  if (!(us >= 0)) us = 0;
  const int b = us <= kLow ? 0 : std::min(kBins, 1 + int(std::log(us / kLow) / kLogRatio));
  ++bins_[size_t(b)];
  ++count_;
  sum_ += us;
  max_ = std::max(max_, us);
}

double LatencyHistogram::percentile(double p) const {
  if (!count_) return 0;
  const double want = std::clamp(p, 0.0, 100.0) / 100.0 * double(count_);
  long seen = 0;
  for (int b = 0; b <= kBins; ++b) {
    seen += bins_[size_t(b)];
    if (double(seen) >= want && seen > 0) {
      // the bin's upper edge, never above the largest sample
      const double edge = b == 0 ? kLow : kLow * std::pow(kRatio, b);
      return std::min(edge, max_);
    }
  }
  return max_;
}

}  // namespace stickbot::infer
