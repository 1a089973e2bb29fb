// Physically consistent parameter adaptation: the log-det (Bregman divergence) natural-gradient
// law of Lee, Kwon, Park and Wensing, "Natural adaptive control for robot manipulators with
// physically consistent parameter adaptation", on the pseudo-inertias of pseudo_inertia.hpp, in its tracking-error form and with the
// composite prediction-error term (Slotine and Li 1989; docs/sensorless.md, sec. 4).
//
// Parameters theta (l = 10 L + E): the 10 inertial parameters of each of L links (chain.hpp's
// order) followed by E positive scalars (joint friction and armature, joint_friction_model.hpp).
// The gradient law adapts theta_hat_dot = -Gamma1^-1 g with the Euclidean gradient
//   g = Y^T xb2                                      tracking form (eq. 31 with Y = -Y1)
//   g = Y^T xb2 + k_e Y_f^T (Y_f theta_hat - tau_f)  composite form (docs/sensorless.md, sec. 4)
// This law replaces 1/2 theta_tilde^T Gamma1 theta_tilde in the Lyapunov function by
//   sum_i gamma_i D(J_i || J_hat_i) + sum_j gamma_j d(x_j || x_hat_j),
//   D(J || J_hat) = log det J_hat - log det J + tr(J_hat^-1 J) - 4,
//   d(x || x_hat) = log(x_hat / x) + x / x_hat - 1,
// and, with G_i the symmetric 4 x 4 matrix with tr(G_i J) = g_i . pi (pseudoInertiaDual()),
//   J_hat_i_dot = -gamma_i^-1 J_hat_i G_i J_hat_i,     x_hat_j_dot = -gamma_j^-1 x_hat_j^2 g_j,
// so that gamma_i dD/dt = -g_i . (pi_hat_i - pi_i): the same cancellation of s^T Y theta_tilde as
// the gradient law's, hence the same V_dot. The flow is the natural gradient of the Riemannian
// metric tr(J^-1 A J^-1 B) (logDetMetric()): theta_hat_dot_i = -gamma_i^-1 metric^-1 g_i.
//
// Sampled update (advance()): the Riemannian exponential map of that metric along the held
// rate,
//   J+ = L exp(-h gamma^-1 L^T G L) L^T,   J = L L^T (Cholesky),      x+ = x exp(-h x g / gamma),
// which equals J - h gamma^-1 J G J + O(h^2) and is positive definite for every step size h and
// every finite G: each pseudo-inertia stays physically consistent by construction, so M_hat
// stays positive definite (Property 1) without an inertia floor. The eigenvalues of the
// exponent are clipped to [-10, 10] (a trust region: J moves by at most a factor e^10 per sample
// along any direction), so that a huge step cannot overflow the floating-point range, and the
// eigenvalues of J+ are kept above 1e-10 times its largest (no real link is that thin), so that
// round-off cannot turn a nearly singular J+ indefinite; inside these bounds the step is the exact
// exponential map.
//
// State z (l): per link the upper triangle of J_hat row by row (J00 J01 J02 J03 J11 J12 J13 J22 J23
// J33), then the E scalars; theta() maps it to the parameters. After construction no call
// allocates; advance() and rate() are noexcept and report through a Status.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "apfc/core/types.hpp"

namespace apfc {

struct NaturalAdaptationParams {
  int links = 0;  // L, bodies with 10 inertial parameters each (first in theta), >= 0
  int extra = 0;  // E, positive scalar parameters after them (friction, armature), >= 0
  // gamma (L + E): weight of each link's divergence, then of each scalar's, > 0. The rate
  // scales as 1 / gamma; gamma has the units of g . theta (power: W s for a tracking signal).
  Vector gamma;
  double composite_gain = 0.0;  // k_e of the prediction-error term, >= 0 [(rad/s)/(N m)]

  // Throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

class NaturalAdaptation {
 public:
  // Validates and sizes the workspace for Y (n x l) and Y_f (n x l), n joints.
  NaturalAdaptation(NaturalAdaptationParams params, int n);

  int numParameters() const { return l_; }
  int stateSize() const { return l_; }
  const NaturalAdaptationParams& params() const { return prm_; }

  // z (l) of theta0 (l). Throws std::invalid_argument when a link's pseudo-inertia is not
  // positive definite or a scalar is not > 0 (the law needs a consistent start).
  void initialState(const VectorCRef& theta0, VectorRef z) const;
  // theta (l) of the state z (l).
  void theta(const VectorCRef& z, VectorRef theta) const noexcept;

  // g (l) of the tracking form, Y^T xb2, and of the composite form (Y, Y_f: n x l; xb2, tau_f:
  // n), at theta_hat = theta(z).
  Status gradient(const VectorCRef& z, const MatrixCRef& Y, const VectorCRef& xb2,
                  VectorRef g) noexcept;
  Status gradient(const VectorCRef& z, const MatrixCRef& Y, const VectorCRef& xb2,
                  const MatrixCRef& Yf, const VectorCRef& tau_f, VectorRef g) noexcept;

  // zdot (l) of the continuous law for the gradient g (l).
  Status rate(const VectorCRef& z, const VectorCRef& g, VectorRef zdot) const noexcept;
  // One sampled step of length h >= 0 along the held gradient g: the exponential map above, in
  // place. On a non-finite input z is left unchanged and NonFinite returned.
  Status advance(double h, VectorRef z, const VectorCRef& g) noexcept;

  // Smallest eigenvalue over the links' pseudo-inertias and the scalars of z (> 0 when
  // consistent).
  double minEigenvalue(const VectorCRef& z) const noexcept;

  // sum_i D(J_i || J_hat_i) + sum_j d(x_j || x_hat_j) (unweighted), for theta, theta_hat (l).
  double divergence(const VectorCRef& theta, const VectorCRef& theta_hat) const;

 private:
  Eigen::Matrix4d linkMatrix(const VectorCRef& z, int i) const noexcept;
  void storeLink(const Eigen::Matrix4d& J, int i, VectorRef z) const noexcept;

  NaturalAdaptationParams prm_;
  int l_;
  Vector theta_;  // theta_hat scratch (l)
  Vector e_;      // prediction error (n)
  Eigen::LLT<Eigen::Matrix4d> llt_;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig_;
};

}  // namespace apfc
