// infer/runtime/latency_histogram.h — percentiles of per-frame times without keeping every
// sample: log-spaced bins 1% wide from 0.1 us to 100 s (percentiles good to 1%), exact maximum.
// add() does not allocate.
#pragma once

#include <vector>

namespace stickbot::infer {

class LatencyHistogram {
 public:
  LatencyHistogram();
  void add(double microseconds);
  long count() const { return count_; }
  double percentile(double p) const;  // p in [0, 100]; 0 when empty
  double max() const { return max_; }
  double mean() const { return count_ ? sum_ / double(count_) : 0.0; }

 private:
  std::vector<long> bins_;
  long count_ = 0;
  double max_ = 0, sum_ = 0;
};

}  // namespace stickbot::infer
