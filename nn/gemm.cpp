#include "nn/gemm.h"

#include <omp.h>

#include <cstdlib>
#include <algorithm>
#include <cstring>
#include <stdexcept>

#ifdef STICKBOT_HAVE_BLAS
#include <cblas.h>
#endif

namespace stickbot::nn {

namespace {

GemmBackend initial_backend() {
#ifdef STICKBOT_HAVE_BLAS
  const char* e = std::getenv("STICKBOT_GEMM");
  if (e && std::strcmp(e, "eigen") == 0) return GemmBackend::Eigen;
  return GemmBackend::Blas;
#else
  return GemmBackend::Eigen;
#endif
}

GemmBackend g_backend = initial_backend();
int g_threads = 0;

#ifdef STICKBOT_HAVE_BLAS
inline void blas1(CBLAS_TRANSPOSE ta, CBLAS_TRANSPOSE tb, int m, int n, int k, float alpha, const float* A,
                  int lda, const float* B, int ldb, float beta, float* C, int ldc) {
  cblas_sgemm(CblasColMajor, ta, tb, m, n, k, alpha, A, lda, B, ldb, beta, C, ldc);
}
inline void blas1(CBLAS_TRANSPOSE ta, CBLAS_TRANSPOSE tb, int m, int n, int k, double alpha, const double* A,
                  int lda, const double* B, int ldb, double beta, double* C, int ldc) {
  cblas_dgemm(CblasColMajor, ta, tb, m, n, k, alpha, A, lda, B, ldb, beta, C, ldc);
}

// Below this many multiply-adds a GEMM runs on one thread: forking costs more than it saves.
constexpr double kParallelGemmWork = 1 << 18;

// One GEMM split into one slab per OpenMP thread, each a single-threaded BLAS call (OpenBLAS
// runs single-threaded inside a parallel region). OpenBLAS's own threading allocates its job
// table on every call; this does not allocate, and the split depends only on the thread
// count, so results are reproducible. The larger of M and N is split, in multiples of 16
// (a cache line of floats) so every slab runs the full-width kernel.
template <class T>
void blas(CBLAS_TRANSPOSE ta, CBLAS_TRANSPOSE tb, int m, int n, int k, T alpha, const T* A, int lda, const T* B,
          int ldb, T beta, T* C, int ldc) {
  const int nt = omp_get_max_threads();
  if (nt <= 1 || omp_in_parallel() || double(m) * n * k < kParallelGemmWork) {
    blas1(ta, tb, m, n, k, alpha, A, lda, B, ldb, beta, C, ldc);
    return;
  }
  const bool split_rows = m >= n;
  const int len = split_rows ? m : n;
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num(), p = omp_get_num_threads();
    auto edge = [&](int i) { return i == p ? len : std::min(len, (len * i / p + 8) / 16 * 16); };
    const int a = edge(t), b = edge(t + 1);
    if (b > a) {
      if (split_rows)  // rows a..b of op(A) and C
        blas1(ta, tb, b - a, n, k, alpha, ta == CblasNoTrans ? A + a : A + size_t(a) * lda, lda, B, ldb, beta,
              C + a, ldc);
      else  // columns a..b of op(B) and C
        blas1(ta, tb, m, b - a, k, alpha, A, lda, tb == CblasNoTrans ? B + size_t(a) * ldb : B + a, ldb, beta,
              C + size_t(a) * ldc, ldc);
    }
  }
}
#endif

// Empty products (k == 0) must still scale C by beta; BLAS does that, Eigen's path below too.
template <class T, class P>
void eigen_assign(MRef<T>& C, const P& product, T beta) {
  if (beta == T(0))
    C.noalias() = product;
  else {
    if (beta != T(1)) C *= beta;
    C.noalias() += product;
  }
}

}  // namespace

// One or two columns (streaming inference: batch 1, or a frame and its mirror): one
// matrix-vector product per column. Eigen's GEMV neither packs nor allocates, where a BLAS GEMM
// call packs A on every call; a recurrent step's A (e.g. 768 x 256) costs more to pack than to
// read twice (measured: the 2-stream lift_gru frame took 3x a 1-stream one with BLAS).
constexpr Index kGemvMaxColumns = 2;

template <class T, class P>
void gemv_assign(MRef<T>& C, Index j, const P& product, T beta) {
  auto c = C.col(j);
  if (beta == T(0)) c.noalias() = product;
  else {
    if (beta != T(1)) c *= beta;
    c.noalias() += product;
  }
}

template <class T>
void gemm_nn(MRef<T> C, const CRef<T>& A, const CRef<T>& B, T beta, T alpha) {
  eigen_assert(C.rows() == A.rows() && C.cols() == B.cols() && A.cols() == B.rows());
  if (C.size() == 0) return;
  if (C.cols() <= kGemvMaxColumns) {
    for (Index j = 0; j < C.cols(); ++j) gemv_assign(C, j, alpha * A * B.col(j), beta);
    return;
  }
#ifdef STICKBOT_HAVE_BLAS
  if (g_backend == GemmBackend::Blas && A.cols() > 0) {
    blas(CblasNoTrans, CblasNoTrans, int(C.rows()), int(C.cols()), int(A.cols()), alpha, A.data(),
         int(A.outerStride()), B.data(), int(B.outerStride()), beta, C.data(), int(C.outerStride()));
    return;
  }
#endif
  eigen_assign(C, alpha * A * B, beta);
}

template <class T>
void gemm_tn(MRef<T> C, const CRef<T>& A, const CRef<T>& B, T beta, T alpha) {
  eigen_assert(C.rows() == A.cols() && C.cols() == B.cols() && A.rows() == B.rows());
  if (C.size() == 0) return;
  if (C.cols() <= kGemvMaxColumns) {
    for (Index j = 0; j < C.cols(); ++j) gemv_assign(C, j, alpha * A.transpose() * B.col(j), beta);
    return;
  }
#ifdef STICKBOT_HAVE_BLAS
  if (g_backend == GemmBackend::Blas && A.rows() > 0) {
    blas(CblasTrans, CblasNoTrans, int(C.rows()), int(C.cols()), int(A.rows()), alpha, A.data(),
         int(A.outerStride()), B.data(), int(B.outerStride()), beta, C.data(), int(C.outerStride()));
    return;
  }
#endif
  eigen_assign(C, alpha * A.transpose() * B, beta);
}

template <class T>
void gemm_nt(MRef<T> C, const CRef<T>& A, const CRef<T>& B, T beta, T alpha) {
  eigen_assert(C.rows() == A.rows() && C.cols() == B.rows() && A.cols() == B.cols());
  if (C.size() == 0) return;
  if (C.cols() <= kGemvMaxColumns) {
    for (Index j = 0; j < C.cols(); ++j) gemv_assign(C, j, alpha * A * B.row(j).transpose(), beta);
    return;
  }
#ifdef STICKBOT_HAVE_BLAS
  if (g_backend == GemmBackend::Blas && A.cols() > 0) {
    blas(CblasNoTrans, CblasTrans, int(C.rows()), int(C.cols()), int(A.cols()), alpha, A.data(),
         int(A.outerStride()), B.data(), int(B.outerStride()), beta, C.data(), int(C.outerStride()));
    return;
  }
#endif
  eigen_assign(C, alpha * A * B.transpose(), beta);
}

template void gemm_nn<float>(MRef<float>, const CRef<float>&, const CRef<float>&, float, float);
template void gemm_nn<double>(MRef<double>, const CRef<double>&, const CRef<double>&, double, double);
template void gemm_tn<float>(MRef<float>, const CRef<float>&, const CRef<float>&, float, float);
template void gemm_tn<double>(MRef<double>, const CRef<double>&, const CRef<double>&, double, double);
template void gemm_nt<float>(MRef<float>, const CRef<float>&, const CRef<float>&, float, float);
template void gemm_nt<double>(MRef<double>, const CRef<double>&, const CRef<double>&, double, double);

GemmBackend gemm_backend() { return g_backend; }

void set_gemm_backend(GemmBackend b) {
#ifndef STICKBOT_HAVE_BLAS
  if (b == GemmBackend::Blas) throw std::runtime_error("stickbot was built without OpenBLAS");
#endif
  g_backend = b;
}

std::string gemm_backend_name() {
#ifdef STICKBOT_HAVE_BLAS
  if (g_backend == GemmBackend::Blas) return std::string("openblas-") + openblas_get_corename();
#endif
  return "eigen";
}

int default_threads() {
  if (const char* e = std::getenv("STICKBOT_THREADS")) {
    const int n = std::atoi(e);
    if (n > 0) return n;
  }
  return omp_get_max_threads();
}

void set_threads(int n) {
  if (n <= 0) n = default_threads();
  g_threads = n;
#ifdef STICKBOT_HAVE_BLAS
  // nn splits GEMMs over its own OpenMP threads (see blas()), inside which OpenBLAS runs on one.
  // OpenBLAS built with OpenMP implements openblas_set_num_threads with omp_set_num_threads, so
  // it must come first: called after, it would leave every parallel region on one thread.
  openblas_set_num_threads(1);
#endif
  omp_set_num_threads(n);
  Eigen::setNbThreads(n);
}

int threads() { return g_threads > 0 ? g_threads : default_threads(); }

}  // namespace stickbot::nn
