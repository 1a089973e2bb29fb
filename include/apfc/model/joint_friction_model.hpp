// Joint friction and rotor inertia as parameters: a RobotModel decorator that appends, per joint
// k, the viscous coefficient fv_k [N m s/rad], the Coulomb level fc_k [N m] and the armature
// (reflected rotor inertia) ia_k [kg m^2] to any model's parameters:
//   theta = [theta_inner (l); fv_1, fc_1, ia_1, ..., fv_n, fc_n, ia_n]           (l + 3 n)
// and to its dynamics (the plant, evaluated at the measured velocity qd):
//   M(q) = M_inner(q) + diag(ia),     C = C_inner,     G = G_inner,
//   tau_f(qd) = fv . qd + fc . tanh(qd / v_s)                     (componentwise, v_s > 0)
//   tau = M qdd + C qd + G + tau_f(qd)                           (bias() = C qd + G + tau_f(qd))
// The Coulomb term is smoothed by tanh with the stated velocity v_s (coulomb_velocity); it tends
// to fc sign(qd) as v_s -> 0 and is within 1 % of it for |qd| > 2.65 v_s. The armature is the
// diagonal rotor inertia of MuJoCo's `armature`: the rotor's gyroscopic coupling with the moving
// links is neglected (as MuJoCo does), so M stays symmetric positive definite for ia >= 0 and
// Mdot - 2C stays skew-symmetric (the added inertia is constant).
//
// Regressor (Slotine-Li convention, Y theta = M qr_dd + C qr_d + G + tau_f(qr_d)): the friction
// columns of joint k are [qr_d,k, tanh(qr_d,k / v_s), qr_dd,k], i.e. both friction terms are
// evaluated at the REFERENCE velocity qr_d, like every velocity-linear term of Y. With qr_d = qd,
// qr_dd = qdd it is the plant's torque. Why qr_d: with tau = Y theta_hat - K s, s = qd - qr_d, the
// closed loop reads M s_dot + (C + K) s + [tau_f(qd) - tau_f(qr_d)] = Y theta_tilde; since tau_f is
// monotonically increasing in each velocity, s^T [tau_f(qd) - tau_f(qr_d)] >= 0, so the friction
// left over is dissipative and V = s^T M s / 2 + theta_tilde^T Gamma theta_tilde / 2 still has
// V_dot <= -s^T K s. Friction at the measured qd would instead leave Y(qd) - Y(qr_d) terms of no
// sign. The reference velocity is also free of encoder noise, so the Coulomb column does not
// chatter. frictionColumns() gives the columns at any velocity (e.g. qd for a prediction error).
//
// The inner model must not carry friction of its own (ChainRobotModel with friction = false).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "apfc/model/rbd/chain.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

struct JointFrictionParams {
  Vector damping;   // fv (n) [N m s/rad or N s/m], >= 0: the nominal viscous coefficients
  Vector friction;  // fc (n) [N m or N], >= 0: the nominal Coulomb levels
  Vector armature;  // ia (n) [kg m^2 or kg], >= 0: the nominal reflected rotor inertias
  double coulomb_velocity = 0.01;  // v_s of tanh(qd / v_s) [rad/s or m/s], > 0

  // Throws std::invalid_argument naming the first field out of range or mis-sized (n joints).
  void validate(int n) const;
};

// The nominal values of a chain: damping and friction from its joints (the URDF's
// <dynamics damping friction>, urdf_loader.hpp), armature (n) given. Allocates.
JointFrictionParams jointFrictionFromChain(const rbd::Chain& chain, const Vector& armature,
                                           double coulomb_velocity = 0.01);

struct JointFrictionData : RobotData {
  std::unique_ptr<RobotData> inner;  // the wrapped model's workspace
};

class JointFrictionModel : public RobotModel {
 public:
  // inner: the rigid-body model (shared, immutable); params: nominal values, validated.
  JointFrictionModel(std::shared_ptr<const RobotModel> inner, JointFrictionParams params);

  int nq() const override { return n_; }
  int numParameters() const override { return static_cast<int>(theta_.size()); }
  // [inner parameters; fv_k, fc_k, ia_k per joint]
  const Vector& parameters() const override { return theta_; }
  // the inner names, then fv1, fc1, ia1, fv2, ...
  std::vector<std::string> parameterNames() const override;
  std::unique_ptr<RobotData> createData() const override;

  void mass(const VectorCRef& theta, const VectorCRef& q, RobotData& data,
            MatrixRef M) const override;
  void coriolis(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd, RobotData& data,
                MatrixRef C) const override;
  void gravity(const VectorCRef& theta, const VectorCRef& q, RobotData& data,
               VectorRef G) const override;
  void regressor(const VectorCRef& q, const VectorCRef& qd, const VectorCRef& qr_d,
                 const VectorCRef& qr_dd, RobotData& data, MatrixRef Y) const override;
  void bias(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd, RobotData& data,
            VectorRef h) const override;

  // The 3 n friction columns [v_k, tanh(v_k / v_s), a_k] per joint at velocity v and
  // acceleration a (n each) into Yf (n x 3 n); zero elsewhere.
  void frictionColumns(const VectorCRef& v, const VectorCRef& a, MatrixRef Yf) const;
  // Friction torque tau_f(qd) (n) for theta (l + 3 n).
  void frictionTorque(const VectorCRef& theta, const VectorCRef& qd, VectorRef tau) const;

  const RobotModel& inner() const { return *inner_; }
  int numInnerParameters() const { return l_inner_; }
  const JointFrictionParams& nominal() const { return params_; }

 private:
  std::shared_ptr<const RobotModel> inner_;
  JointFrictionParams params_;
  int n_, l_inner_;
  Vector theta_;
};

}  // namespace apfc
