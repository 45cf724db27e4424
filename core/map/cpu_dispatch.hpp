#pragma once
// ASAA_CLONE_AVX2 before a function: compiled twice, for AVX2 and for the
// baseline x86-64 (SSE2), the one to run picked once at load time from the
// CPU (GCC/clang target_clones); nothing elsewhere. For loops whose result
// does not depend on the vector width (exact float min, add, compare, select:
// no FMA, no reassociation), so every CPU gives the same numbers bit for bit.

#if defined(__x86_64__) && defined(__linux__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define ASAA_CLONE_AVX2 __attribute__((target_clones("avx2", "default")))
#endif
#endif
#ifndef ASAA_CLONE_AVX2
#define ASAA_CLONE_AVX2
#endif
