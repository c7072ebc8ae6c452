// nn/gemm.h — the matrix products of every layer go through here, so there is one place that
// decides how a GEMM runs (OpenBLAS when built with it, else Eigen) and one place to count them.
//
//   gemm_nn(C, A, B, beta, alpha):  C = alpha * A   * B   + beta * C
//   gemm_tn(C, A, B, beta, alpha):  C = alpha * A^T * B   + beta * C
//   gemm_nt(C, A, B, beta, alpha):  C = alpha * A   * B^T + beta * C
// C must already have the result's shape (the callers size their workspaces). A, B and C may be
// Mats, Maps or column blocks with unit inner stride; none may alias C.
//
// Threads: set_threads(n) sets OpenMP, Eigen and OpenBLAS to n threads. The default comes from
// STICKBOT_THREADS, else OpenMP's default. Call it outside parallel regions only.
#pragma once

#include <string>

#include "nn/tensor.h"

namespace stickbot::nn {

template <class T>
using CRef = Eigen::Ref<const Mat<T>, 0, Eigen::OuterStride<>>;
template <class T>
using MRef = Eigen::Ref<Mat<T>, 0, Eigen::OuterStride<>>;

template <class T>
void gemm_nn(MRef<T> C, const CRef<T>& A, const CRef<T>& B, T beta = T(0), T alpha = T(1));
template <class T>
void gemm_tn(MRef<T> C, const CRef<T>& A, const CRef<T>& B, T beta = T(0), T alpha = T(1));
template <class T>
void gemm_nt(MRef<T> C, const CRef<T>& A, const CRef<T>& B, T beta = T(0), T alpha = T(1));

enum class GemmBackend { Eigen, Blas };
// Blas when compiled with OpenBLAS unless STICKBOT_GEMM=eigen; can be switched at run time.
GemmBackend gemm_backend();
void set_gemm_backend(GemmBackend b);  // throws if Blas is not compiled in
std::string gemm_backend_name();       // "eigen" or "openblas-<core>"

void set_threads(int n);
int threads();
// STICKBOT_THREADS if set (>0), else the OpenMP default.
int default_threads();

}  // namespace stickbot::nn
