// The paper's adaptive position/force controller without a force sensor (eq. 24-35).
//
//   xb1 = q - q_d,   xb2 = qd - qd_d + P xb1                                        (eq. 24)
//   Y1 theta = M P (xb2 - P xb1) - M qdd_d - C (-P xb1 + qd_d) - G                  (eq. 26)
//            = -Y(q, qd, qr_d, qr_dd) theta,  qr_d = qd_d - P xb1, qr_dd = qdd_d - P (qd - qd_d)
//   Y2 = K_f J^T,   Y3 = Y2 W_lambda                                             (eq. 27, 29)
//   tau = -Y1 theta_hat - Y3 psi_hat - K_v xb2 + (I + K_f) f_d + du                 (eq. 30)
//   theta_hat_dot = Gamma1^-1 Y1^T xb2      (eq. 31 prints theta_hat without the dot)
//   du = -rho^2 xb2 / (rho |xb2| + eps^2)                                           (eq. 32)
//   psi_hat_dot = Gamma3^-1 Y3^T xb2                                                (eq. 33)
//   rho = rho_lambda |Y2| + rho_f + eta                                             (eq. 34)
//   eps_dot = -eps / k_eps  (held at eps_min once reached; eps_min = 0 in the paper)  (eq. 35)
//   f_d = J^T lambda_d  or  f_d = J_s^T F_sd                                        (eq. 37)
//   tau = B Gamma: the actuator torques Gamma = B^-1 tau are reported               (eq. 15)
//
// Aim (Theorem 1): q -> q_d, qd -> qd_d, and |f - f_d| bounded by rho_f / |I + K_f| (eq. 42),
// provided K_v and P have smallest eigenvalues above 1/2 (eq. 46).
//
// Sensorless extensions (docs/sensorless.md, docs/force-observability.md), all off by default:
//   estimator   the lambda_hat that replaces W_lambda psi_hat in eq. 30 (rest of eq. 30 unchanged):
//               taylor (the paper), model_multiplier, momentum_observer, or
//               blend: lambda_hat = (1 - w) W_lambda psi_hat + w lambda_obs, or
//               measured: lambda_hat = lambda_meas, a force sensor's reading passed in by
//               setForceMeasurement() (not sensorless: the adaptive controller with a force
//               sensor, controller.type adaptive_sensor, docs/baselines.md; cf. Carelli & Kelly)
//   adaptation  gradient (eq. 31, the paper) or composite (tracking term + tangent-space
//               prediction error)
//   theta_min, theta_max  optional box for theta_hat (projection)
//   inertia_floor         optional projection keeping lambda_min(M(theta_hat, q)) >= delta
//
// State z = [theta_hat (l); psi_hat (r p); eps] (the paper), followed by, only when configured:
//   lambda_mm (r)        filtered model multiplier          (model_multiplier.time_constant > 0)
//   tau_held (n); flag   torque of the previous sample       (model_multiplier.torque = held)
//   s (n)                momentum-observer state             (momentum_observer used)
//   Psi (n l); tau_f (n); Gram (l l)   composite filters and identifiability record (composite)
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <memory>

#include "apfc/constraint/constraint.hpp"
#include "apfc/control/adaptation.hpp"
#include "apfc/control/controller.hpp"
#include "apfc/control/desired_force.hpp"
#include "apfc/control/paper_params.hpp"
#include "apfc/estimation/model_multiplier.hpp"
#include "apfc/estimation/momentum_observer.hpp"
#include "apfc/estimation/multiplier_estimator.hpp"
#include "apfc/estimation/taylor_estimator.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

class PaperController final : public Controller {
 public:
  // The model evaluates the controller's estimated dynamics; the constraint gives J and J_s.
  // Both must outlive the controller.
  PaperController(const RobotModel& model, const HolonomicConstraint& constraint,
                  const PaperControllerParams& params);

  int nq() const override { return n_; }
  int numMultipliers() const override { return r_; }
  int numParameters() const override { return l_; }
  int stateSize() const override { return nz_; }
  void initialState(double t0, VectorRef z) override;
  // The joint state the run starts from, used by initialState() for the momentum observer
  // (s0 = M_hat(q0) qd0) and the composite filters (Psi(0)); without it a start from rest is
  // assumed (the paper's scenario starts from rest). Configuration time; may throw.
  void setInitialJointState(const Vector& q0, const Vector& qd0);

  Status evaluate(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                  const VectorCRef& z, VectorRef tau, VectorRef zdot) noexcept override;

  // The next Taylor interval (infinity when the Taylor estimate is not used).
  double nextEventTime() const override;
  void applyEvent(VectorRef z) noexcept override;
  void advance(double h, const VectorCRef& zdot, VectorRef z) const noexcept override;
  void normalize(VectorRef z) const noexcept override;
  // The measured estimator: lambda_meas (r) for the next evaluate(). Real-time safe.
  bool usesForceMeasurement() const override {
    return prm_.estimator == MultiplierEstimator::Measured;
  }
  void setForceMeasurement(const VectorCRef& lambda_meas) noexcept override;

  const Vector& lambdaHat() const override { return lambda_hat_; }
  const Vector& lambdaDesired() const override { return desired_.lambdaD(); }
  void thetaHat(const VectorCRef& z, VectorRef theta_hat) const override { theta_hat = z.head(l_); }
  const Vector& actuatorTorque() const override { return Gamma_; }
  std::vector<std::string> signalNames() const override;
  void signals(VectorRef out) const noexcept override;

  const PaperControllerParams& params() const { return prm_; }
  const TaylorSeriesEstimator& taylor() const { return taylor_; }
  // The last evaluate()'s xb1, xb2 (n) and J xb2 (r): the Taylor law's learning signal.
  const Vector& xb1() const { return xb1_; }
  const Vector& xb2() const { return xb2_; }
  const Vector& Jxb2() const { return Jxb2_; }
  // The last evaluate()'s Taylor estimate W_lambda psi_hat and observable estimate (model
  // multiplier or observer; zero when unused), r each. lambdaHat() is what eq. 30 used.
  const Vector& lambdaTaylor() const { return lambda_taylor_; }
  const Vector& lambdaObservable() const { return lambda_obs_; }
  // The last evaluate()'s composite prediction error e = Y_f theta_hat - tau_f (n; zero otherwise).
  const Vector& predictionError() const { return pe_; }
  // The last evaluate()'s smallest eigenvalue of M(theta_hat, q) (inertia_floor > 0; else 0).
  double inertiaMin() const { return mhat_min_; }
  // Identifiability of theta on the constrained motion so far: the Gram integral Y_f^T Y_f dt read
  // from z (composite law; rank 0 otherwise). Allocates; not for the loop.
  Identifiability identifiability(const VectorCRef& z) const;
  // Offsets in z of the optional blocks (-1 when absent), for tests and tools.
  int observerStateOffset() const { return off_obs_; }
  int compositeStateOffset() const { return off_cmp_; }
  int gramOffset() const { return off_gram_; }

 private:
  bool usesTaylor() const;
  bool usesModelMultiplier() const;
  bool usesObserver() const;

  const RobotModel& model_;
  const HolonomicConstraint& constraint_;
  PaperControllerParams prm_;
  int n_, r_, l_, rp_;
  TaylorSeriesEstimator taylor_;
  std::unique_ptr<RobotData> rdata_;
  std::unique_ptr<ConstraintData> cdata_;
  Matrix Gamma1_inv_, Gamma3_inv_, IpKf_;
  Eigen::PartialPivLU<Matrix> B_lu_;
  bool B_identity_;
  // workspace
  Vector xb1_, xb2_, qr_d_, qr_dd_, lambda_hat_, Gamma_, du_, s_, Jxb2_, Kfxb2_, wts_, tmp_n_, ytx_;
  Matrix Y_, J_, Y2_, Y2tY2_;
  DesiredForce desired_;  // lambda_d and f_d (eq. 37)
  Eigen::SelfAdjointEigenSolver<Matrix> eig_;
  double rho_ = 0.0, eps_ = 0.0;

  // sensorless extensions
  std::unique_ptr<ModelMultiplierEstimator> mm_;
  std::unique_ptr<MomentumObserver> obs_;
  std::unique_ptr<TangentPredictionFilter> tpf_;
  double w_ = 1.0;  // weight of the observable estimate in eq. 30
  bool have_q0_ = false;
  Vector q0_, qd0_;
  int nz_;                                           // state size
  int off_mmf_ = -1, off_held_ = -1, off_obs_ = -1;  // optional blocks of z
  int off_cmp_ = -1, off_gram_ = -1;
  Vector lambda_meas_;  // the last force measurement (measured estimator), r
  Vector lambda_taylor_, lambda_obs_, lambda_raw_, r_obs_, tau_last_, pe_, tf_, tmp_l_;
  Matrix Yf_, Fmm_, gram_;
  mutable Eigen::SelfAdjointEigenSolver<Matrix> gram_eig_;
  // inertia floor: M_hat (n x n), its eigenvalues, M(.) v as a regressor (n x l), gradient (l)
  Matrix Mhat_, Mv_, Yz_, Mshift_;
  Eigen::SelfAdjointEigenSolver<Matrix> Meig_;
  Eigen::LLT<Matrix> Mshift_llt_;  // of M_hat - mu I, for the eigenvector of lambda_min
  Vector vmin_, zero_n_, gmin_, Ginv_g_;
  double mhat_min_ = 0.0;  // last evaluate()'s lambda_min(M_hat) (inertia floor on; else 0)
  bool floor_active_ = false;
};

}  // namespace apfc
