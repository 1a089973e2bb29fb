// Parameter adaptation of the paper's controller: the paper's gradient law (eq. 31) or a composite
// law (Slotine and Li 1989) that adds a prediction-error term, the prediction being made in the
// tangent space of the constraint so that the unmeasured multipliers drop out exactly.
//
// Filtered tangent-space regressor (no joint acceleration, no lambda). With p = M qd = Phi(q, qd)
// theta and G - C^T qd = Xi(q, qd) theta, the plant gives pdot + Xi theta = tau - J^T lambda
// (Mdot = C + C^T). The null-space projector of J,
//   N = I - J^T (J J^T)^-1 J   (n x n, N J^T = 0),
// removes lambda: d/dt(N p) - Ndot p + N Xi theta = N tau. Through the filter
// W(s) = lambda_f / (s + lambda_f), W[d/dt u] = lambda_f (u - W[u]) with W[u](0) = u(0), so
//   Y_f theta = tau_f,   Y_f = lambda_f N Phi + Psi,   tau_f = W[N tau],
//   Psi = W[N Xi - Ndot Phi - lambda_f N Phi],   Psi(0) = -lambda_f N Phi(q0, qd0),
// holds for all t, whatever lambda is. The prediction error e = Y_f theta_hat - tau_f = -Y_f
// theta_tilde is then exactly linear in the parameter error. Ndot from Jdot: the task constraints'
// direct form, else polarization of Jdot qd (constraint/jacobian_rate.hpp); N Phi, N Xi - Ndot Phi
// through J (control/projected_regressors.hpp).
// (The alternative, the model-corrected torque tau - J^T lambda_hat, would leave the term
// J^T (lambda - lambda_hat(theta_hat)) in e, nonlinear in theta_tilde; see docs/sensorless.md.)
//
// Composite law (the tracking term is eq. 31; theta_tilde = theta - theta_hat):
//   theta_hat_dot = -Gamma1^-1 (Y^T xb2 + k_e Y_f^T e),     Y = -Y1 (eq. 26)
// and the parameter-identifiability record Gram = integral Y_f^T Y_f dt (l x l): the squared
// singular values of the stacked tangent-space regressor over the run.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <memory>
#include <string>

#include "apfc/constraint/constraint.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

// Natural, NaturalComposite: the physically consistent law (natural_adaptation_law.hpp).
enum class AdaptationLaw { Gradient, Composite, Natural, NaturalComposite };

// "gradient", "composite", "natural", "natural_composite".
const char* toString(AdaptationLaw a) noexcept;
// Inverse of toString; throws std::invalid_argument listing the valid names.
AdaptationLaw parseAdaptationLaw(const std::string& name);

struct CompositeAdaptationParams {
  // Weight k_e of the prediction-error term [(rad/s) / (N m)], finite, >= 0 (0: the gradient law
  // plus the identifiability record). The parameter error decays at the rate of the eigenvalues of
  // Gamma1^-1 k_e Y_f^T Y_f; the default suits the paper's scenario (Gamma1 = 10 I, |Y_f| ~ 1),
  // scale it with Gamma1 / |Y_f|^2 elsewhere. Sampled mode (explicit Euler) needs
  // h k_e max eig(Gamma1^-1 Y_f^T Y_f) < 2. Scenario key composite.gain.
  double gain = 1000.0;
  // Bandwidth lambda_f of the filter lambda_f / (s + lambda_f) [1/s], finite, > 0. In sampled mode
  // the filters are advanced exactly for a held input, so any lambda_f h is stable.
  // Scenario key composite.filter_bandwidth.
  double filter_bandwidth = 10.0;
  // The prediction-error term's metric (composite_metric.hpp): false, the plain -k_e Gamma1^-1
  // Y_f^T e; true, normalised per direction, -lambda_f P Y_f^T e with P^-1 a forgetting average
  // of Y_f^T Y_f plus cutoff times the plain law's metric, so that every direction above the
  // cutoff converges at lambda_f (the design's omega_a). The designed default (controller.tuning:
  // auto with composite.gain designed). Scenario key composite.metric: plain | least_squares.
  bool least_squares = false;
  // Its forgetting rate beta [1/s], finite, >= 0 (0: the average since the start). Scenario key
  // composite.forgetting.
  double forgetting = 0.05;
  // Its cutoff rho, finite, > 0: the generalised eigenvalue (against the plain law's metric, the
  // strongest direction at about 1) below which a direction stays at the plain law's pace.
  // With cutoff_time > 0 it is the final value of a start-up schedule (composite_metric.hpp),
  // rho(t) = cutoff + (cutoff_start - cutoff) e^(-(t - t0) / cutoff_time); designed with
  // controller.tuning: auto (docs/tuning.md). Scenario keys composite.cutoff,
  // composite.cutoff_start (finite, > 0) and composite.cutoff_time [s] (finite, >= 0; 0: constant).
  double cutoff = 1e-3;
  double cutoff_start = 1e-3;
  double cutoff_time = 0.0;
  // The least-squares term's prediction error normalised (prediction_normalisation.hpp):
  // e_n = e / m^2, m^2 = 1 + gamma_n tr(Y_f P Y_f^T), so that the term's rate is below
  // lambda_f / gamma_n along every direction whatever Y_f's size. gamma_n (dimensionless) finite,
  // >= 0 (0: off, the unnormalised term); with normalise_record the record takes Y_f^T Y_f / m^2
  // too. Scenario keys composite.normalisation, composite.normalise_record.
  double normalisation = 0.0;
  bool normalise_record = false;
  // The least-squares term held off during the start's transient (composite_gate.hpp): gate
  // s_0 [rad/s] (finite, >= 0; 0: off) weights the record's increment and the term by
  // 1 / (1 + (|x_b2| / s_0)^2); settle_time T_s [s] (finite, >= 0; 0: off) forgets the metric's
  // start term over T_s instead of 1 / lambda_f. gate_time T_w [s] (finite, >= 0; 0: the whole
  // run) confines the gate to the start: c1's weight up to T_w, a raised-cosine taper to 1 at
  // 2 T_w, 1 after. Scenario keys composite.gate, composite.settle_time, composite.gate_time.
  double gate = 0.0;
  double settle_time = 0.0;
  double gate_time = 0.0;
};

// The filtered tangent-space regressor Y_f and its filter state [Psi (n x l, column-major);
// tau_f (n); P (n x l); T (n); h_s (1)]: P = N Phi and T = tau at the last sample, h_s the length
// of the last sample (0 until the first sampled step, and always in continuous mode).
// Real-time safe after construction.
class TangentPredictionFilter {
 public:
  // model and constraint must outlive the filter. Sizes every buffer (may allocate).
  TangentPredictionFilter(const RobotModel& model, const HolonomicConstraint& constraint,
                          double filter_bandwidth);

  int nq() const { return n_; }
  int numParameters() const { return l_; }
  // Length of the filter state: 2 n l + 2 n + 1.
  int stateSize() const { return 2 * n_ * l_ + 2 * n_ + 1; }
  double bandwidth() const { return lf_; }

  // The state at a start from (q0, qd0): Psi = -lambda_f N Phi(q0, qd0), tau_f = 0, P = N Phi(q0,
  // qd0), T = 0, h_s = 0.
  Status initialState(const VectorCRef& q0, const VectorCRef& qd0, VectorRef x) noexcept;

  // Y_f (n x l) and tau_f (n) from the state x, and the state's derivative xdot under the
  // applied torque tau (n). Ok, or SingularConstraint when J J^T is singular. After a sampled
  // step (h_s > 0) the undelayed term is the mean of the last two samples and tau_f's torque input
  // the mean of the last two torques (advance()).
  Status evaluate(const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau,
                  const VectorCRef& x, MatrixRef Yf, VectorRef tau_f, VectorRef xdot) noexcept;

  // Sampled mode: advances x over a sample h after evaluate() at its start, each filter's input
  // held (exact for a held input), then P = N Phi, T = tau and h_s = h of that evaluate().
  // Consistent discretisation: a held input delays a filter by h / 2 to O(h^2), W_h[u](t_k) =
  // W[u](t_k - h / 2), so Y_f and tau_f are all taken at t_k - h / 2:
  //   Y_f = lambda_f N (Phi_k + Phi_k-1) / 2 + Psi,   tau_f's input N_k (tau_k + tau_k-1) / 2
  // (the plant holds tau_j over [t_j, t_j+1], so the window of width h centred on t_k sees
  // tau_k-1 and tau_k for half of it each). At the true parameters Y_f theta - tau_f is O(h^2).
  // Against undelayed lambda_f N Phi_k (the filters' inputs held, former step) it was of order
  // h/2 d/dt(N G) (0.0155 N m on random arm 6 with gravity at 1 kHz, linear in h); the means use
  // only samples already taken, where ramps over the coming sample extrapolated a signal built on
  // measured velocities (tests/arm/sampled_prediction.cpp, docs/tuning.md).
  void advance(double h, const VectorCRef& xdot, VectorRef x) const noexcept;

  // After evaluate(): N (n x n), Ndot (n x n), Jdot (r x n), the momentum regressor Phi (n x l)
  // and Xi (n x l). For tests and logs.
  const Matrix& projector() const { return N_; }
  const Matrix& projectorRate() const { return Nd_; }
  const Matrix& jacobianRate() const { return Jd_; }
  const Matrix& momentumRegressor() const { return Phi_; }
  const Matrix& biasRegressor() const { return Xi_; }
  // r = 1: the projected regressors, Y_f and Psi_dot in one pass over the columns (default), or
  // through projectedRegressors() and whole-matrix updates (false: the previous route, the
  // benchmark's baseline); the same values to rounding.
  void setFusedColumns(bool on) { fused_ = on; }

 private:
  // N, Ndot, Phi, Xi at (q, qd)
  Status kinematics(const VectorCRef& q, const VectorCRef& qd) noexcept;
  // Y_f and Psi_dot after kinematics(): through projectedRegressors(), or fused for r = 1
  void columns(const VectorCRef& x, MatrixRef Yf, MatrixRef Psi_dot) noexcept;
  void filterColumnsOne(const VectorCRef& x, MatrixRef Yf, MatrixRef Psi_dot) noexcept;

  const RobotModel& model_;
  const HolonomicConstraint& constraint_;
  int n_, r_, l_;
  double lf_;
  std::unique_ptr<RobotData> rdata_;
  std::unique_ptr<ConstraintData> cdata_;
  Matrix J_, Jd_;         // J, Jdot (r x n)
  Matrix A_, Ad_;         // (J J^T)^-1 and its rate (r x r)
  Matrix Jp_, Jpd_;       // J^+ = J^T (J J^T)^-1 and its rate (n x r)
  Matrix N_, Nd_;         // projector and its rate (n x n)
  Matrix Phi_, Xi_, Yg_;  // regressors of p, G - C^T qd, G (n x l)
  Matrix Ytmp_, NPhi_;    // scratch (n x l)
  Matrix rr_;             // scratch (r x r)
  Vector zero_n_, e_n_, v_n_, jp_, jm_;
  Vector tau_k_;  // tau of the last evaluate() (n)
  Eigen::LLT<Matrix> JJt_llt_;
  bool fused_ = true;
};

// Numerical summary of the identifiability record Gram = integral Y_f^T Y_f dt.
struct Identifiability {
  int rank = 0;            // singular values above 1e-8 sigma_max and above 1e-12 (rounding)
  double sigma_min = 0.0;  // smallest singular value of the stacked regressor [N m s^0.5]
  double sigma_max = 0.0;  // largest singular value
  double condition = 0.0;  // sigma_max / sigma_min (inf when sigma_min = 0)
};

// Summary of a Gram matrix (l x l, symmetric positive semidefinite). Allocates; not for the loop.
Identifiability identifiability(const MatrixCRef& gram);

// Box projection of a parameter rate (Ioannou and Sun 1996, sec. 8.5): components that would push
// theta beyond [theta_min, theta_max] from the boundary are set to zero. With a diagonal Gamma1
// this keeps theta_tilde^T Gamma1 theta_tilde non-increasing wherever the unprojected law does,
// when the true theta lies in the box. Real-time safe.
void projectRate(const VectorCRef& theta, const VectorCRef& theta_min, const VectorCRef& theta_max,
                 VectorRef theta_dot) noexcept;

}  // namespace apfc
