// Projection of a state onto the constraint manifold {Phi(q) = 0, J(q) qd = 0}.
//
// Configuration: Gauss-Newton, q <- q - J^T (J J^T)^-1 Phi(q), the minimum-norm correction.
// Velocity:      qd <- qd - J^T (J J^T)^-1 J qd, the orthogonal projection onto ker J.
// Real-time safe after construction of the workspace.
#pragma once

#include <Eigen/Cholesky>

#include "apfc/constraint/constraint.hpp"

namespace apfc {

// ManifoldProjector::solveDependent's defaults, shared with the reference's one-coordinate Newton
// (trajectory/constrained_reference.hpp), which must take the same steps: the tolerance on
// |Phi|_inf, the iteration limit and the largest step [rad].
struct DependentSolveDefaults {
  static constexpr double tol = 1e-13;
  static constexpr int max_iter = 50;
  static constexpr double max_step = 0.3;
};

class ManifoldProjector {
 public:
  explicit ManifoldProjector(const HolonomicConstraint& constraint);

  // Moves q onto Phi = 0 until |Phi|_inf <= tol; Ok, ProjectionFailed or SingularConstraint.
  Status projectConfiguration(VectorRef q, double tol = 1e-12, int max_iter = 20) noexcept;
  // Removes from qd its component along the rows of J(q).
  Status projectVelocity(const VectorCRef& q, VectorRef qd) noexcept;
  // Solves Phi(q) = 0 for the coordinates not in `fixed` (mask: true = held), Newton from q.
  // Used to complete the dependent coordinates from the independent ones (eq. 61). Steps are
  // limited to max_step rad so that a poor seed does not jump to another branch or turn.
  Status solveDependent(const Eigen::Array<bool, Eigen::Dynamic, 1>& fixed, VectorRef q,
                        double tol = DependentSolveDefaults::tol,
                        int max_iter = DependentSolveDefaults::max_iter,
                        double max_step = DependentSolveDefaults::max_step) noexcept;

  // The residual |Phi(q)|_inf (for logs).
  double residual(const VectorCRef& q) noexcept;

 private:
  const HolonomicConstraint& c_;
  std::unique_ptr<ConstraintData> data_;
  Vector phi_, y_;
  Matrix J_, JJt_;
  Eigen::LLT<Matrix> llt_;
};

}  // namespace apfc
