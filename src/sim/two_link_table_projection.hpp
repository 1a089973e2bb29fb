// ManifoldProjector's projections for a two-link chain on its worktable, in scalars (internal to
// src/sim: the analytic plant's and the continuous runner's).
#pragma once

#include <cmath>

#include "apfc/core/types.hpp"

namespace apfc::sim_detail {

// ManifoldProjector's projections for a two-link chain on the worktable (eq. 61, 63), in scalars:
// Phi and J of one set of angles from one sine and cosine each, by the operations of
// PlanarWorktable::phi and ::jacobian and of the projector's 1 x 1 Cholesky solve (q -= J^T
// (phi / L) / L, L = sqrt(J J^T)) in the same order, so the same bits (test
// AnalyticPlant.TwoLinkTableProjectionGivesTheProjectorBits).
struct TwoLinkTableProjection {
  double l0, l1, y0;
  double c1 = 0, s1 = 0, c12 = 0, s12 = 0;
  void angles(const double* q) {
    double th = 0.0;
    th += q[0];
    c1 = std::cos(th), s1 = std::sin(th);
    th += q[1];
    c12 = std::cos(th), s12 = std::sin(th);
  }
  double phi() const {
    double y = 0.0;
    y += l0 * s1;
    y += l1 * s12;
    return y - y0;
  }
  // J (1 x 2) at the angles and sqrt(J J^T); false when J J^T is not positive
  bool jacobian(double& J0, double& J1, double& L) const {
    J0 = l0 * c1;
    J1 = l1 * c12;
    J0 += J1;
    const double JJt = J0 * J0 + J1 * J1;
    if (JJt <= 0.0) return false;  // as Eigen's LLT: a NaN passes on
    L = std::sqrt(JJt);
    return true;
  }
  // projectConfiguration(q, 1e-12, 20), then projectVelocity(q, qd)
  Status project(double* q, double* qd) {
    constexpr double tol = 1e-12;
    constexpr int max_iter = 20;
    double J0 = 0, J1 = 0, L = 0;
    for (int it = 0; it <= max_iter; ++it) {
      angles(q);
      const double p = phi();
      if (!std::isfinite(p)) return Status::NonFinite;
      if (std::abs(p) <= tol) {
        if (!jacobian(J0, J1, L)) return Status::SingularConstraint;
        double y = J0 * qd[0] + J1 * qd[1];
        y = (y / L) / L;
        qd[0] -= J0 * y;
        qd[1] -= J1 * y;
        return Status::Ok;
      }
      if (it == max_iter) break;
      if (!jacobian(J0, J1, L)) return Status::SingularConstraint;
      const double y = (p / L) / L;
      q[0] -= J0 * y;
      q[1] -= J1 * y;
    }
    return Status::ProjectionFailed;
  }
};

}  // namespace apfc::sim_detail
