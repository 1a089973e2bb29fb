#include "apfc/control/lower_cholesky.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__)
#define APFC_CHOLESKY_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define APFC_CHOLESKY_CLONES
#endif

namespace apfc {

namespace {

// four doubles, lowered to two SSE2 registers where AVX is absent; aligned as a double, so that
// *reinterpret_cast<const Four*>(p) loads any four in a row (a vector aliases its element type)
typedef double Four __attribute__((vector_size(32), aligned(8)));

inline std::ptrdiff_t at(int i, int j, int ld) { return static_cast<std::ptrdiff_t>(j) * ld + i; }

// rows i..i+4V+S-1 of column j of L before its scaling: col(i) = A(i, j) - sum_k L(j, k) L(i, k),
// k = 0..j-1 in order, the rows' sums side by side in registers (V vectors of four, S scalars) so
// that each k's subtraction waits on none of the others; compiled into each version
template <int V, int S>
inline __attribute__((always_inline)) void columnRows(const double* a, const double* row,
                                                      const double* L, int n, int i, int j,
                                                      double* col) {
  Four s[V > 0 ? V : 1];
  double t[S > 0 ? S : 1];
#pragma GCC unroll 4
  for (int v = 0; v < V; ++v) s[v] = *reinterpret_cast<const Four*>(a + i + 4 * v);
#pragma GCC unroll 4
  for (int u = 0; u < S; ++u) t[u] = a[i + 4 * V + u];
  for (int k = 0; k < j; ++k) {
    const double* lk = L + at(i, k, n);
    const double r = row[k];
    const Four f = {r, r, r, r};
#pragma GCC unroll 4
    for (int v = 0; v < V; ++v) s[v] -= f * *reinterpret_cast<const Four*>(lk + 4 * v);
#pragma GCC unroll 4
    for (int u = 0; u < S; ++u) t[u] -= r * lk[4 * V + u];
  }
#pragma GCC unroll 4
  for (int v = 0; v < V; ++v) *reinterpret_cast<Four*>(col + i + 4 * v) = s[v];
#pragma GCC unroll 4
  for (int u = 0; u < S; ++u) col[i + 4 * V + u] = t[u];
}

}  // namespace

APFC_CHOLESKY_CLONES
bool lowerCholesky(const double* A, int lda, int n, double* L, double* Lt, double* d) noexcept {
  for (int j = 0; j < n; ++j) {
    const double* row = Lt + at(0, j, n);  // L(j, 0..j-1)
    double* col = L + at(0, j, n);
    const double* a = A + at(0, j, lda);
    // rows j..n-1: sixteen at a time, then the last 0-15 in one pass
    int i = j;
    for (; i + 16 <= n; i += 16) columnRows<4, 0>(a, row, L, n, i, j, col);
    switch (n - i) {
      case 1:
        columnRows<0, 1>(a, row, L, n, i, j, col);
        break;
      case 2:
        columnRows<0, 2>(a, row, L, n, i, j, col);
        break;
      case 3:
        columnRows<0, 3>(a, row, L, n, i, j, col);
        break;
      case 4:
        columnRows<1, 0>(a, row, L, n, i, j, col);
        break;
      case 5:
        columnRows<1, 1>(a, row, L, n, i, j, col);
        break;
      case 6:
        columnRows<1, 2>(a, row, L, n, i, j, col);
        break;
      case 7:
        columnRows<1, 3>(a, row, L, n, i, j, col);
        break;
      case 8:
        columnRows<2, 0>(a, row, L, n, i, j, col);
        break;
      case 9:
        columnRows<2, 1>(a, row, L, n, i, j, col);
        break;
      case 10:
        columnRows<2, 2>(a, row, L, n, i, j, col);
        break;
      case 11:
        columnRows<2, 3>(a, row, L, n, i, j, col);
        break;
      case 12:
        columnRows<3, 0>(a, row, L, n, i, j, col);
        break;
      case 13:
        columnRows<3, 1>(a, row, L, n, i, j, col);
        break;
      case 14:
        columnRows<3, 2>(a, row, L, n, i, j, col);
        break;
      case 15:
        columnRows<3, 3>(a, row, L, n, i, j, col);
        break;
      default:
        break;
    }
    const double pivot = col[j];
    if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
    const double ljj = std::sqrt(pivot);
    const double dj = 1.0 / ljj;
    col[j] = ljj;
    d[j] = dj;
    Lt[at(j, j, n)] = ljj;
    for (int i = j + 1; i < n; ++i) {
      const double lij = col[i] * dj;
      col[i] = lij;
      Lt[at(j, i, n)] = lij;
    }
  }
  return true;
}

APFC_CHOLESKY_CLONES
void lowerCholeskySolve(const double* __restrict L, const double* __restrict Lt,
                        const double* __restrict d, int n, double* __restrict y) noexcept {
  // L z = y: z_j = y_j / L_jj, then y_i -= L(i, j) z_j below it (column j of L), four columns a
  // pass over the rows below them, each row's subtractions in the order of the columns
  int j = 0;
  for (; j + 4 <= n; j += 4) {
    const double* c0 = L + at(0, j, n);
    const double* c1 = c0 + n;
    const double* c2 = c1 + n;
    const double* c3 = c2 + n;
    const double z0 = y[j] * d[j];
    const double z1 = (y[j + 1] - z0 * c0[j + 1]) * d[j + 1];
    const double z2 = (y[j + 2] - z0 * c0[j + 2] - z1 * c1[j + 2]) * d[j + 2];
    const double z3 = (y[j + 3] - z0 * c0[j + 3] - z1 * c1[j + 3] - z2 * c2[j + 3]) * d[j + 3];
    y[j] = z0;
    y[j + 1] = z1;
    y[j + 2] = z2;
    y[j + 3] = z3;
    for (int i = j + 4; i < n; ++i) y[i] = y[i] - z0 * c0[i] - z1 * c1[i] - z2 * c2[i] - z3 * c3[i];
  }
  for (; j < n; ++j) {
    const double zj = y[j] * d[j];
    y[j] = zj;
    const double* c = L + at(0, j, n);
    for (int i = j + 1; i < n; ++i) y[i] -= zj * c[i];
  }
  // L^T x = z: x_j = z_j / L_jj, then y_i -= L(j, i) x_j above it (column j of L^T), from the
  // last column, four columns a pass likewise
  j = n - 1;
  for (; j >= 3; j -= 4) {
    const double* c3 = Lt + at(0, j, n);
    const double* c2 = c3 - n;
    const double* c1 = c2 - n;
    const double* c0 = c1 - n;
    const double x3 = y[j] * d[j];
    const double x2 = (y[j - 1] - x3 * c3[j - 1]) * d[j - 1];
    const double x1 = (y[j - 2] - x3 * c3[j - 2] - x2 * c2[j - 2]) * d[j - 2];
    const double x0 = (y[j - 3] - x3 * c3[j - 3] - x2 * c2[j - 3] - x1 * c1[j - 3]) * d[j - 3];
    y[j] = x3;
    y[j - 1] = x2;
    y[j - 2] = x1;
    y[j - 3] = x0;
    for (int i = 0; i < j - 3; ++i) y[i] = y[i] - x3 * c3[i] - x2 * c2[i] - x1 * c1[i] - x0 * c0[i];
  }
  for (; j >= 0; --j) {
    const double xj = y[j] * d[j];
    y[j] = xj;
    const double* c = Lt + at(0, j, n);
    for (int i = 0; i < j; ++i) y[i] -= xj * c[i];
  }
}

}  // namespace apfc
