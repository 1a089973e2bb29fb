// Small products Y^T v and Y x (Y: N x l, column-major, N fixed at compile time) written out in
// the order of Eigen's gemv kernels (Eigen 3.4, SSE2 two-double packets, no FMA), private to
// src/control: the same bits as the dynamic-size products they replace, without the dispatch and
// blocking that cost more than the iiwa's seven products a column (the natural law's Y^T xb2,
// Y_f theta_hat - tau_f and Y_f^T e; the paper law's Y theta_hat).
#pragma once

#include <Eigen/Core>

namespace apfc::detail {

// out = Y^T v for Y (N x l, column-major, N fixed at compile time): one N-long dot product a
// column, unrolled (Eigen's dynamic-size gemv spends more on its dispatch and blocking than on the
// iiwa's seven products a column). The sums in the order of Eigen's row-major gemv kernel with
// two-double packets (Eigen 3.4, SSE2, no FMA): even and odd terms in two lanes from 0, the lanes
// added, then the odd last term, then 0 + the sum (the product's assignment): the same bits.
// The two lanes are a two-double vector (GCC's vector extension: the same operations lane by lane)
// and v is read once into locals (out may alias it as far as the compiler knows).
template <int N>
inline void productTransposed(int l, const double* Y, const double* v, double* out) noexcept {
  using Pair = double __attribute__((vector_size(16)));
  constexpr int kPairs = N / 2;
  Pair vp[kPairs > 0 ? kPairs : 1];
  for (int j = 0; j < kPairs; ++j) vp[j] = Pair{v[2 * j], v[2 * j + 1]};
  double vt[N];
  for (int i = 0; i < N; ++i) vt[i] = v[i];
  for (int k = 0; k < l; ++k) {
    const double* y = Y + static_cast<Eigen::Index>(k) * N;
    Pair acc = {0.0, 0.0};
    for (int j = 0; j < kPairs; ++j) {
      Pair yp;
      __builtin_memcpy(&yp, y + 2 * j, sizeof(yp));  // an unaligned load
      acc += yp * vp[j];
    }
    double s = acc[0] + acc[1];
    for (int i = 2 * kPairs; i < N; ++i) s += y[i] * vt[i];
    out[k] = 0.0 + s;
  }
}

// out = Y x - t for Y (N x l, column-major), each row's sum over the columns in order from 0, as
// Eigen's column-major gemv kernel (the same bits)
template <int N>
inline void productMinus(int l, const double* Y, const double* x, const double* t,
                         double* out) noexcept {
  double acc[N] = {};
  for (int k = 0; k < l; ++k) {
    const double* y = Y + static_cast<Eigen::Index>(k) * N;
    const double xk = x[k];
    for (int i = 0; i < N; ++i) acc[i] += y[i] * xk;
  }
  for (int i = 0; i < N; ++i) out[i] = (0.0 + acc[i]) - t[i];
}

// out = Y x for Y (N x l, column-major): productMinus without the subtraction, each row's sum over
// the columns in order from 0, then 0 + the sum (the assignment of Eigen's gemv to a zeroed
// destination)
template <int N>
inline void productPlain(int l, const double* Y, const double* x, double* out) noexcept {
  double acc[N] = {};
  for (int k = 0; k < l; ++k) {
    const double* y = Y + static_cast<Eigen::Index>(k) * N;
    const double xk = x[k];
    for (int i = 0; i < N; ++i) acc[i] += y[i] * xk;
  }
  for (int i = 0; i < N; ++i) out[i] = 0.0 + acc[i];
}

}  // namespace apfc::detail
