// nn/parallel.h — the one way nn/ runs an elementwise loop on several threads.
//
// parallel_columns(cols, rows, fn) calls fn(c0, c1) on disjoint column ranges covering
// [0, cols). Work below ~64k elements, or a call made inside a parallel region, runs on the
// calling thread: no nested OpenMP, and tiny batches do not pay for a fork/join. Ranges depend
// only on (cols, thread count), and every column's result depends only on that column, so the
// result is the same for any thread count.
#pragma once

#include <omp.h>

#include <algorithm>

#include "nn/tensor.h"

namespace stickbot::nn {

constexpr Index kParallelMinElements = Index(1) << 16;

template <class F>
void parallel_columns(Index cols, Index rows, F&& fn) {
  const int nt = omp_get_max_threads();
  if (nt <= 1 || cols < 2 || cols * rows < kParallelMinElements || omp_in_parallel()) {
    fn(Index(0), cols);
    return;
  }
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num(), n = omp_get_num_threads();
    const Index c0 = cols * t / n, c1 = cols * (t + 1) / n;
    if (c1 > c0) fn(c0, c1);
  }
}

// The same over a flat array of n elements split into chunks aligned to 16 elements.
template <class F>
void parallel_range(Index n, F&& fn) {
  const int nt = omp_get_max_threads();
  if (nt <= 1 || n < kParallelMinElements || omp_in_parallel()) {
    fn(Index(0), n);
    return;
  }
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num(), k = omp_get_num_threads();
    const Index i0 = (n * t / k) & ~Index(15), i1 = t + 1 == k ? n : (n * (t + 1) / k) & ~Index(15);
    if (i1 > i0) fn(i0, i1);
  }
}

// Sum of fn(i0, i1) over the chunks of [0, n), added in chunk order: bit-identical for a given
// thread count (a floating-point sum's rounding depends on its grouping).
template <class F>
double parallel_sum(Index n, F&& fn) {
  const int nt = omp_get_max_threads();
  if (nt <= 1 || n < kParallelMinElements || omp_in_parallel()) return fn(Index(0), n);
  double partial[256] = {0};
  const int k = std::min(nt, 256);
#pragma omp parallel num_threads(k)
  {
    const int t = omp_get_thread_num(), m = omp_get_num_threads();
    const Index i0 = n * t / m, i1 = n * (t + 1) / m;
    if (i1 > i0) partial[t] = fn(i0, i1);
  }
  double s = 0;
  for (int t = 0; t < k; ++t) s += partial[t];
  return s;
}

}  // namespace stickbot::nn
