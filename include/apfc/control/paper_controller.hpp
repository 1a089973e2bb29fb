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
// State z = [theta_hat (l); psi_hat (r p); eps].
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <memory>

#include "apfc/constraint/constraint.hpp"
#include "apfc/control/controller.hpp"
#include "apfc/estimation/taylor_estimator.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

struct PaperControllerParams {
  Matrix K_v;     // velocity-error gain (n x n), symmetric positive definite
  Matrix P;       // position-error gain in xb2 (n x n), symmetric positive definite
  Matrix K_f;     // force gain (n x n), diagonal positive definite ("selective", eq. 20)
  Matrix Gamma1;  // parameter adaptation gain (l x l), SPD; the law uses Gamma1^-1
  Matrix Gamma3;  // Taylor-coefficient adaptation gain (r p x r p), SPD; the law uses Gamma3^-1
  Matrix B;       // input matrix tau = B Gamma (n x n), nonsingular (identity in the paper)
  double rho_lambda = 0.0;  // bound of the Taylor remainder (eq. 13-14) [N], >= 0
  double rho_f = 1.0;       // force-error design constant of eq. 34 and 42-44 [N m], >= 0
  double eta = 0.0;         // bound of the disturbance |T_d| (eq. 16) [N m], >= 0
  double k_eps = 1.0;       // time constant of eps (eq. 35) [s], > 0
  double eps0 = 100.0;      // eps(0), > 0
  double eps_min = 0.0;     // floor of eps, >= 0 (0: the paper)
  Vector theta_hat0;        // initial parameter estimate (l)
  TaylorParams taylor;      // p, T, continuity of the multiplier expansion

  // Throws std::invalid_argument naming the first field that is out of range or mis-sized.
  void validate(int n, int r, int l) const;
};

// rho_lambda from eq. 14 with m = 1 (only the active interval's remainder enters, see
// docs/paper-notes.md): rho_lambda = sum_k T^(p-1) / (p-1)! G_k for bounds |lambda_k^(p)| <= G_k.
double rhoLambdaFromBound(const Vector& lambda_p_bound, double T, int p);

class PaperController final : public Controller {
 public:
  // The model evaluates the controller's estimated dynamics; the constraint gives J and J_s.
  // Both must outlive the controller.
  PaperController(const RobotModel& model, const HolonomicConstraint& constraint,
                  const PaperControllerParams& params);

  int nq() const override { return n_; }
  int numMultipliers() const override { return r_; }
  int numParameters() const override { return l_; }
  int stateSize() const override { return l_ + r_ * prm_.taylor.p + 1; }
  void initialState(double t0, VectorRef z) override;

  Status evaluate(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                  const VectorCRef& z, VectorRef tau, VectorRef zdot) noexcept override;

  double nextEventTime() const override { return taylor_.nextBoundary(); }
  void applyEvent(VectorRef z) noexcept override;
  void advance(double h, const VectorCRef& zdot, VectorRef z) const noexcept override;
  void normalize(VectorRef z) const noexcept override;

  const Vector& lambdaHat() const override { return lambda_hat_; }
  const Vector& lambdaDesired() const override { return lambda_d_; }
  void thetaHat(const VectorCRef& z, VectorRef theta_hat) const override {
    theta_hat = z.head(l_);
  }
  const Vector& actuatorTorque() const override { return Gamma_; }
  std::vector<std::string> signalNames() const override;
  void signals(VectorRef out) const noexcept override;

  const PaperControllerParams& params() const { return prm_; }
  const TaylorSeriesEstimator& taylor() const { return taylor_; }
  // The last evaluate()'s xb1, xb2 (n) and J xb2 (r): the Taylor law's learning signal.
  const Vector& xb1() const { return xb1_; }
  const Vector& xb2() const { return xb2_; }
  const Vector& Jxb2() const { return Jxb2_; }

 private:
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
  Vector xb1_, xb2_, qr_d_, qr_dd_, f_d_, lambda_hat_, lambda_d_, Gamma_, du_, s_, Jxb2_, Kfxb2_,
      wts_, tmp_n_, ytx_;
  Matrix Y_, J_, Js_, Y2_, JJt_, Y2tY2_;
  Eigen::LLT<Matrix> JJt_llt_;
  Eigen::SelfAdjointEigenSolver<Matrix> eig_;
  double rho_ = 0.0, eps_ = 0.0;
};

}  // namespace apfc
