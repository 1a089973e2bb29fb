// Model-based multiplier estimate: the multiplier the constrained dynamics (eq. 15, 17, 19) would
// produce under a known joint torque, computed with the estimated parameters theta_hat.
//
//   M_hat qdd + C_hat qd + G_hat + J^T lambda = tau,   J qdd + Jdot qd = 0
//   =>  lambda_hat = S_hat^-1 (J M_hat^-1 (tau - C_hat qd - G_hat) + Jdot qd),   S_hat = J M_hat^-1
//   J^T
//
// This is the Schur-complement solve of ConstrainedDynamics without Baumgarte terms, so with
// theta_hat = theta (and no disturbance) it is the plant's multiplier exactly.
//
// Algebraic loop. The control law (30) subtracts K_f J^T lambda_hat from the torque the estimate is
// computed from. Writing tau = tau0 - F lambda_hat (F = w K_f J^T, n x r; w the blend weight),
// the estimate is the solution of the r-dim linear fixed point
//   lambda_hat = S_hat^-1 (J M_hat^-1 (tau0 - F lambda_hat - h_hat) + Jdot qd)
//   <=>  (J M_hat^-1 (J^T + F)) lambda_hat = J M_hat^-1 (tau0 - h_hat) + Jdot qd,
// solved in closed form by estimateFixedPoint(). For F = k J^T (scalar K_f) the matrix is
// (1 + k) S_hat, symmetric positive definite; for a general diagonal K_f it is checked by its
// reciprocal condition number.
//
// One constraint (r = 1) in closed form: with M_hat = L L^T, w = L^-1 J^T and z = L^-1 (tau -
// h_hat), S_hat = w . w and J M_hat^-1 (tau - h_hat) = w . z, so lambda_hat = (w . z + Jdot qd) /
// S_hat from two triangular solves of vectors, and the torque map L = (L^-T w)^T / S_hat from a
// third (estimate() and affine(); affineGeneral() keeps the route through M_hat^-1 J^T and the
// r x r Cholesky factor of S_hat for any r, the benchmark's baseline).
//
// n joints, r constraints; every call is real-time safe after construction.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <memory>

#include "apfc/constraint/constraint.hpp"
#include "apfc/estimation/multiplier_estimator.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

struct ModelMultiplierParams {
  // Which torque the estimate is computed from: current (closed-form fixed point) or held
  // (previous sample's torque; sampled mode). Scenario key model_multiplier.torque.
  MultiplierTorque torque = MultiplierTorque::Current;
  // Time constant of the first-order filter lambda_hat_dot = (lambda_raw - lambda_hat) / T [s],
  // finite, >= 0; 0: no filter (lambda_hat = lambda_raw). With a filter lambda_hat is a state of
  // the controller and the torque of the law uses it, so there is no algebraic loop.
  // Scenario key model_multiplier.time_constant.
  double time_constant = 0.0;
};

class ModelMultiplierEstimator {
 public:
  // model and constraint must outlive the estimator. Sizes every buffer (may allocate).
  ModelMultiplierEstimator(const RobotModel& model, const HolonomicConstraint& constraint);

  int nq() const { return n_; }
  int dim() const { return r_; }

  // lambda_hat (r) at (q, qd) under joint torque tau (n), with the model at theta (l).
  // Ok, IndefiniteInertia (M_hat not positive definite), NonFinite (a non-finite result) or
  // SingularConstraint.
  Status estimate(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                  const VectorCRef& tau, VectorRef lambda_hat) noexcept;

  // lambda_hat (r) solving the fixed point with tau = tau0 - F lambda_hat; F is n x r.
  Status estimateFixedPoint(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                            const VectorCRef& tau0, const MatrixCRef& F,
                            VectorRef lambda_hat) noexcept;

  // The estimate as an affine function of the torque, lambda_hat = a + L tau: a (r), the estimate
  // at zero torque, and L = S_hat^-1 J M_hat^-1 (r x n). Same statuses as estimate().
  Status affine(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd, VectorRef a,
                MatrixRef L) noexcept;
  // affine() through M_hat^-1 J^T and S_hat's Cholesky factor for any r (the route before the
  // r = 1 closed form). The same values to rounding.
  Status affineGeneral(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                       VectorRef a, MatrixRef L) noexcept;

  // After a call: the torque-to-multiplier map L = S_hat^-1 J M_hat^-1 (r x n), so that a torque
  // change d tau moves the estimate by L d tau (the one-sample lag of the held-torque variant is
  // bounded by |L| |tau_k - tau_{k-1}|).
  const Matrix& torqueMap() noexcept;

 private:
  // M, its factor, J, M^-1 J^T, S and the right-hand side for torque tau
  Status prepare(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                 const VectorCRef& tau) noexcept;
  // r = 1: M, its factor, J, w = L^-1 J^T, S = w . w and b = w . L^-1 (tau - h) + Jdot qd;
  // M_hat^-1 J^T is left for minvJt()
  Status prepareOne(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                    const VectorCRef& tau) noexcept;
  // M_hat^-1 J^T of the last prepareOne() (L^-T w), or of prepare()
  const Matrix& minvJt() noexcept;

  const RobotModel& model_;
  const HolonomicConstraint& constraint_;
  int n_, r_;
  std::unique_ptr<RobotData> rdata_;
  std::unique_ptr<ConstraintData> cdata_;
  Matrix M_;                   // inertia M_hat (n x n)
  Matrix J_;                   // constraint Jacobian (r x n)
  Matrix MinvJt_;              // M_hat^-1 J^T (n x r)
  Matrix S_;                   // J M_hat^-1 J^T (r x r)
  Matrix MinvF_;               // M_hat^-1 F (n x r)
  Matrix A_;                   // fixed-point matrix J M_hat^-1 (J^T + F) (r x r)
  Matrix L_;                   // S^-1 J M_hat^-1 (r x n)
  Vector h_;                   // C_hat qd + G_hat (n)
  Vector a_;                   // M_hat^-1 (tau - h_hat) (n)
  Vector b_;                   // J a + Jdot qd (r)
  Vector jdqd_;                // Jdot qd (r)
  Vector zero_n_;              // zero torque (n)
  Vector w_;                   // L^-1 J^T for r = 1 (n)
  bool minvjt_valid_ = false;  // MinvJt_ is M_hat^-1 J^T of the last call
  Eigen::LLT<Matrix> Mllt_, Sllt_;
  Eigen::PartialPivLU<Matrix> Alu_;
};

}  // namespace apfc
