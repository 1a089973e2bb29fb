// Joint-space impedance control with a force set-point through an assumed environment stiffness:
// the sensorless practice of pushing the position reference into the surface.
//
//   J_d = J(q_d),   delta = J_d^T (J_d J_d^T)^-1 lambda_d / k_env                  (n)
//   q_r = q_d + delta                       (J_d delta = lambda_d / k_env: a penetration of Phi)
//   tau = K (q_r - q) + D (qd_d - qd) + G(q; theta_hat0)                          (n)
//
// K, D: joint stiffness and damping; k_env: the stiffness the environment is assumed to have
// along Phi (units of lambda per unit of Phi, N/m for the worktable); G(q; theta_hat0): gravity
// with the controller's parameter estimate (no adaptation: with a wrong theta_hat0 the gravity
// compensation is wrong). No inertia or Coriolis compensation, no force measurement.
//
// What force it produces (Hogan 1985 with a rigid environment): at rest on the surface,
// K (q_r - q) = J^T lambda (plant M qdd + C qd + G = tau - J^T lambda), so
//   lambda = (J K^-1 J^T)^-1 J (q_r - q)  ~  (J K^-1 J^T)^-1 lambda_d / k_env
// (q, q_d both on the surface, so J (q_d - q) = O(|q - q_d|^2)). On a rigid surface the stiffness
// seen along the normal is the controller's own (J K^-1 J^T)^-1, not k_env: the force equals
// lambda_d only where k_env matches it, and varies with the pose elsewhere (docs/baselines.md).
// The log's lambda_hat is that static spring force (J K^-1 J^T)^-1 J (q_r - q) at the current q.
//
// Preconditions: J(q_d) has full row rank r; K, D SPD (n x n); k_env > 0.
// Reference: N. Hogan, "Impedance control: an approach to manipulation", ASME J. Dynamic Systems,
// Measurement and Control 107:1-24, 1985. controller.type impedance.
#pragma once

#include <Eigen/Cholesky>
#include <memory>

#include "apfc/constraint/constraint.hpp"
#include "apfc/control/controller.hpp"
#include "apfc/control/desired_force.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

struct ImpedanceParams {
  Matrix K;             // joint stiffness (n x n) [N m/rad], SPD
  Matrix D;             // joint damping (n x n) [N m s/rad], SPD
  double k_env = 80.0;  // assumed environment stiffness along Phi [N/m (lambda per unit Phi)], > 0
  Vector theta_hat0;    // parameter estimate for the gravity compensation (l)

  // Throws std::invalid_argument naming the first field that is out of range or mis-sized.
  void validate(int n, int l) const;
};

class ImpedanceController final : public Controller {
 public:
  // model and constraint must outlive the controller. May throw (validation).
  ImpedanceController(const RobotModel& model, const HolonomicConstraint& constraint,
                      const ImpedanceParams& params);

  int nq() const override { return n_; }
  int numMultipliers() const override { return r_; }
  int numParameters() const override { return l_; }
  int stateSize() const override { return 0; }
  void initialState(double /*t0*/, VectorRef /*z*/) override {}

  // tau of the law above at (t, q, qd); z and zdot are empty. Real-time safe.
  Status evaluate(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                  const VectorCRef& z, VectorRef tau, VectorRef zdot) noexcept override;

  // The static spring force (J K^-1 J^T)^-1 J (q_r - q) (r).
  const Vector& lambdaHat() const override { return lambda_spring_; }
  const Vector& lambdaDesired() const override { return desired_.lambdaD(); }
  void thetaHat(const VectorCRef& /*z*/, VectorRef theta_hat) const override {
    theta_hat = prm_.theta_hat0;
  }
  const Vector& actuatorTorque() const override { return tau_; }
  // delta_norm: |delta| [rad], the reference offset into the surface.
  std::vector<std::string> signalNames() const override { return {"delta_norm"}; }
  void signals(VectorRef out) const noexcept override { out[0] = delta_.norm(); }

  const ImpedanceParams& params() const { return prm_; }

 private:
  const RobotModel& model_;
  const HolonomicConstraint& constraint_;
  ImpedanceParams prm_;
  int n_, r_, l_;
  std::unique_ptr<RobotData> rdata_;
  std::unique_ptr<ConstraintData> cdata_;
  Matrix Kinv_;
  // workspace
  Matrix J_, Jd_, JJt_, KinvJt_, JKJ_;
  DesiredForce desired_;  // lambda_d (eq. 37)
  Vector G_, delta_, qr_e_, ed_, lambda_spring_, tmp_r_, tau_;
  Eigen::LLT<Matrix> JJt_llt_, JKJ_llt_;
};

}  // namespace apfc
