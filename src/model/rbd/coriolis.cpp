#include "apfc/model/rbd/coriolis.hpp"

#include <cassert>

#include "apfc/model/rbd/kinematics.hpp"

namespace apfc::rbd {

void coriolisMatrix(const Chain& model, ChainData& data, const VectorCRef& pi, const VectorCRef& q,
                    const VectorCRef& qd, MatrixRef C) {
  const int n = model.nq();
  assert(pi.size() == 10 * n && qd.size() == n && C.rows() == n && C.cols() == n);
  updateJointPlacements(model, data, q);
  updateSubspacesInBodies(model, data);

  // body velocities, inertias and momenta I_i v_i, shared by all columns
  Motion v_parent;
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    data.v[ui] = toChild(data.X[ui], v_parent) + model.kinematics(i).S * qd(i);
    data.inertia[ui] = inertiaFromParameters(pi.segment<10>(10 * i));
    data.h[ui] = data.inertia[ui] * data.v[ui];
    v_parent = data.v[ui];
  }

  for (int j = 0; j < n; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    // outward from body j: w = J_i e_j and the symmetrised acceleration; force of each body
    Motion w = model.kinematics(j).S;
    Motion a = cross(data.v[uj], w) * 0.5;
    for (int i = j; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const Inertia& I = data.inertia[ui];
      const Motion& v = data.v[ui];
      if (i > j) {
        w = toChild(data.X[ui], w);
        a = toChild(data.X[ui], a) + cross(w, model.kinematics(i).S * qd(i)) * 0.5;
      }
      data.f[ui] = I * a + (crossStar(v, I * w) + crossStar(w, data.h[ui])) * 0.5;
    }
    // inward: accumulated force F_i, C_ij = S_i . F_i for i >= j
    Force F = data.f[static_cast<std::size_t>(n - 1)];
    C(n - 1, j) = dot(model.kinematics(n - 1).S, F);
    for (int i = n - 2; i >= j; --i) {
      const auto ui = static_cast<std::size_t>(i);
      F = data.f[ui] + toParent(data.X[ui + 1], F);
      C(i, j) = dot(model.kinematics(i).S, F);
    }
    // joints before j see F_j through their axes carried into body j
    const std::size_t row = uj * static_cast<std::size_t>(n);
    for (int i = 0; i < j; ++i) C(i, j) = dot(data.Sx[row + static_cast<std::size_t>(i)], F);
  }
}

}  // namespace apfc::rbd
