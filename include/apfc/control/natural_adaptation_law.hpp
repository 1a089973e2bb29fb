// The physically consistent parameter law of the paper's controller: the log-det natural-gradient
// law of natural_adaptation.hpp (Lee, Kwon, Park and Wensing, "Natural adaptive control for robot
// manipulators with physically consistent parameter adaptation") behind the ParameterAdaptation
// interface, in its tracking form and with the composite prediction-error term.
//
// Parameters theta (l = 10 L + E): the 10 inertial parameters of each of the L links of a full
// parameterisation (chain.hpp's order), then E positive scalars (friction, armature). With the
// Euclidean gradient
//   g = Y^T xb2                                       tracking form (eq. 31 with Y = -Y1)
//   g = Y^T xb2 + k_e Y_f^T (Y_f theta_hat - tau_f)   composite form (composite_adaptation.hpp)
// the rate is the natural gradient of the log-det metric, per link and per scalar
//   J_hat_i_dot = -gamma_i^-1 J_hat_i G_i J_hat_i,   tr(G_i J) = g_i . pi,    x_j_dot = -x_j^2 g_j /
//   gamma_j,
// which keeps the Lyapunov argument of eq. 47 with the divergence in place of theta_tilde^T Gamma1
// theta_tilde. Sampled step (advance()): the exponential map along the held rate,
//   J+ = L exp(h L^-1 J_dot L^-T) L^T,  J = L L^T,      x+ = x exp(h x_dot / x),
// equal to natural_adaptation.hpp's step for J_dot of the law (L^-1 J G J L^-T = L^T G L) and
// positive definite at any step h (exponent clipped to +-10, eigenvalue ratio kept >= 1e-10):
// each pseudo-inertia stays consistent, so M(theta_hat) stays positive definite without an
// inertia floor. Works on the rate it is given, so a projector's change is followed too. With
// options.step = retraction the step is the second-order retraction J/2 + K J^-1 K / 2, K = J + h
// J_dot (pseudo_inertia_retraction.hpp: positive definite at any h, the exponential's step to
// O(h^3)); options.metric_every > 1 forms D_e below on every metric_every-th refresh only.
//
// Composite term normalised per direction (composite->least_squares; composite_metric.hpp): the
// prediction-error part of the rate is -lambda_f P Y_f^T e instead of -k_e (gamma metric)^-1 Y_f^T
// e, P^-1 = G_bar + rho D_e with D_e = lambda_f / k_e blockdiag(gamma_i metric(J_hat_i),
// gamma_j / x_j^2), the same law's metric at theta_hat (refreshed with P on the 10 ms grid): in
// the directions the data do not resolve the natural law's composite term, in the others the
// least-squares rate lambda_f. Its rate is added to the tracking term's before the step, so the
// exponential map keeps every pseudo-inertia positive definite as before. With
// composite->normalisation > 0 its prediction error is normalised, e / m^2
// (prediction_normalisation.hpp), m^2 computed before the sample's record and refresh.
//
// Block x = [theta_hat (l)] (tracking) or [theta_hat (l); Psi (n l); tau_f (n)] (composite).
// Real-time safe after construction.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <memory>
#include <vector>

#include "apfc/control/composite_gate.hpp"
#include "apfc/control/composite_metric.hpp"
#include "apfc/control/natural_law_options.hpp"
#include "apfc/control/parameter_adaptation.hpp"
#include "apfc/control/prediction_normalisation.hpp"

namespace apfc {

// L and E of a model's parameters: L = nq when the first 10 nq names are chain.hpp's full
// inertial parameters (m1, mcx1, ..., Izz_n), E = l - 10 L. Throws std::invalid_argument
// otherwise (the law needs robot.parameterization: full).
void naturalLayout(const RobotModel& model, int& links, int& extra);

// gamma (L + E) from a diagonal gradient gain: the natural law's initial rate along each link's
// mass (and each scalar) equals the gradient law's, gamma_i = Gamma1_mm theta_hat0_m^2 (m the
// link's mass entry), gamma_j = Gamma1_jj theta_hat0_j^2.
Vector naturalGammaFromGamma1(const Matrix& Gamma1, const Vector& theta_hat0, int links, int extra);

// Why theta_hat0 cannot start the natural law, or "" when it can: every link's pseudo-inertia
// positive definite and every extra parameter (friction, armature) > 0, since the law moves each
// on its cone (a scalar on a log scale). The message names the entry (1-based).
std::string naturalStartProblem(const Vector& theta_hat0, int links, int extra);

class NaturalAdaptationLaw final : public ParameterAdaptation {
 public:
  // gamma (L + E), > 0. composite: nullptr for the tracking form. model and constraint must
  // outlive the law. Throws std::invalid_argument on a layout that is not full, a gamma of the
  // wrong size or sign, or a theta_hat0 that is not physically consistent.
  NaturalAdaptationLaw(const RobotModel& model, const HolonomicConstraint& constraint,
                       const Vector& theta_hat0, const Vector& gamma,
                       const CompositeAdaptationParams* composite,
                       const NaturalLawOptions& options = NaturalLawOptions());

  int numParameters() const override { return l_; }
  int stateSize() const override { return l_ + (tpf_ ? tpf_->stateSize() : 0); }
  void initialState(double t0, const JointStart& start, VectorRef x) override;
  Status rate(const AdaptationPoint& p, const VectorCRef& x, VectorRef xdot) noexcept override;
  void advance(double h, const VectorCRef& xdot, VectorRef x) const noexcept override;
  // pi_lambda_min (smallest eigenvalue of the links' pseudo-inertias after the last step),
  // pe_norm for the composite form, pe_m2 (m^2 of the last sample) when it is normalised, and
  // pe_gate (the gate g of the last sample) when it is gated.
  std::vector<std::string> signalNames() const override;
  void signals(VectorRef out) const noexcept override;

 private:
  int n_, l_, links_, extra_;
  Vector theta_hat0_, gamma_;
  double k_e_ = 0.0, lf_ = 0.0;
  std::unique_ptr<TangentPredictionFilter> tpf_;
  Matrix Yf_;                                      // filtered regressor (n x l)
  Vector tf_, pe_;                                 // tau_f, prediction error (n)
  Vector g_;                                       // Euclidean gradient (l)
  std::unique_ptr<CompositeMetric> metric_;        // the least-squares metric (least_squares)
  Matrix De_;                                      // its plain-law metric at theta_hat (l x l)
  std::unique_ptr<PredictionNormalisation> norm_;  // e / m^2 (normalisation > 0)
  std::unique_ptr<CompositeGate> gate_;            // the tracking-error gate (gate > 0)
  Vector gc_;                                      // composite gradient, then its rate (l)
  PseudoInertiaStepFn step_;                       // each link's step (options.step)
  int metric_every_ = 1, refreshes_ = 0;           // D_e's grid: every metric_every_-th refresh
  // D_e at the parameters x (l)
  void plainMetric(const VectorCRef& x) noexcept;
  // the pseudo-inertias of the last step and which links it stepped (the others by Euler), for
  // pi_lambda_min, computed when the signals are read rather than in every step
  mutable std::vector<Eigen::Matrix4d> J_last_;
  mutable std::vector<char> stepped_;
  mutable bool pi_stale_ = false;
  mutable Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig_;
  mutable double pi_min_ = 0.0;
};

}  // namespace apfc
