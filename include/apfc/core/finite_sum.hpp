// Whether every entry of some vectors (Eigen vectors or scalars) is finite, by one reduction:
// x - x is +0 for a finite x and NaN for an infinite or NaN one, a sum of zeros is zero and one
// NaN addend makes it NaN. Unlike a sum of the entries themselves this cannot overflow (every
// addend is 0 or NaN), so it is exact whatever the order of the sum: Eigen's vectorised sum may
// reorder it. The per-sample guards' check of a state derivative of hundreds of entries, where
// Eigen's allFinite() tests entry after entry with a branch. Real-time safe.
#pragma once

#include "apfc/core/types.hpp"

namespace apfc {

namespace detail {
inline double finiteZero(double x) noexcept { return x - x; }
// (always inlined: the per-sample callers check a few entries, less than the call's cost)
template <class Derived>
inline __attribute__((always_inline)) double finiteZero(
    const Eigen::DenseBase<Derived>& v) noexcept {
  if (v.size() == 0) return 0.0;
  const auto a = v.derived().array();
  return (a - a).sum();
}
}  // namespace detail

template <class... V>
inline __attribute__((always_inline)) bool allEntriesFinite(const V&... v) noexcept {
  return (0.0 + ... + detail::finiteZero(v)) == 0.0;
}

}  // namespace apfc
