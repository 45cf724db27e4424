#pragma once
// Code for AVX2 beside the baseline x86-64 (SSE2), the one to run picked
// from the CPU at run time; nothing elsewhere. Only for code whose result
// does not depend on the vector width (exact IEEE add, multiply, divide,
// compare, select, min and integer arithmetic: no FMA, no reassociation), so
// every CPU gives the same numbers bit for bit.
//
// ASAA_CLONE_AVX2 before a function: compiled twice, for AVX2 and for the
// baseline, picked once at load time (GCC/clang target_clones), for plain
// loops the compiler vectorises.
//
// ASAA_AVX2_TARGET: defined where a function may be compiled for AVX2 with
// ASAA_AVX2_FN (intrinsics from <immintrin.h>) beside a plain one, called
// when CpuHasAvx2().

#if defined(__x86_64__) && defined(__linux__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define ASAA_CLONE_AVX2 __attribute__((target_clones("avx2", "default")))
#endif
#endif
#ifndef ASAA_CLONE_AVX2
#define ASAA_CLONE_AVX2
#endif

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ASAA_AVX2_TARGET 1
#define ASAA_AVX2_FN __attribute__((target("avx2")))
#include <immintrin.h>
#endif

namespace asaa::core {

/// True when this CPU runs AVX2 code (ASAA_AVX2_FN functions).
inline bool CpuHasAvx2() {
#if defined(ASAA_AVX2_TARGET)
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

}  // namespace asaa::core
