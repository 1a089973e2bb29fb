// Gains of the paper's law (eq. 30-35) and of its adaptation designed from the model, the start
// and the reference path, with the sampled loop's stability margins (docs/tuning.md has the
// derivation). A pure function of its inputs: no loader, no I/O.
//
// Discrete-time model. The controller samples the state every T_s, computes the torque from that
// sample and holds it over [k T_s, (k + 1) T_s) (zero-order hold, no computation delay). With the
// model's terms cancelled, the velocity error xb2 = qd - qd_d + P (q - q_d) then obeys
//   xb2_{k+1} = (I - T_s M^-1 K_eff) xb2_k,    K_eff = K_v + (rho^2 / eps^2) I
// (eq. 32's robust term near xb2 = 0 acts as the damping rho^2 / eps^2), stable iff
//   b = T_s lambda_max(M^-1 K_eff) < 2.
// The estimate M_hat replaces M; a relative inertia error delta (the scenario's initial parameter
// error) scales the true eigenvalues by at most 1 + delta, so the margin reported is
//   bound = (1 + delta) max over the path of T_s lambda_max(M_hat^-1 K_eff),  stable < 2.
// Per joint i the exact zero-order-hold model of the error e = q_i - q_d,i (inertia m = M_hat_ii(q0),
// gain k = K_v,ii + rho^2 / eps^2, p = P_ii) with state (e, e_dot) and
//   a_k = -p e_dot_k - (k / m) (e_dot_k + p e_k),   e_{k+1} = e_k + T_s e_dot_k + T_s^2 a_k / 2,
//   e_dot_{k+1} = e_dot_k + T_s a_k
// gives a 2 x 2 matrix whose spectral radius < 1 is reported per joint.
#pragma once

#include <string>
#include <vector>

#include "apfc/constraint/constraint.hpp"
#include "apfc/core/types.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

// One point of the reference: q_d, qd_d, qdd_d (n each).
struct PathSample {
  Vector q, qd, qdd;
};

struct TuningProblem {
  const RobotModel* model = nullptr;                // structure; evaluated at theta_hat0
  const HolonomicConstraint* constraint = nullptr;  // for the tangent-space regressor
  Vector theta_hat0;                                // initial estimate (l)
  Vector q0;                                        // start (n)
  std::vector<PathSample> path;                     // reference samples (>= 1)
  double Ts = 1e-3;                                 // control period [s], > 0
  double rho = 1.0;             // norm of the robust term rho of eq. 32 [N m], > 0
  double param_error = 0.2;     // relative parameter (inertia) error delta of the start, >= 0
  double path_dt = 0.01;        // spacing of the path samples [s] (the run: path.size() path_dt)
  double encoder_noise = 1e-6;  // sigma_q [rad], >= 0 (the observability floor's)
};

struct TuningOptions {
  double bandwidth_max = 60.0;    // cap of the velocity loop's bandwidth omega_v [rad/s], > 0
  double loop_budget = 1.0;       // target bound (of the limit 2) for K_eff, in (0, 2)
  double p_ratio = 0.25;          // P = p_ratio omega_v (xb1 pole 4x slower), > 0
  double adaptation_ratio = 0.1;  // omega_a / omega_v without weight (docs/tuning.md), > 0
  double adaptation_ratio_gravity = 0.5;  // omega_a / omega_v when the weight dominates, > 0
  double floor_fraction = 0.1;  // parameter scale floor within its kind and link, in (0, 1]
  double torque_floor = 1e-3;   // relative torque resolution for the scale floor, > 0
  // The least-squares metric's cutoff schedule rho_f + (rho_0 - rho_f) e^(-t / T), T a fraction of
  // the reference's period (its first return; the path's length without one). Designed constant
  // (rho_0 = rho_f, T = 0): on the 50 arms no schedule measured removed a miss without adding one
  // (docs/tuning.md, "The cutoff's schedule"; 1e-3 -> 1e-4 over a quarter period: 28 off, 16, 37,
  // 47 on pass, 42 and 48 on fail).
  double cutoff_final = 1e-3;            // rho_f, > 0
  double cutoff_start = 1e-3;            // rho_0, > 0
  double cutoff_period_fraction = 0.25;  // T over the reference's period, > 0
};

// The sampled loop's margins of a set of gains.
struct TuningMargins {
  double bound = 0.0;            // (1 + delta) max_path T_s lambda_max(M_hat^-1 K_eff); stable < 2
  int joint = -1;                // joint with the largest entry of the worst eigenvector (0-based)
  int sample = -1;               // path sample where bound is reached
  Vector joint_radius;           // per joint: spectral radius of the 2 x 2 model; stable < 1
  double condition46 = 0.0;      // lambda_min(K_v - P^-1 / 4) (Theorem 1's (46)); needs > 0
  double composite_bound = 0.0;  // T_s k_e max_path lambda_max(Gamma1^-1 Y_t^T Y_t); stable < 2
  bool stable() const { return bound < 2.0 && condition46 > 0.0 && composite_bound < 2.0; }
  // One line naming the violated margin and its number, empty when stable.
  std::string violation() const;
};

struct TuningResult {
  double omega_v = 0.0;           // velocity-loop bandwidth [rad/s]
  double omega_a = 0.0;           // adaptation frequency [rad/s]
  Matrix K_v;                     // K_v (n x n, symmetric) [N m s/rad]
  Vector P;                       // diagonal of P (n) [1/s]
  double eps_min = 0.0;           // floor of eps (eq. 35)
  Vector Gamma1;                  // diagonal of Gamma1 (l)
  Vector scale;                   // the parameter scales s_j behind Gamma1 (l)
  double composite_gain = 0.0;    // k_e
  double filter_bandwidth = 0.0;  // lambda_f [1/s]
  // The least-squares metric's cutoff derived as the observability floor's (docs/tuning.md,
  // "The metric's cutoff"): sigma_c^2 / (T Lambda_t), sigma_c = sigma_tau sqrt(T_s) / delta.
  // Reported, not used: the metric's cutoff is the schedule below.
  double cutoff_noise = 0.0;
  double composite_cutoff = 0.0;             // the metric's final cutoff rho_f (composite.cutoff)
  double composite_cutoff_start = 0.0;       // its start rho_0 (composite.cutoff_start)
  double composite_cutoff_time = 0.0;        // its time constant T [s] (composite.cutoff_time)
  double composite_cutoff_excitation = 0.0;  // the per-direction threshold (cutoff_excitation)
  double composite_forgetting = 0.0;    // its forgetting rate beta [1/s] (composite.forgetting)
  bool composite_least_squares = true;  // the metric: least_squares (designed) or plain
  TuningMargins margins;
};

// Designs the gains (docs/tuning.md). Throws std::invalid_argument on bad input or when M_hat is
// not positive definite somewhere on the path.
TuningResult designGains(const TuningProblem& problem, const TuningOptions& options = {});

// The margins of explicit gains: K_v, P (n x n), eps_min (> 0 or 0: no robust-term damping is
// counted), Gamma1 (l x l, SPD) and k_e. Throws std::invalid_argument on bad input.
TuningMargins checkGains(const TuningProblem& problem, const MatrixCRef& K_v, const MatrixCRef& P,
                         double eps_min, const MatrixCRef& Gamma1, double composite_gain);

}  // namespace apfc
