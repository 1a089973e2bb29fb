#include "apfc/model/rbd/crba.hpp"

#include <cassert>

#include "apfc/model/rbd/kinematics.hpp"

namespace apfc::rbd {

void crba(const Chain& model, ChainData& data, const VectorCRef& pi, const VectorCRef& q,
          MatrixRef M) {
  const int n = model.nq();
  assert(pi.size() == 10 * n && M.rows() == n && M.cols() == n);
  updateJointPlacements(model, data, q);
  updateSubspacesInBodies(model, data);

  // composite inertias inward; row/column i from the momentum F = I^c_i S_i of a unit qd_i
  Inertia Ic;
  for (int i = n - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const Inertia Ii = inertiaFromParameters(pi.segment<10>(10 * i));
    Ic = (i == n - 1) ? Ii : Ii + toParent(data.X[ui + 1], Ic);
    const Force F = Ic * model.kinematics(i).S;
    const std::size_t row = ui * static_cast<std::size_t>(n);
    M(i, i) = dot(data.Sx[row + ui], F);
    for (int j = 0; j < i; ++j) {
      M(j, i) = M(i, j) = dot(data.Sx[row + static_cast<std::size_t>(j)], F);
    }
  }
}

}  // namespace apfc::rbd
