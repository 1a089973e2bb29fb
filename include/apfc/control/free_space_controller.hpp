// Unconstrained adaptive motion control (Slotine and Li 1987), for the free-space phases of a
// contact task (docs/contact-tasks.md): the arm moves without touching anything, so there is no
// multiplier and no force term.
//
//   e = q - q_d,   s = qd - qr_d,   qr_d = qd_d - Lambda e,   qr_dd = qdd_d - Lambda (qd - qd_d)
//   tau = Y(q, qd, qr_d, qr_dd) theta_hat - K_v s                  (eq. 30 with f = 0, Y = -Y1)
//   theta_hat_dot = -Gamma^-1 Y^T s                                (eq. 31: Gamma1^-1 Y1^T xb2)
//
// s is the paper's xb2 (eq. 24) with P = Lambda, and Y theta = M qr_dd + C qr_d + G the regressor
// of RobotModel (eq. 26: Y1 = -Y). With V = 1/2 s^T M s + 1/2 theta_tilde^T Gamma theta_tilde,
// Property 2 gives V_dot = -s^T K_v s <= 0: s -> 0, hence e -> 0, for any theta_hat(0); theta_hat
// converges to the truth when the motion is persistently exciting (the excitation phase,
// trajectory/fourier_excitation.hpp).
//
// State z = theta_hat (l). numMultipliers() = 0: lambdaHat() and lambdaDesired() are empty.
// setThetaHat() writes an estimate into z, so a task can carry theta_hat across a switch of laws.
// Construction validates and sizes every buffer (throws std::invalid_argument); evaluate() is
// real-time safe.
#pragma once

#include <memory>

#include "apfc/control/controller.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

struct FreeSpaceControllerParams {
  Vector K_v;         // velocity gain, diagonal (n), > 0 [N m s/rad]
  Vector Lambda;      // position-error bandwidth, diagonal (n), > 0 [1/s]
  Vector Gamma;       // adaptation metric, diagonal (l), > 0 (theta_hat_dot = -Gamma^-1 Y^T s)
  Vector theta_hat0;  // initial estimate (l)
  Vector theta_min;   // optional box (l each; empty: none): rates pushing out of it are zeroed
  Vector theta_max;
};

class FreeSpaceController final : public Controller {
 public:
  // model must outlive the controller. Throws std::invalid_argument naming the first bad field.
  FreeSpaceController(const RobotModel& model, FreeSpaceControllerParams params);

  int nq() const override { return n_; }
  int numMultipliers() const override { return 0; }
  int numParameters() const override { return l_; }
  int stateSize() const override { return l_; }
  void initialState(double t0, VectorRef z) override;

  // tau = Y theta_hat - K_v s and zdot = theta_hat_dot. Real-time safe.
  Status evaluate(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                  const VectorCRef& z, VectorRef tau, VectorRef zdot) noexcept override;
  void normalize(VectorRef z) const noexcept override;

  const Vector& lambdaHat() const override { return empty_; }
  bool estimatesMultipliers() const override { return false; }
  const Vector& lambdaDesired() const override { return empty_; }
  void thetaHat(const VectorCRef& z, VectorRef theta_hat) const override { theta_hat = z; }
  // Writes theta_hat into the state (carried across a switch of laws). Real-time safe.
  void setThetaHat(const VectorCRef& theta_hat, VectorRef z) const noexcept { z = theta_hat; }
  const Vector& actuatorTorque() const override { return tau_; }
  std::vector<std::string> signalNames() const override { return {"s_norm"}; }
  void signals(VectorRef out) const noexcept override { out[0] = s_.norm(); }

  const Vector& slidingVariable() const { return s_; }
  const FreeSpaceControllerParams& params() const { return p_; }

 private:
  const RobotModel& model_;
  FreeSpaceControllerParams p_;
  int n_, l_;
  std::unique_ptr<RobotData> data_;
  Vector e_, s_, qr_d_, qr_dd_, tau_, empty_;
  Matrix Y_;  // regressor (n x l)
};

}  // namespace apfc
