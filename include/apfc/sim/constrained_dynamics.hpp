// Forward dynamics of the constrained arm (eq. 15, 17, 19), the simulation's truth:
//
//   [ M   J^T ] [ qdd    ]   [ tau - C qd - G - T_d                              ]
//   [ J   0   ] [ lambda ] = [ -Jdot qd - 2 alpha J qd - beta^2 Phi (Baumgarte) ]
//
// solved by the Schur complement: M = L L^T, S = J M^-1 J^T, lambda = S^-1 (J M^-1 (tau - h - T_d)
// + Jdot qd + stab), qdd = M^-1 (tau - h - T_d - J^T lambda). lambda is the true multiplier: the
// joint-space force the arm exerts on the environment is f = J^T lambda (eq. 19).
// Singularity: S counts as singular when its Cholesky factor fails, its smallest squared pivot
// is below min_rcond times the largest, or a pivot is below min_sigma^2 / trace(M) (which
// sigma_min(J) >= min_sigma rules out, since lambda_min(S) >= sigma_min(J)^2 / lambda_max(M)).
// Real-time safe after construction.
//
// Workspace: for n <= 7 joints and r <= 3 constraints every matrix and factor is an Eigen matrix
// of fixed maximum size (no heap, no dynamic-size dispatch); larger arms use dynamic sizes. Both
// are the same code (one template, SizedKernel in the .cpp); DynamicsOptions::fixed_size = false
// forces the dynamic one (bench_core's baseline). The last solve's inputs and outputs are kept: a
// call with the same (t, q, qd, tau), as the first RK4 stage after the multipliers of the same
// state, returns them without solving again. The paper's arm on its table (TwoLinkModel on a
// two-link PlanarWorktable) is solved in scalars from one sine and cosine per angle, with the
// sized kernel's operations (the same bits; DynamicsOptions::closed_form_two_link = false: the
// sized kernel, bench_core's baseline).
#pragma once

#include <Eigen/Cholesky>
#include <memory>

#include "apfc/constraint/constraint.hpp"
#include "apfc/model/robot_model.hpp"
#include "apfc/sim/disturbance.hpp"

namespace apfc {

struct DynamicsOptions {
  double baumgarte_alpha = 0.0;  // velocity stabilisation [1/s], >= 0
  double baumgarte_beta = 0.0;   // position stabilisation [1/s], >= 0
  double min_rcond = 1e-12;      // pivot ratio of S's Cholesky factor below which S is singular
  double min_sigma = 1e-9;       // smallest singular value of J accepted (units of J), > 0
  bool fixed_size = true;        // fixed-maximum-size workspace when n <= 7 and r <= 3
  // with fixed_size, the paper's arm on its worktable (TwoLinkModel, PlanarWorktable) in scalars
  bool closed_form_two_link = true;
};

class ConstrainedDynamics {
 public:
  // theta: the plant's true parameters. model, constraint and disturbance must outlive this.
  ConstrainedDynamics(const RobotModel& model, const Vector& theta,
                      const HolonomicConstraint& constraint, const Disturbance* disturbance,
                      const DynamicsOptions& options);
  ~ConstrainedDynamics();
  ConstrainedDynamics(const ConstrainedDynamics&) = delete;
  ConstrainedDynamics& operator=(const ConstrainedDynamics&) = delete;

  int nq() const { return n_; }
  int dim() const { return r_; }
  // qdd (n) and lambda (r) at (t, q, qd) under joint torque tau. Real-time safe. For r = 1 the
  // Schur complement is the scalar S = J M^-1 J^T and lambda = b / S in closed form; otherwise
  // solveGeneral().
  Status solve(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau,
               VectorRef qdd, VectorRef lambda) noexcept;
  // The same by S's Cholesky factor for any r (the general path; the r = 1 baseline of
  // bench_core). Equal to solve() to rounding. Real-time safe.
  Status solveGeneral(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau,
                      VectorRef qdd, VectorRef lambda) noexcept;

  // solve() for the two-link on its table (twoLinkTable()) given the sines and cosines at q of
  // theta_1 = 0 + q1 and theta_2 = theta_1 + q2 (PlanarWorktable's angles), trig = {cos theta_1,
  // sin theta_1, cos theta_2, sin theta_2}, as a projection onto the table leaves them: the same
  // bits as solve(), two sincos fewer. Other kernels: solve(). Real-time safe.
  Status solveAtAngles(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau,
                       VectorRef qdd, VectorRef lambda, const double* trig) noexcept;

  const RobotModel& model() const { return model_; }
  const HolonomicConstraint& constraint() const { return constraint_; }
  const Vector& theta() const { return theta_; }
  // The workspace has fixed maximum sizes (see above).
  bool fixedSize() const { return fixed_; }
  // The solve is the two-link-on-worktable one in scalars (DynamicsOptions::closed_form_two_link).
  bool twoLinkTable() const { return two_link_table_; }

 private:
  struct Kernel;  // the workspace and the solve (.cpp)
  template <int MaxN, int MaxR>
  struct SizedKernel;
  struct TwoLinkTableKernel;  // the paper's arm on its worktable

  const RobotModel& model_;
  Vector theta_;
  const HolonomicConstraint& constraint_;
  const Disturbance* dist_;
  DynamicsOptions opt_;
  int n_, r_;
  bool fixed_;
  bool two_link_table_ = false;
  std::unique_ptr<Kernel> kernel_;
};

}  // namespace apfc
