// Whether every entry of a vector is finite, by one vectorised sum of the entries times zero
// (x * 0 is +-0 for a finite x and NaN for an infinite or NaN one, and a NaN stays NaN in the
// sum): the per-sample guards' check of a state derivative of hundreds of entries, where Eigen's
// allFinite() tests entry after entry with a branch. Real-time safe.
#pragma once

#include "apfc/core/types.hpp"

namespace apfc {

inline bool allFiniteBySum(const Eigen::Ref<const Vector>& x) noexcept {
  return (x.array() * 0.0).sum() == 0.0;
}

}  // namespace apfc
