// The tangent-space prediction filter of the composite adaptation laws (adaptation.hpp,
// composite_adaptation.hpp, natural_adaptation_law.hpp).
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
#pragma once

#include <Eigen/Cholesky>
#include <memory>

#include "apfc/constraint/constraint.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

// The filtered tangent-space regressor Y_f and its filter state [Psi (n x l, column-major);
// tau_f (n); P (n x l); T (n); h_s (1)]: P = N Phi at the last filter sample, T = tau at the last
// sample, h_s the length of the last filter step (0 until the first sampled step, and always in
// continuous mode). With a filter period (decimated) the state goes on [Y_f (n x l); tau_f (n);
// c (1)]: the outputs held since the last filter sample and the samples since it.
// Real-time safe after construction.
//
// Decimated (filter_period = k h, k > 1; sampled mode): the filter samples its inputs at every
// k-th loop sample t_K and advances over K = k h exactly for the held input; at the samples
// between it returns the Y_f, tau_f of t_K (no kinematics, no regressors) and only records the
// torque. Its consistent discretisation is advance()'s with h -> K: Psi and tau_f delayed by
// K / 2, Y_f's undelayed term the mean of N Phi at t_K and t_K - K, tau_f's input N_K (tau_K +
// tau_K-1) / 2 (the torques of the two loop samples around t_K: the plant's piecewise-constant
// torque at t_K to O(h^2)), so Y_f theta - tau_f = O(K^2) at t_K; between samples the held pair
// is up to K old (Y_f and tau_f together, so the prediction stays consistent). k = 1 (period 0 or
// h) is the undecimated filter, bit for bit.
class TangentPredictionFilter {
 public:
  // model and constraint must outlive the filter. filter_period [s] >= 0 (0: every sample).
  // Sizes every buffer (may allocate).
  TangentPredictionFilter(const RobotModel& model, const HolonomicConstraint& constraint,
                          double filter_bandwidth, double filter_period = 0.0);

  int nq() const { return n_; }
  int numParameters() const { return l_; }
  // Length of the filter state: 2 n l + 2 n + 1, and n l + n + 1 more with a filter period.
  int stateSize() const {
    return 2 * n_ * l_ + 2 * n_ + 1 + (period_ > 0.0 ? n_ * l_ + n_ + 1 : 0);
  }
  double bandwidth() const { return lf_; }
  double filterPeriod() const { return period_; }
  // The decimation k for a loop period h: round(filter_period / h), at least 1.
  int decimation(double h) const noexcept;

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
  // Decimated: over the loop's sample h; a filter sample (c = 0) steps the filter over k h.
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
  double period_;  // filter period [s] (0: every sample)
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
  Matrix Yf_k_;   // decimated: Y_f and tau_f of the last filter sample, for advance() to hold
  Vector tf_k_;
  Eigen::LLT<Matrix> JJt_llt_;
  bool fused_ = true;
};

}  // namespace apfc
