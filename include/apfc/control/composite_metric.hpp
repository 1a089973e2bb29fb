// The least-squares metric of the composite prediction-error term (docs/tuning.md, "The composite
// term normalised per direction"): Slotine and Li's composite adaptation with a time-varying gain
// (Slotine and Li 1989; Slotine and Li, "Applied Nonlinear Control", 1991, sec. 8.8), with the
// gain's inverse a forgetting average of the Gram matrix plus a floor (bounded-gain forgetting).
//
// The plain composite term moves theta_hat by -k_e D^-1 Y_f^T e (D = Gamma1, or the natural law's
// metric), so the parameter error along a direction v decays at k_e v^T Y_f^T Y_f v / v^T D v: the
// design puts the strongest direction at omega_a and every other one (sigma_i / sigma_max)^2
// slower. This term instead uses
//   theta_hat_dot = ... - omega_a P Y_f^T e,      P^-1 = G_bar + rho D_e,     D_e = omega_a D / k_e,
//   G_bar = (R + w_0 D_e) / (w + w_0),   R = int e^(-beta (t - s)) Y_f^T Y_f ds,
//   w = int e^(-beta (t - s)) ds,        w_0 = e^(-beta (t - t0)) / omega_a
// (units: D_e scales the plain law so that its strongest direction has G_bar = D_e). Along a
// generalised eigendirection of (G_bar, D_e) with eigenvalue sigma^2 the error decays at
// omega_a sigma^2 / (sigma^2 + rho): omega_a for every direction with sigma^2 >> rho, whatever
// its size against the strongest one, and rho the cutoff below which a direction stays at the
// plain law's pace (1 / rho times faster than the plain law). The start term w_0 D_e (one filter
// time constant of the plain law's metric, forgotten with the data) makes the first samples the
// plain law. P is bounded: rho D_e <= P^-1 <= (lambda_max(G_bar) + rho) D_e.
//
// The cutoff's start-up schedule (docs/tuning-history.md, "The cutoff's schedule"): with a
// time T > 0,
//   rho(t) = rho_f + (rho_0 - rho_f) e^(-(t - t0) / T),
// so that the start's tracking transient, which excites directions the record has not seen yet,
// meets P <= D_e^-1 / rho_0 along them, and the slow weak directions the small final cutoff rho_f
// once the record has seen the motion. T = 0: the constant rho_f.
//
// The settle time T_s (composite_gate.hpp, form c2): with T_s > 0 the start term is
//   w_0 = (1 / omega_a + T_s) e^(-(t - t0) / T_s),
// so the metric stays near the plain law's over the start's transient. T_s = 0: main's w_0.
//
// Cost: R is updated on a 10 ms grid of the evaluations (a rank-n update, O(n l^2)) and P^-1
// factorised there (O(l^3 / 3), one Cholesky of l x l), so the sample that records costs that once
// in ten; every sample applies P by the factor's two triangular solves (O(l^2), on the columns of
// the factor and of its transpose with the pivots' reciprocals kept: control/lower_cholesky.hpp),
// P itself is never formed. Real-time safe after construction; a factorisation that fails keeps
// the last P.
#pragma once

#include <Eigen/Cholesky>

#include "apfc/core/types.hpp"

namespace apfc {

class CompositeMetric {
 public:
  // l parameters, rate omega_a [1/s] > 0, forgetting beta [1/s] >= 0, final cutoff rho_f > 0,
  // start cutoff rho_0 > 0 and its time constant T [s] >= 0 (0: the constant rho_f), settle
  // time T_s [s] >= 0 of the start term (0: forgotten at omega_a).
  CompositeMetric(int l, double rate, double forgetting, double cutoff, double cutoff_start = 0.0,
                  double cutoff_time = 0.0, double settle_time = 0.0);

  double rate() const { return rate_; }
  // The cutoff the next refresh uses (rho(t) at the last record).
  double cutoff() const { return rho_; }
  // An empty record at t0 (P = D_e^-1 / (1 + rho) at the first refresh).
  void reset(double t0) noexcept;
  // Whether the record grid has a step due at t (then call record()).
  bool due(double t) const noexcept { return t >= t_next_; }
  // R and w advanced to t with Y_f (n x l) over one grid step; weight scales Y_f^T Y_f's share
  // (1 / m^2 of a normalised record, prediction_normalisation.hpp; 1: the unweighted record).
  void record(double t, const MatrixCRef& Yf, double weight = 1.0) noexcept;
  // P^-1 = G_bar + rho D_e from the plain law's metric D_e (l x l, symmetric positive definite)
  // and factorised; false (P kept) when that is not positive definite.
  bool refresh(const MatrixCRef& De) noexcept;
  // v <- omega_a P v (v: l). Before the first refresh, v <- omega_a D_e^-1 v is not known: v is
  // left unchanged and false returned.
  bool apply(VectorRef v) noexcept;
  // tr(Y_f P Y_f^T) = |L^-1 Y_f^T|_F^2 with the current factor (0 before the first refresh);
  // work: l x n scratch.
  double weightedSquare(const MatrixCRef& Yf, MatrixRef work) const noexcept;

  // The current P^-1 (l x l) and its factor's state, for tests.
  const Matrix& inverseGain() const { return A_; }
  bool ready() const { return have_; }

 private:
  int l_;
  double rate_, beta_, rho_f_, rho0_, T_rho_, rho_, settle_;
  double t0_ = 0.0, t_next_ = 0.0, w_ = 0.0, w0_ = 0.0;
  Matrix R_, A_;         // forgetting Gram record, P^-1 (lower triangle)
  Vector pv_;            // P v (l)
  Matrix L_[2], Lt_[2];  // two factors of P^-1 (lower triangles) and their transposes
  Vector pivot_inv_[2];  // 1 / L_ii of each factor
  int cur_ = 0;
  bool have_ = false;
};

}  // namespace apfc
