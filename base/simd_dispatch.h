// The library's one SIMD dispatch mechanism. The library is compiled for the
// x86-64 baseline (SSE2) so that one binary runs on every x86-64 CPU; the
// few loops where wider vectors pay are given more instruction sets here,
// and the CPU picks. Three forms, GCC on x86-64 only (other compilers and
// CPUs build the baseline alone, and the intrinsics kernel reports itself
// unavailable):
//
//   NULLSPACE_SIMD_CLONES int Kernel(...);
//     compiled once per level (x86-64-v4 = AVX-512, x86-64-v3 = AVX2 + FMA,
//     the baseline) through GCC's target_clones; the loader picks the clone
//     for the CPU (an ifunc) before main. A clone may contract a·b + c into
//     one fused multiply-add, so results can differ in the last bits
//     between CPUs: for loops whose rounding does not matter.
//
//   NULLSPACE_SIMD_CLONES_EXACT bool Assign(...);
//     the same clones with floating-point contraction off: every clone
//     rounds each operation exactly as the baseline does (no reassociation
//     is enabled either), so results are bit-identical on every CPU. For
//     results that must not depend on the machine (k-means centres).
//
//   NULLSPACE_TARGET_AVX512 void KernelAvx512(...);
//     a hand-written AVX-512F intrinsics kernel; call it only when
//     CpuHasAvx512() (a run-time check, done once by the caller).
#ifndef NULLSPACE_BASE_SIMD_DISPATCH_H_
#define NULLSPACE_BASE_SIMD_DISPATCH_H_

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define NULLSPACE_SIMD_CLONE_TARGETS \
  target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")
#define NULLSPACE_SIMD_CLONES __attribute__((NULLSPACE_SIMD_CLONE_TARGETS))
#define NULLSPACE_SIMD_CLONES_EXACT \
  __attribute__((NULLSPACE_SIMD_CLONE_TARGETS, optimize("fp-contract=off")))
#else
#define NULLSPACE_SIMD_CLONES
#define NULLSPACE_SIMD_CLONES_EXACT
#endif

#if defined(__x86_64__)
#define NULLSPACE_TARGET_AVX512 __attribute__((target("avx512f")))
#endif

namespace nullspace::internal {

// True when the CPU and the operating system run AVX-512F code (GCC's and
// Clang's check includes the operating system's support for the AVX-512
// register state, XCR0); false on other CPUs and compilers.
inline bool CpuHasAvx512() {
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f");
#else
  return false;
#endif
}

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_SIMD_DISPATCH_H_
