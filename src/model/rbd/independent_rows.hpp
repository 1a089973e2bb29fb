// APFC_INDEPENDENT_ROWS: tells the compiler that the rows of one body's columns are independent of
// each other, for the loops of the regressor kernels (regressor.cpp, momentum_regressor.cpp) that
// write several columns through pointers it cannot prove apart, so that they run in vector
// registers. Private to the rigid-body kernels' sources and their baselines in bench/rbd.
#pragma once

#if defined(__clang__)
#define APFC_INDEPENDENT_ROWS _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define APFC_INDEPENDENT_ROWS _Pragma("GCC ivdep")
#else
#define APFC_INDEPENDENT_ROWS
#endif
