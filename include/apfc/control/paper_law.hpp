// The paper's control law, eq. 24-35, for any multiplier estimate (multiplier_source.hpp):
//
//   xb1 = q - q_d,   xb2 = qd - qd_d + P xb1                                        (eq. 24)
//   Y1 theta = M P (xb2 - P xb1) - M qdd_d - C (-P xb1 + qd_d) - G                  (eq. 26)
//            = -Y(q, qd, qr_d, qr_dd) theta,  qr_d = qd_d - P xb1, qr_dd = qdd_d - P (qd - qd_d)
//   Y2 = K_f J^T                                                                    (eq. 27)
//   tau = -Y1 theta_hat - Y2 lambda_hat - K_v xb2 + (I + K_f) f_d + du              (eq. 30)
//   du = -rho^2 xb2 / (rho |xb2| + eps^2)                                           (eq. 32)
//   rho = rho_lambda |Y2| + rho_f + eta                                             (eq. 34)
//   eps_dot = -eps / k_eps  (held at eps_min once reached; eps_min = 0 in the paper)  (eq. 35)
//   f_d = J^T lambda_d  or  f_d = J_s^T F_sd                                        (eq. 37)
//   Gamma = B^-1 tau, the actuator torques                                          (eq. 15)
// In the paper lambda_hat = W_lambda psi_hat, so that Y2 lambda_hat = Y3 psi_hat (eq. 29, 30).
//
// The estimate comes in affine form lambda_hat = a + B_tau tau (a: r, B_tau: r x n). With B_tau
// != 0 (the model multiplier of the current torque) eq. 30 is an algebraic loop, solved here in
// closed form: with u = tau at lambda_hat = a, (I + B_tau Y2) (lambda_hat - a) = B_tau u.
//
// Aim (Theorem 1): q -> q_d, qd -> qd_d, |f - f_d| <= rho_f / |I + K_f| (eq. 41, 42), given
// K_v, P with smallest eigenvalues above 1/2 (eq. 46).
//
// Const after construction; every buffer lives in a PaperLawData built once from the law.
#pragma once

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <memory>

#include "apfc/constraint/constraint.hpp"
#include "apfc/control/desired_force.hpp"
#include "apfc/control/law_terms.hpp"
#include "apfc/control/paper_params.hpp"
#include "apfc/model/robot_model.hpp"
#include "apfc/trajectory/reference.hpp"

namespace apfc {

class PaperLaw;

// Workspace of a PaperLaw; after update() it holds the law's signals. The sizes are bounded at
// compile time by MaxN, MaxR, MaxL (n, r, l; Eigen's fixed maximum sizes: no heap, and products
// small enough to be written out inline), exactly those when Exact (every loop unrolled), or
// dynamic (PaperLawData, any size): the same law runs on each (PaperLaw::update is a template on
// the workspace).
template <int MaxN, int MaxR, int MaxL, bool Exact = false>
struct PaperLawWork {
  static constexpr int kDyn = Eigen::Dynamic;
  // a compile-time size: the bound when exact, else dynamic
  template <int Max>
  static constexpr int kSize = Exact ? Max : kDyn;
  // (Eigen stores a matrix of one row row-major)
  template <int R, int C>
  using Mat = Eigen::Matrix<double, kSize<R>, kSize<C>,
                            R == 1 && C != 1 ? Eigen::RowMajor : Eigen::ColMajor, R, C>;
  using VecN = Eigen::Matrix<double, kSize<MaxN>, 1, 0, MaxN, 1>;
  using VecR = Eigen::Matrix<double, kSize<MaxR>, 1, 0, MaxR, 1>;
  using MatNL = Mat<MaxN, MaxL>;
  using MatRN = Mat<MaxR, MaxN>;
  using MatNR = Mat<MaxN, MaxR>;
  using MatRR = Mat<MaxR, MaxR>;
  static constexpr bool kDynamic = MaxN == kDyn;

  explicit PaperLawWork(const PaperLaw& law);

  std::unique_ptr<RobotData> rdata;
  std::unique_ptr<ConstraintData> cdata;
  std::unique_ptr<LawTerms<PaperLawWork>> terms;  // Y and J in one call (fixed sizes only)
  VecN xb1, xb2;                                  // tracking errors (n, eq. 24)
  VecN qr_d, qr_dd;  // reference velocity and acceleration of eq. 26 (n)
  VecN tmp_n, du;    // scratch, robust term (n, eq. 32)
  MatNL Y;           // regressor Y = -Y1 (n x l, eq. 26); not formed when products_only
  // the route of the dynamic sizes when no part reads Y (set by the owner): Y theta_hat and
  // Y^T xb2 (ytx) by RobotModel::regressorProducts, Y not formed; the fixed sizes form Y
  bool products_only = false;
  Vector ytx;   // Y^T xb2 (l), filled when products_only
  MatRN J;      // constraint Jacobian (r x n)
  MatNR Y2;     // K_f J^T (n x r, eq. 27)
  MatRR Y2tY2;  // its Gram (r x r)
  VecR a;       // the estimate at zero torque (r), filled by the source
  MatRN B_tau;  // its torque map (r x n), filled by a torque-dependent source
  MatRR loop;   // I + B_tau Y2 (r x r)
  Eigen::PartialPivLU<MatRR> loop_lu;
  VecR dlambda;          // lambda_hat - a (r)
  Vector lambda_hat;     // the estimate eq. 30 used (r)
  VecR Jxb2;             // J xb2 (r)
  Vector Gamma;          // actuator torques B^-1 tau (n, eq. 15)
  DesiredForce desired;  // lambda_d (r) and f_d (n), eq. 37
  Eigen::SelfAdjointEigenSolver<MatRR> eig;
  double rho = 0.0;       // eq. 34
  double xb2_norm = 0.0;  // |xb2| of eq. 32, kept for the signals
  double eps = 0.0;       // eq. 35
};

// Any size (the baseline of the fixed-size path, and every model that does not fit it).
using PaperLawData = PaperLawWork<Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>;
// The fixed-size path: n <= 7 joints, r <= 3 multipliers, l <= 7 parameters (the two-link and
// small planar arms; see PaperLaw::fitsFixedSize). Every bound below 8, Eigen's threshold for its
// general matrix-vector kernel: the products are written out inline.
using PaperLawFixedData = PaperLawWork<7, 3, 7>;
// The paper's two-link on its worktable with the masses as parameters: n = 2, r = 1, l = 2 exactly.
using PaperLawTwoLinkData = PaperLawWork<2, 1, 2, true>;

class PaperLaw {
 public:
  // model and constraint must outlive the law; params validated here (throws).
  PaperLaw(const RobotModel& model, const HolonomicConstraint& constraint,
           const PaperControllerParams& params);

  int nq() const { return n_; }
  int numMultipliers() const { return r_; }
  int numParameters() const { return l_; }
  const RobotModel& model() const { return model_; }
  const HolonomicConstraint& constraint() const { return constraint_; }
  const PaperControllerParams& params() const { return prm_; }

  // tau (n) of eq. 30 at (q, qd) for the reference ref, theta_hat (l), eps, and the estimate
  // lambda_hat = d.a + d.B_tau tau (d.B_tau read only when torque_dependent); d.lambda_hat is the
  // estimate used. On failure tau is zero. Real-time safe.
  // Instantiated for PaperLawData, PaperLawFixedData and PaperLawTwoLinkData.
  template <class Work>
  Status update(const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                const VectorCRef& theta_hat, double eps, bool torque_dependent, Work& d,
                VectorRef tau) const noexcept;
  // n, r and l within PaperLawFixedData's bounds; equal to PaperLawTwoLinkData's.
  bool fitsFixedSize() const { return n_ <= 7 && r_ <= 3 && l_ <= 7; }
  bool fitsTwoLinkSize() const { return n_ == 2 && r_ == 1 && l_ == 2; }

  // eps_dot (eq. 35), zero at the floor eps_min; its exact advance over h; the floor.
  double epsRate(double eps) const { return eps > prm_.eps_min ? -eps / prm_.k_eps : 0.0; }
  double advanceEps(double h, double eps) const noexcept {
    // eps_dot = -eps / k_eps over h exactly (eq. 35); the factor of the last h kept
    if (h != exp_h_) newStep(h);
    return eps * exp_factor_;
  }
  double clampEps(double eps) const { return eps < prm_.eps_min ? prm_.eps_min : eps; }

 private:
  template <int, int, int, bool>
  friend struct PaperLawWork;
  void newStep(double h) const noexcept;
  const RobotModel& model_;
  const HolonomicConstraint& constraint_;
  PaperControllerParams prm_;
  int n_, r_, l_;
  Matrix IpKf_;  // I + K_f
  // the gains P, K_v, K_f all diagonal (the paper's): their products as elementwise ones, which
  // give the same values as the dense products (the off-diagonal terms add exact zeros)
  bool diagonal_gains_;
  Vector P_d_, Kv_d_, Kf_d_, IpKf_d_;  // the diagonals (n)
  Eigen::PartialPivLU<Matrix> B_lu_;
  bool B_identity_;
  // exp(-h / k_eps) of the last h (eq. 35): a sampled run advances by the same h every sample
  mutable double exp_h_ = 0.0, exp_factor_ = 1.0;
};

}  // namespace apfc
