// APFC_INDEPENDENT_ROWS: tells the compiler that the rows of one body's columns are independent of
// each other, for the loops of the regressor kernels (regressor.cpp, momentum_regressor.cpp) that
// write several columns through pointers it cannot prove apart, so that they run in vector
// registers. APFC_VECTOR_CLONES: the row sweep in two versions chosen at load time by the
// processor (GCC's function multi-versioning, x86-64 ELF): AVX2, four rows per register, and the
// baseline SSE2; no FMA in either, so both round every entry alike. APFC_IN_SWEEP: a helper
// compiled into each version. Private to the rigid-body kernels' sources and their baselines in
// bench/rbd.
#pragma once

#if defined(__clang__)
#define APFC_INDEPENDENT_ROWS _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define APFC_INDEPENDENT_ROWS _Pragma("GCC ivdep")
#else
#define APFC_INDEPENDENT_ROWS
#endif

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__)
#define APFC_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#define APFC_IN_SWEEP inline __attribute__((always_inline))
#else
#define APFC_VECTOR_CLONES
#define APFC_IN_SWEEP inline
#endif
