// Least-squares identification of theta in free motion (issue 12, docs/contact-tasks.md section 4),
// from the joint readings and the applied torque over the excitation phase: no acceleration, no
// force sensor.
//
// Filtered momentum regressor. With p = M qd = Phi(q, qd) theta and G - C^T qd = Xi(q, qd) theta,
// a free arm obeys p_dot + Xi theta = tau (Mdot = C + C^T, Property 2; eq. 15 with lambda = 0).
// Through W(s) = a / (s + a), W[d/dt u] = a (u - W[u]) with W[u](0) = u(0), so
//   Y_f theta = tau_f,   Y_f = a Phi + Psi,   tau_f = W[tau],
//   Psi = W[Xi - a Phi],   Psi(0) = -a Phi(q0, qd0),   tau_f(0) = 0,
// exactly, for every t (the free-space case N = I of TangentPredictionFilter, adaptation.hpp).
// A JointFrictionModel adds tau_f(qd) = fv qd + fc tanh(qd / v_s) to Xi theta and the armature to
// M, so its fv, fc, ia are identified with the rest.
// Sampled at period h: tau is held over the sample (exact), Xi - a Phi by its value at the sample's
// start (the filters' exact step for a held input).
//
// Estimate. Over the samples after `skip` (the filter's start), the normal equations
//   A = sum Y_f^T Y_f,   b = sum Y_f^T tau_f
// are accumulated, and solve() returns the ridge estimate pulled towards a prior theta_0 in the
// directions the motion did not excite:
//   (A + mu D) theta = b + mu D theta_0,   D = diag(A) + 1e-12 tr(A) / l,   mu = prior_weight.
// conditionNumber() is that of the stacked regressor over its numerical rank,
// sqrt(cond(D^-1/2 A D^-1/2)) (column-scaled, so units do not count).
//
// Construction sizes every buffer (throws std::invalid_argument); reset(), step() and solve() are
// real-time safe.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <memory>

#include "apfc/model/robot_model.hpp"

namespace apfc {

class JointFrictionModel;

struct FreeIdentificationParams {
  double filter_bandwidth = 10.0;  // a [1/s], finite > 0
  double skip = 0.5;               // [s] of the filter's start not used, >= 0
  double prior_weight = 1e-6;      // mu, finite >= 0
};

class FreeIdentification {
 public:
  // model must outlive the identification.
  FreeIdentification(const RobotModel& model, const FreeIdentificationParams& params);

  // Clears the sums and starts the filters at (q0, qd0), time t0. Real-time safe.
  void reset(double t0, const VectorCRef& q0, const VectorCRef& qd0) noexcept;
  // One sample at t: (q, qd) read now, tau_prev the torque held over the last h seconds.
  void step(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau_prev,
            double h) noexcept;
  // The estimate from the samples so far (false, theta unchanged: no sample, or not finite).
  bool solve(const VectorCRef& theta_prior, VectorRef theta) noexcept;

  long samples() const { return samples_; }
  // After solve(): the column-scaled condition number of the stacked regressor (0 before).
  double conditionNumber() const { return cond_; }
  // After solve(): the numerical rank of the stacked regressor (eigenvalues of the column-scaled
  // A above 1e-12 of the largest); conditionNumber() is over these.
  int rank() const { return rank_; }
  // A = sum Y_f^T Y_f (l x l): theta^T A theta is the sum of the squared filtered torques theta
  // predicts over the samples.
  const Matrix& normalMatrix() const { return A_; }
  // The rms of tau_f - Y_f theta over the samples at the last solve() [N m].
  double residualRms() const { return rms_; }
  const FreeIdentificationParams& params() const { return p_; }

 private:
  void regressors(const VectorCRef& q, const VectorCRef& qd) noexcept;

  const RobotModel& model_;
  const JointFrictionModel* friction_;  // the model, if it carries joint friction
  FreeIdentificationParams p_;
  int n_, l_;
  std::unique_ptr<RobotData> data_;
  Matrix Phi_, Xi_, Yg_, Ytmp_, Psi_, U_, Yf_, A_, Areg_;
  Vector tau_f_, b_, rhs_, sol_, d_, e_n_, zero_n_;
  double t0_ = 0.0, cond_ = 0.0, rms_ = 0.0, tt_ = 0.0;  // tt_: sum tau_f^T tau_f
  long samples_ = 0;
  int rank_ = 0;
  bool started_ = false;
  Eigen::LDLT<Matrix> ldlt_;
  Eigen::SelfAdjointEigenSolver<Matrix> eig_;
};

}  // namespace apfc
