// Reduced-state position/force control with a known model and a force sensor: the computed-torque
// law of McClamroch & Wang (1988), written with the tangent-space projector instead of an explicit
// partition into independent and dependent joints.
//
//   e = q - q_d,   qdd_c = qdd_d - K_d (qd - qd_d) - K_p e                       (n)
//   S = J M^-1 J^T,   P_T = I - M^-1 J^T S^-1 J                                  (r x r, n x n)
//   lambda_c = lambda_d - K_F (lambda_meas - lambda_d)                            (r)
//   tau = M P_T qdd_c - J^T S^-1 Jdot qd + C qd + G + J^T lambda_c
//       = M qdd_c + C qd + G - J^T S^-1 (J qdd_c + Jdot qd) + J^T lambda_c        (n)
//
// M, C, G are the robot's exact dynamics (the true parameters theta), J = dPhi/dq, lambda_meas the
// force sensor's reading of the multipliers (Controller::setForceMeasurement), lambda_d the desired
// multipliers (f_d = J^T lambda_d, eq. 37 of the paper). The plant is M qdd + C qd + G = tau -
// J^T lambda (eq. 15, 19).
//
// Why this projector: P_T is the projector onto the tangent space null(J) along range(M^-1 J^T),
// the accelerations a constraint force can cause, so J P_T = 0 and P_T M^-1 J^T = 0. With the exact
// model the closed loop then splits exactly (McClamroch & Wang's decoupling):
//   qdd = P_T qdd_c - M^-1 J^T S^-1 Jdot qd   (J qdd + Jdot qd = 0 holds by construction), and
//   lambda = lambda_c;  the motion error obeys t^T M (edd + K_d ed + K_p e) = 0 for every tangent
//   vector t (the reduced-coordinate error dynamics), and the force error, read with one sample of
//   lag, e_lambda,k = -K_F (e_lambda,k-1 + sensor error): it converges for |K_F| < 1 with an ideal
//   sensor, and a low-pass sensor widens that range (docs/baselines.md).
// The explicit partition q = (q_1, q_2(q_1)) of McClamroch & Wang gives the same closed loop for a
// linear constraint; the projector needs no choice of independent joints and no second derivative
// of the implicit function.
//
// Preconditions: J has full row rank r (S SPD); K_p, K_d SPD (n x n); K_F symmetric (r x r).
// Reference: N. H. McClamroch, D. Wang, "Feedback stabilization and tracking of constrained
// robots", IEEE Trans. Automatic Control 33(5):419-426, 1988.
// The force-sensor, known-model reference of docs/baselines.md (controller.type reduced_state).
#pragma once

#include <Eigen/Cholesky>
#include <memory>

#include "apfc/constraint/constraint.hpp"
#include "apfc/control/controller.hpp"
#include "apfc/control/desired_force.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

struct ReducedStateParams {
  Matrix K_p;    // position gain (n x n) [1/s^2], SPD
  Matrix K_d;    // velocity gain (n x n) [1/s], SPD
  Matrix K_F;    // force-error gain on the measured multipliers (r x r), symmetric, eigenvalues in
                 // [0, ...); the one-sample loop needs them below 1 with an unfiltered sensor
  Vector theta;  // the model parameters (l) the law uses: the true ones (exact model)

  // Throws std::invalid_argument naming the first field that is out of range or mis-sized.
  void validate(int n, int r, int l) const;
};

class ReducedStateController final : public Controller {
 public:
  // model and constraint must outlive the controller. May throw (validation).
  ReducedStateController(const RobotModel& model, const HolonomicConstraint& constraint,
                         const ReducedStateParams& params);

  int nq() const override { return n_; }
  int numMultipliers() const override { return r_; }
  int numParameters() const override { return l_; }
  int stateSize() const override { return 0; }
  void initialState(double /*t0*/, VectorRef /*z*/) override {}

  // tau of the law above at (t, q, qd); z and zdot are empty. Real-time safe.
  Status evaluate(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                  const VectorCRef& z, VectorRef tau, VectorRef zdot) noexcept override;

  bool usesForceMeasurement() const override { return true; }
  void setForceMeasurement(const VectorCRef& lambda_meas) noexcept override;

  // lambda_hat: the measurement the law used (r).
  const Vector& lambdaHat() const override { return lambda_meas_; }
  const Vector& lambdaDesired() const override { return desired_.lambdaD(); }
  void thetaHat(const VectorCRef& /*z*/, VectorRef theta_hat) const override {
    theta_hat = prm_.theta;
  }
  const Vector& actuatorTorque() const override { return tau_; }
  // lambda_c_i: the commanded multipliers (r).
  std::vector<std::string> signalNames() const override;
  void signals(VectorRef out) const noexcept override;

  const ReducedStateParams& params() const { return prm_; }

 private:
  const RobotModel& model_;
  const HolonomicConstraint& constraint_;
  ReducedStateParams prm_;
  int n_, r_, l_;
  std::unique_ptr<RobotData> rdata_;
  std::unique_ptr<ConstraintData> cdata_;
  // workspace
  Matrix M_, J_, MinvJt_, S_;
  DesiredForce desired_;  // lambda_d (eq. 37)
  Vector h_, qdd_c_, e_, ed_, b_, jdqd_, lambda_meas_, lambda_c_, tmp_r_, tau_;
  Eigen::LLT<Matrix> Mllt_, Sllt_;
};

}  // namespace apfc
