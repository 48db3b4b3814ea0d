// A block of rows' share of every normal-equations accumulation (by our
// AVX-512 kernel, solvers/linalg/lower_gram_kernel.h, or by OpenBLAS — the
// `libopenblas-dev` Debian package), the Cholesky solve of the ridge systems
// (OpenBLAS' LAPACK), and control of OpenBLAS' own threads.
//
//   AddNormalEquationsBlock(a.data(), rows, cols, cols, y.data(), c.data(),
//                           c.rows(), b.data());  // C += AᵀA, b += Aᵀy
//
// Threading: the accumulators run their own threads, each with its own
// partial sums, and call BLAS from each of them on blocks of rows. OpenBLAS
// would otherwise start its own threads inside every call as well (2
// threads per call on a 2-core machine → 4 busy threads, and OpenBLAS'
// pthread build serialises concurrent multi-threaded calls), so the
// accumulators hold a `SingleThreadedBlas` while their threads run: it sets
// OpenBLAS to one thread per call and restores the previous count when the
// last holder goes away (other BLAS users in the process, e.g. CHOLMOD under
// Ceres, keep OpenBLAS' default multi-threading).
//
// Invariant of the AᵀA output: entries (k, l) with k >= l of the
// column-major cols × cols matrix `c` receive Σ_r A(r,k)·A(r,l); entries
// above the diagonal are left untouched (mirror the lower triangle when
// done).
#ifndef NULLSPACE_SOLVERS_LINALG_BLAS_H_
#define NULLSPACE_SOLVERS_LINALG_BLAS_H_

namespace nullspace::internal {

// C += AᵀA (lower triangle) and b += Aᵀy. `a`: rows × cols, row-major, row
// r at a + r·lda (lda >= cols). `c`: column-major, column l at c + l·ldc
// (ldc >= cols). y has `rows` entries, b has `cols`. Up to
// kMaxKernelWeights columns on CPUs with AVX-512 by the kernel of
// solvers/linalg/lower_gram_kernel.h in one pass over the rows (faster there),
// otherwise by AddLowerGramBlas and AddTransposeTimes;
// NULLSPACE_BLAS_ONLY=1 in the environment makes it OpenBLAS always.
void AddNormalEquationsBlock(const double* a, int rows, int cols, int lda,
                             const double* y, double* c, int ldc, double* b);

// C += AᵀA alone by OpenBLAS' dsyrk, whatever the CPU (same layouts).
void AddLowerGramBlas(const double* a, int rows, int cols, int lda, double* c,
                      int ldc);

// b += Aᵀy alone by OpenBLAS' dgemv (same layouts; nothing when y is null).
void AddTransposeTimes(const double* a, int rows, int cols, int lda,
                       const double* y, double* b);

// Cholesky factorisation A = L Lᵀ of a symmetric positive definite n × n
// matrix (column-major, lower triangle read and overwritten by L; LAPACK
// dpotrf, blocked and multi-threaded unless a SingleThreadedBlas is held).
// Returns false when A is not (numerically) positive definite.
bool FactorCholeskyLower(double* a, int n, int lda);

// Solves L Lᵀ x = b in place for one right-hand side of n values (dpotrs),
// L from FactorCholeskyLower.
void SolveCholeskyLower(const double* l, int n, int lda, double* b);

// While at least one instance is alive, OpenBLAS runs every call on the
// calling thread only. Thread-safe; instances may overlap.
class SingleThreadedBlas {
 public:
  SingleThreadedBlas();
  ~SingleThreadedBlas();
  SingleThreadedBlas(const SingleThreadedBlas&) = delete;
  SingleThreadedBlas& operator=(const SingleThreadedBlas&) = delete;
};

// While alive, OpenBLAS' own thread count (for the calls outside
// SingleThreadedBlas) is `threads` — solver.threads of a problem file — and
// the previous count comes back after; threads <= 0 (auto) leaves the count
// as it is. Thread-safe; instances nest.
class BlasThreads {
 public:
  explicit BlasThreads(int threads);
  ~BlasThreads();
  BlasThreads(const BlasThreads&) = delete;
  BlasThreads& operator=(const BlasThreads&) = delete;

 private:
  int saved_ = 0;  // 0: nothing to restore
};

// For programs (app/main.cc), before any BLAS work: OpenBLAS' pthread build
// starts its threads when it is loaded, and after start-up and after every
// multi-threaded call they spin on sched_yield for 2^28 cycles (~0.1 s)
// before they sleep. On 2 cores that takes a core from the CSV parsing
// that follows start-up (docs/performance.md, "Measurements behind the
// code"). The accumulators call BLAS single-threaded, so
// OpenBLAS' threads only serve the odd large call (a Cholesky factor of
// thousands of weights, CHOLMOD under Ceres): this sets their spinning to
// 2^20 cycles (~0.4 ms), enough to stay awake through a burst of calls, and
// restarts the pool with it. OPENBLAS_THREAD_TIMEOUT set by the user wins.
void LimitBlasIdleSpinning();

// OpenBLAS' own thread count for the calls outside SingleThreadedBlas; 0:
// one per core of the machine, what an unbound process starts with.
// Multi-threaded dpotrf rounds differently with another count, so a process
// that mpirun bound to one core (app/processes.cc) sets this to match a
// plain run and gets the same centres, search and solve.
void SetBlasThreads(int threads);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_LINALG_BLAS_H_
