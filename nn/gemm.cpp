#include "nn/gemm.h"

#include <omp.h>

#include <cstdlib>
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
inline void blas(CBLAS_TRANSPOSE ta, CBLAS_TRANSPOSE tb, int m, int n, int k, float alpha,
                 const float* A, int lda, const float* B, int ldb, float beta, float* C, int ldc) {
  cblas_sgemm(CblasColMajor, ta, tb, m, n, k, alpha, A, lda, B, ldb, beta, C, ldc);
}
inline void blas(CBLAS_TRANSPOSE ta, CBLAS_TRANSPOSE tb, int m, int n, int k, double alpha,
                 const double* A, int lda, const double* B, int ldb, double beta, double* C,
                 int ldc) {
  cblas_dgemm(CblasColMajor, ta, tb, m, n, k, alpha, A, lda, B, ldb, beta, C, ldc);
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

template <class T>
void gemm_nn(MRef<T> C, const CRef<T>& A, const CRef<T>& B, T beta) {
  eigen_assert(C.rows() == A.rows() && C.cols() == B.cols() && A.cols() == B.rows());
  if (C.size() == 0) return;
#ifdef STICKBOT_HAVE_BLAS
  if (g_backend == GemmBackend::Blas && A.cols() > 0) {
    blas(CblasNoTrans, CblasNoTrans, int(C.rows()), int(C.cols()), int(A.cols()), T(1), A.data(),
         int(A.outerStride()), B.data(), int(B.outerStride()), beta, C.data(), int(C.outerStride()));
    return;
  }
#endif
  eigen_assign(C, A * B, beta);
}

template <class T>
void gemm_tn(MRef<T> C, const CRef<T>& A, const CRef<T>& B, T beta) {
  eigen_assert(C.rows() == A.cols() && C.cols() == B.cols() && A.rows() == B.rows());
  if (C.size() == 0) return;
#ifdef STICKBOT_HAVE_BLAS
  if (g_backend == GemmBackend::Blas && A.rows() > 0) {
    blas(CblasTrans, CblasNoTrans, int(C.rows()), int(C.cols()), int(A.rows()), T(1), A.data(),
         int(A.outerStride()), B.data(), int(B.outerStride()), beta, C.data(), int(C.outerStride()));
    return;
  }
#endif
  eigen_assign(C, A.transpose() * B, beta);
}

template <class T>
void gemm_nt(MRef<T> C, const CRef<T>& A, const CRef<T>& B, T beta) {
  eigen_assert(C.rows() == A.rows() && C.cols() == B.rows() && A.cols() == B.cols());
  if (C.size() == 0) return;
#ifdef STICKBOT_HAVE_BLAS
  if (g_backend == GemmBackend::Blas && A.cols() > 0) {
    blas(CblasNoTrans, CblasTrans, int(C.rows()), int(C.cols()), int(A.cols()), T(1), A.data(),
         int(A.outerStride()), B.data(), int(B.outerStride()), beta, C.data(), int(C.outerStride()));
    return;
  }
#endif
  eigen_assign(C, A * B.transpose(), beta);
}

template void gemm_nn<float>(MRef<float>, const CRef<float>&, const CRef<float>&, float);
template void gemm_nn<double>(MRef<double>, const CRef<double>&, const CRef<double>&, double);
template void gemm_tn<float>(MRef<float>, const CRef<float>&, const CRef<float>&, float);
template void gemm_tn<double>(MRef<double>, const CRef<double>&, const CRef<double>&, double);
template void gemm_nt<float>(MRef<float>, const CRef<float>&, const CRef<float>&, float);
template void gemm_nt<double>(MRef<double>, const CRef<double>&, const CRef<double>&, double);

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
  omp_set_num_threads(n);
  Eigen::setNbThreads(n);
#ifdef STICKBOT_HAVE_BLAS
  openblas_set_num_threads(n);
#endif
}

int threads() { return g_threads > 0 ? g_threads : default_threads(); }

}  // namespace stickbot::nn
