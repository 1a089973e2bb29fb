#include "apfc/control/lower_rank_update.hpp"

#include <cstddef>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__)
#define APFC_RANK_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define APFC_RANK_CLONES
#endif

namespace apfc {

namespace {

// four doubles, lowered to two SSE2 registers where AVX is absent; aligned as a double, so that
// *reinterpret_cast<const Four*>(p) loads any four in a row (a vector aliases its element type)
typedef double Four __attribute__((vector_size(32), aligned(8)));

inline Four load(const double* p) { return *reinterpret_cast<const Four*>(p); }
inline void store(double* p, Four v) { *reinterpret_cast<Four*>(p) = v; }

}  // namespace

APFC_RANK_CLONES void lowerRankUpdate(double* R, int l, const double* Y, int n, double c,
                                      double alpha, double* work) noexcept {
  // work = Y^T (l x n), so that rows i..i+3 of a column of Y^T Y read four contiguous entries
  for (int i = 0; i < l; ++i)
    for (int k = 0; k < n; ++k) work[static_cast<std::ptrdiff_t>(k) * l + i] = Y[i * n + k];
  const Four cv = {c, c, c, c}, av = {alpha, alpha, alpha, alpha};
  for (int j = 0; j < l; ++j) {
    const double* yj = Y + static_cast<std::ptrdiff_t>(j) * n;
    double* rj = R + static_cast<std::ptrdiff_t>(j) * l;
    int i = j;
    for (; i + 8 <= l; i += 8) {
      Four s0 = {0.0, 0.0, 0.0, 0.0}, s1 = s0;
      for (int k = 0; k < n; ++k) {
        const double b = yj[k];
        const Four f = {b, b, b, b};
        const double* wk = work + static_cast<std::ptrdiff_t>(k) * l + i;
        s0 += load(wk) * f;
        s1 += load(wk + 4) * f;
      }
      Four r0 = load(rj + i) * cv, r1 = load(rj + i + 4) * cv;
      r0 += av * s0;
      r1 += av * s1;
      store(rj + i, r0);
      store(rj + i + 4, r1);
    }
    for (; i + 4 <= l; i += 4) {
      Four s = {0.0, 0.0, 0.0, 0.0};
      for (int k = 0; k < n; ++k) {
        const double b = yj[k];
        const Four f = {b, b, b, b};
        s += load(work + static_cast<std::ptrdiff_t>(k) * l + i) * f;
      }
      Four r = load(rj + i) * cv;
      r += av * s;
      store(rj + i, r);
    }
    for (; i < l; ++i) {
      double s = 0.0;
      for (int k = 0; k < n; ++k) s += work[static_cast<std::ptrdiff_t>(k) * l + i] * yj[k];
      double r = rj[i] * c;
      r += alpha * s;
      rj[i] = r;
    }
  }
}

}  // namespace apfc
