#include "solvers/linalg/blas.h"

// OpenBLAS' cblas.h (libopenblas-dev; Debian's alternatives put it on the
// include path) declares the CBLAS calls and openblas_set/get_num_threads.
#include <cblas.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>

#include "base/parallel_for.h"
#include "solvers/linalg/lower_gram_kernel.h"

extern "C" {
// OpenBLAS internals (exported by its pthread build, used by its own fork
// handling; no public header declares them): re-read the OPENBLAS_*
// environment; stop the thread pool, which the next multi-threaded call
// starts again.
void openblas_read_env(void);
int blas_thread_shutdown_(void);
// LAPACK's Cholesky (OpenBLAS ships it; Debian 12 has no lapacke.h without
// liblapacke-dev, so the two Fortran symbols are declared here).
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda,
             int* info);
void dpotrs_(const char* uplo, const int* n, const int* nrhs, const double* a,
             const int* lda, double* b, const int* ldb, int* info);
}

namespace nullspace::internal {
namespace {

[[noreturn]] void ThrowLapackArgumentError(const char* routine, int info) {
  throw std::logic_error(std::string(routine) + ": argument " +
                         std::to_string(-info) + " is invalid");
}

std::mutex blas_threads_mutex;
int single_threaded_holders = 0;
int saved_blas_threads = 1;

// Whether the rank-k updates of `cols` columns go to the AVX-512 kernel.
// NULLSPACE_BLAS_ONLY=1 in the environment sends every block to OpenBLAS
// (to compare the two, and so that CI runs the fallback on an AVX-512
// machine too).
bool UseKernel(int cols) {
  static const bool available = [] {
    const char* blas_only = std::getenv("NULLSPACE_BLAS_ONLY");
    const bool refused = blas_only != nullptr && blas_only[0] != '\0' &&
                         std::string(blas_only) != "0";
    return !refused && LowerGramKernelAvailable();
  }();
  return available && cols <= kMaxKernelWeights;
}

}  // namespace

void AddNormalEquationsBlock(const double* a, int rows, int cols, int lda,
                             const double* y, double* c, int ldc, double* b) {
  if (UseKernel(cols)) {
    AddNormalEquationsAvx512(a, rows, cols, lda, y, c, ldc, b);
  } else {
    AddLowerGramBlas(a, rows, cols, lda, c, ldc);
    AddTransposeTimes(a, rows, cols, lda, y, b);
  }
}

void AddLowerGramBlas(const double* a, int rows, int cols, int lda, double* c,
                      int ldc) {
  if (rows <= 0 || cols <= 0) return;
  // Row-major A (rows × cols) is the column-major cols × rows matrix Aᵀ:
  // C += Aᵀ(Aᵀ)ᵀ is the no-transpose rank-k update of order cols.
  cblas_dsyrk(CblasColMajor, CblasLower, CblasNoTrans, cols, rows, 1.0, a, lda,
              1.0, c, ldc);
}

void AddTransposeTimes(const double* a, int rows, int cols, int lda,
                       const double* y, double* b) {
  if (rows <= 0 || cols <= 0 || y == nullptr) return;
  cblas_dgemv(CblasRowMajor, CblasTrans, rows, cols, 1.0, a, lda, y, 1, 1.0, b,
              1);
}

bool FactorCholeskyLower(double* a, int n, int lda) {
  if (n <= 0) return true;
  int info = 0;
  dpotrf_("L", &n, a, &lda, &info);
  // info < 0: argument −info was invalid (a bug here, not in the data);
  // info > 0: the leading minor of that order is not positive definite.
  if (info < 0) ThrowLapackArgumentError("dpotrf", info);
  return info == 0;
}

void SolveCholeskyLower(const double* l, int n, int lda, double* b) {
  if (n <= 0) return;
  const int one = 1;
  int info = 0;
  dpotrs_("L", &n, &one, l, &lda, b, &n, &info);
  if (info != 0) ThrowLapackArgumentError("dpotrs", info);
}

SingleThreadedBlas::SingleThreadedBlas() {
  std::lock_guard<std::mutex> lock(blas_threads_mutex);
  if (single_threaded_holders++ == 0) {
    saved_blas_threads = openblas_get_num_threads();
    openblas_set_num_threads(1);
  }
}

SingleThreadedBlas::~SingleThreadedBlas() {
  std::lock_guard<std::mutex> lock(blas_threads_mutex);
  if (--single_threaded_holders == 0) {
    openblas_set_num_threads(saved_blas_threads);
  }
}

BlasThreads::BlasThreads(int threads) {
  if (threads <= 0) return;
  std::lock_guard<std::mutex> lock(blas_threads_mutex);
  // Under a SingleThreadedBlas the count applies once the last one goes.
  if (single_threaded_holders > 0) {
    saved_ = saved_blas_threads;
    saved_blas_threads = threads;
  } else {
    saved_ = openblas_get_num_threads();
    openblas_set_num_threads(threads);
  }
}

BlasThreads::~BlasThreads() {
  if (saved_ <= 0) return;
  std::lock_guard<std::mutex> lock(blas_threads_mutex);
  if (single_threaded_holders > 0) {
    saved_blas_threads = saved_;
  } else {
    openblas_set_num_threads(saved_);
  }
}

void SetBlasThreads(int threads) {
  openblas_set_num_threads(ResolveThreads(threads));
}

void LimitBlasIdleSpinning() {
  if (std::getenv("OPENBLAS_THREAD_TIMEOUT") != nullptr) return;
  setenv("OPENBLAS_THREAD_TIMEOUT", "20", /*overwrite=*/0);
  openblas_read_env();
  blas_thread_shutdown_();
}

}  // namespace nullspace::internal
