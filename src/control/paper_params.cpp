#include "apfc/control/paper_params.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "apfc/core/default_text.hpp"
#include "apfc/core/matrix_checks.hpp"

namespace apfc {

const std::vector<ParamSpec>& paperControllerParamSpecs() {
  static const PaperControllerParams d;  // the defaults, written once: in the struct
  static const std::vector<ParamSpec> specs = {
      {"tuning", "string", "auto", "", "auto, off",
       "auto: the gains a file leaves out (K_v, P, eps_min, Gamma1, and composite.gain and "
       "composite.filter_bandwidth for a composite law) are designed from the model "
       "(docs/tuning.md) for the paper-law controllers, and explicit gains that violate the "
       "sampled loop's margin are warned about; off: the defaults listed here."},
      {"K_v", "matrix", "30", "", "SPD",
       "Velocity-error gain K_v (n x n); eq. 46 wants its smallest eigenvalue > 1/2. Scalar, "
       "diagonal list or full rows."},
      {"P", "matrix", "3", "", "SPD",
       "Position-error gain P in xb2 (n x n); eq. 46 wants its smallest eigenvalue > 1/2."},
      {"K_f", "matrix", "1", "", "SPD, diagonal", "Force gain K_f (n x n), selective (eq. 20)."},
      {"Gamma1", "matrix", "10", "", "SPD",
       "Parameter adaptation gain Gamma1 (l x l); the law uses Gamma1^-1 (eq. 31)."},
      {"Gamma3", "matrix", "10", "", "SPD",
       "Taylor-coefficient adaptation gain Gamma3 (r p x r p); the law uses Gamma3^-1 (eq. 33)."},
      {"B", "matrix", "1", "", "cond <= 1e12",
       "Input matrix B of tau = B Gamma (n x n), nonsingular (identity in the paper)."},
      {"rho_f", "number", defaultText(d.rho_f), "N m", ">= 0", "rho_f of eq. 34 and 42-44."},
      {"rho_lambda", "number", defaultText(d.rho_lambda), "N", ">= 0",
       "Bound of the Taylor remainder (eq. 13-14). Ignored when lambda_p_bound is given."},
      {"lambda_p_bound", "vector", "", "N/s^p", ">= 0",
       "Bounds G_k on |lambda_k^(p)| (r); if given, rho_lambda comes from eq. 14 with m = 1."},
      {"eta", "number", defaultText(d.eta), "N m", ">= 0", "Disturbance bound eta of eq. 16."},
      {"k_eps", "number", defaultText(d.k_eps), "s", "> 0", "k_eps of eq. 35."},
      {"eps0", "number", defaultText(d.eps0), "", "> 0", "eps(0) of eq. 35."},
      {"eps_min", "number", defaultText(d.eps_min), "", ">= 0", "Floor of eps (0: the paper)."},
      {"theta_hat0", "vector", "", "", "",
       "Initial parameter estimate (l). Give this or theta_hat0_scale."},
      {"theta_hat0_scale", "number", "", "", "> 0",
       "Initial estimate as a multiple of the true parameters (e.g. 0.8: every one 20% low)."},
      {"estimator", "string", "(from controller.type)", "", "",
       "Multiplier estimate in eq. 30: taylor (the paper, eq. 33), model_multiplier, "
       "momentum_observer, blend (docs/sensorless.md), or measured (a force sensor's reading, "
       "see force_sensor). Overrides what a registry name in controller.type sets."},
      {"model_multiplier.torque", "string", "current", "", "",
       "model_multiplier: the torque it uses, current (this evaluation, algebraic loop solved in "
       "closed form) or held (the previous sample's, sampled mode)."},
      {"model_multiplier.time_constant", "number", defaultText(d.model_multiplier.time_constant),
       "s", ">= 0", "model_multiplier: first-order filter time constant (0: no filter)."},
      {"momentum_observer.gain", "number", defaultText(d.momentum_observer.gain), "1/s", "> 0",
       "momentum_observer: observer gain K_O (first-order lag 1 / K_O)."},
      {"blend.weight", "number", defaultText(d.blend.weight), "", "[0, 1]",
       "blend: w in lambda_hat = (1 - w) taylor + w observable."},
      {"blend.source", "string", "model_multiplier", "", "",
       "blend: the observable estimate, model_multiplier or momentum_observer."},
      {"adaptation", "string", "(from controller.type)", "", "",
       "Parameter law: gradient (eq. 31, the paper), composite (tracking + tangent-space "
       "prediction error, docs/sensorless.md), natural or natural_composite (the log-det law on "
       "the links' pseudo-inertias, physically consistent at every step; needs "
       "robot.parameterization: full). Overrides what a registry name sets."},
      {"composite.gain", "number", defaultText(d.composite.gain), "(rad/s)/(N m)", ">= 0",
       "composite: prediction-error weight k_e."},
      {"composite.filter_bandwidth", "number", defaultText(d.composite.filter_bandwidth), "1/s",
       "> 0", "composite: bandwidth of the torque/regressor filter."},
      {"composite.filter_period", "number", defaultText(d.composite.filter_period), "s", "[0, 1e3]",
       "composite, sampled mode: the filter's sample period, a multiple k of the control period "
       "(0: the control period); its inputs taken every k-th sample, Y_f and tau_f held between "
       "(docs/performance.md, eleventh round)."},
      {"composite.metric", "string", "(least_squares when composite.gain is designed, else plain)",
       "", "plain, least_squares",
       "composite: the prediction-error term's metric; least_squares normalises it per direction "
       "(P^-1 a forgetting average of Y_f^T Y_f, docs/tuning.md) so that every direction above "
       "composite.cutoff converges at composite.filter_bandwidth."},
      {"composite.forgetting", "number", defaultText(d.composite.forgetting), "1/s", "[0, 1e3]",
       "composite, least_squares: forgetting rate of the Gram average (0: since the start)."},
      {"composite.cutoff", "number", defaultText(d.composite.cutoff), "", "(0, 1e6]",
       "composite, least_squares: the relative eigenvalue below which a direction keeps the "
       "plain law's pace (the schedule's final value when composite.cutoff_time > 0)."},
      {"composite.cutoff_start", "number", defaultText(d.composite.cutoff_start), "", "(0, 1e6]",
       "composite, least_squares: the cutoff at the start, decaying to composite.cutoff."},
      {"composite.cutoff_time", "number", defaultText(d.composite.cutoff_time), "s", "[0, 1e6]",
       "composite, least_squares: time constant of the cutoff's schedule (0: constant)."},
      {"composite.normalisation", "number", defaultText(d.composite.normalisation), "", "[0, 1e6]",
       "composite, least_squares: gain gamma_n of the normalised prediction error e / (1 + "
       "gamma_n tr(Y_f P Y_f^T)) (0: off; docs/tuning.md)."},
      {"composite.normalise_record", "bool", "false", "", "",
       "composite, least_squares, normalisation > 0: the record takes Y_f^T Y_f / m^2 too."},
      {"composite.gate", "number", defaultText(d.composite.gate), "rad/s", "[0, 1e6]",
       "composite, least_squares: scale s_0 of the tracking-error gate 1 / (1 + (|x_b2| / "
       "s_0)^2) on the record and the term (0: off; docs/tuning.md)."},
      {"composite.gate_time", "number", defaultText(d.composite.gate_time), "s", "[0, 1e6]",
       "composite, gate > 0: the gate acts up to this time, tapers to 1 by twice it, then 1 "
       "(0: the whole run; docs/tuning.md)."},
      {"composite.settle_time", "number", defaultText(d.composite.settle_time), "s", "[0, 1e6]",
       "composite, least_squares: the metric's start term forgotten over this time instead of "
       "1 / filter_bandwidth (0: off; docs/tuning.md)."},
      {"natural.gamma", "vector", "(from Gamma1)", "", "> 0",
       "natural: weight of each link's divergence, then of each extra parameter (L + E; a "
       "scalar: all); default Gamma1_mm theta_hat0_m^2 per link (its mass entry)."},
      {"natural.step", "string", "exponential", "", "exponential, retraction",
       "natural: each link's sampled step, the exponential map of the log-det metric or its "
       "second-order retraction J/2 + K J^-1 K/2, K = J + h J_dot (positive definite at any "
       "step, the exponential's to O(h^3); docs/tuning.md)."},
      {"natural.metric_every", "integer", "1", "", "1..1000",
       "natural_composite, least_squares: the plain law's metric D_e formed on every this many "
       "refreshes of the composite metric (1: every refresh)."},
      {"theta_min", "vector", "", "", "", "Lower bounds of theta_hat (l), with theta_max."},
      {"theta_max", "vector", "", "", "", "Upper bounds of theta_hat (l), with theta_min."},
      {"inertia_floor", "number", defaultText(d.inertia_floor), "kg m^2", ">= 0",
       "Floor delta of lambda_min(M(theta_hat, q)) (0: off): the adaptation is projected so "
       "that the estimated inertia stays positive definite (docs/sensorless.md)."},
      {"taylor.p", "integer", defaultText(d.taylor.p), "", "1..16",
       "Taylor terms per multiplier (section II); Gamma3 is r p x r p."},
      {"taylor.T", "number", defaultText(d.taylor.T), "s", "(0, 1e6]",
       "Taylor interval length T; at least the integration step (or the control period)."},
      {"taylor.continuity", "bool", "false", "", "",
       "false: each interval's coefficients start at 0 (the paper); true: from the previous "
       "interval's polynomial re-expanded at t_j."},
  };
  return specs;
}

namespace {

// Adds "name: what" when what is not empty.
void note(std::vector<std::string>& out, const char* name, const std::string& what) {
  if (!what.empty()) out.push_back(std::string(name) + ": " + what);
}

void noteRange(std::vector<std::string>& out, const char* name, double v) {
  const ParamSpec* s = findSpec(paperControllerParamSpecs(), name);
  note(out, name, checkRange(*s, v));
}

void noteSpd(std::vector<std::string>& out, const char* name, const Matrix& A, int dim) {
  std::string what = checkSize(A, dim, dim);
  if (what.empty()) what = checkSpd(A);
  note(out, name, what);
}

}  // namespace

std::vector<std::string> PaperControllerParams::violations(int n, int r, int l) const {
  std::vector<std::string> bad;
  noteSpd(bad, "K_v", K_v, n);
  noteSpd(bad, "P", P, n);
  noteSpd(bad, "K_f", K_f, n);
  if (K_f.rows() == n && K_f.cols() == n && !K_f.isDiagonal(0.0))
    note(bad, "K_f", "expected a diagonal matrix (eq. 20)");
  noteSpd(bad, "Gamma1", Gamma1, l);
  noteRange(bad, "taylor.p", taylor.p);
  noteRange(bad, "taylor.T", taylor.T);
  if (taylor.p >= 1) noteSpd(bad, "Gamma3", Gamma3, r * taylor.p);
  {
    std::string what = checkSize(B, n, n);
    if (what.empty()) what = checkWellConditioned(B);
    note(bad, "B", what);
  }
  noteRange(bad, "rho_lambda", rho_lambda);
  noteRange(bad, "rho_f", rho_f);
  noteRange(bad, "eta", eta);
  noteRange(bad, "eps_min", eps_min);
  noteRange(bad, "k_eps", k_eps);
  noteRange(bad, "eps0", eps0);
  if (theta_hat0.size() != l)
    note(bad, "theta_hat0", "expected " + std::to_string(l) + " entries");
  else if (!theta_hat0.allFinite())
    note(bad, "theta_hat0", "non-finite entry");

  // sensorless extensions
  if (estimator == MultiplierEstimator::Blend) {
    noteRange(bad, "blend.weight", blend.weight);
    if (blend.source != MultiplierEstimator::ModelMultiplier &&
        blend.source != MultiplierEstimator::MomentumObserver)
      note(bad, "blend.source", "expected model_multiplier or momentum_observer");
  }
  noteRange(bad, "model_multiplier.time_constant", model_multiplier.time_constant);
  const bool mm_used = estimator == MultiplierEstimator::ModelMultiplier ||
                       (estimator == MultiplierEstimator::Blend &&
                        blend.source == MultiplierEstimator::ModelMultiplier);
  if (mm_used && model_multiplier.torque == MultiplierTorque::Held &&
      model_multiplier.time_constant == 0.0 && K_f.size() > 0) {
    // one-sample loop lambda_k = lambda0 - w K_f lambda_{k-1}: needs w max(K_f) < 1
    const double w = estimator == MultiplierEstimator::Blend ? blend.weight : 1.0;
    if (w * K_f.diagonal().maxCoeff() >= 1.0)
      note(bad, "model_multiplier.torque",
           "held without a filter closes the one-sample loop lambda_k = lambda0 - w K_f "
           "lambda_(k-1), unstable for w max(K_f) >= 1; set model_multiplier.time_constant > 0");
  }
  noteRange(bad, "momentum_observer.gain", momentum_observer.gain);
  noteRange(bad, "composite.gain", composite.gain);
  noteRange(bad, "composite.filter_bandwidth", composite.filter_bandwidth);
  noteRange(bad, "composite.filter_period", composite.filter_period);
  noteRange(bad, "composite.forgetting", composite.forgetting);
  noteRange(bad, "composite.cutoff", composite.cutoff);
  noteRange(bad, "composite.cutoff_start", composite.cutoff_start);
  noteRange(bad, "composite.cutoff_time", composite.cutoff_time);
  noteRange(bad, "composite.normalisation", composite.normalisation);
  noteRange(bad, "composite.gate", composite.gate);
  noteRange(bad, "composite.settle_time", composite.settle_time);
  noteRange(bad, "natural.metric_every", natural.metric_every);
  noteRange(bad, "composite.gate_time", composite.gate_time);
  noteRange(bad, "inertia_floor", inertia_floor);
  if (theta_min.size() != 0 || theta_max.size() != 0) {
    if (theta_min.size() != l) note(bad, "theta_min", "expected " + std::to_string(l) + " entries");
    if (theta_max.size() != l) note(bad, "theta_max", "expected " + std::to_string(l) + " entries");
    if (theta_min.size() == l && theta_max.size() == l) {
      if (!theta_min.allFinite() || !theta_max.allFinite())
        note(bad, "theta_min", "non-finite entry in theta_min or theta_max");
      else if ((theta_min.array() > theta_max.array()).any())
        note(bad, "theta_min", "expected theta_min <= theta_max");
      else if (theta_hat0.size() == l && ((theta_hat0.array() < theta_min.array()).any() ||
                                          (theta_hat0.array() > theta_max.array()).any()))
        note(bad, "theta_hat0", "expected inside [theta_min, theta_max]");
    }
    if (Gamma1.size() > 0 && !Gamma1.isDiagonal(0.0))
      note(bad, "Gamma1", "parameter bounds need a diagonal matrix");
  }
  return bad;
}

void PaperControllerParams::validate(int n, int r, int l) const {
  const auto bad = violations(n, r, l);
  if (bad.empty()) return;
  std::string msg;
  for (const auto& b : bad) msg += (msg.empty() ? "" : "; ") + b;
  throw std::invalid_argument(msg);
}

double rhoLambdaFromBound(const Vector& bound, double T, int p) {
  double fact = 1.0;
  for (int k = 2; k <= p - 1; ++k) fact *= k;
  return bound.sum() * std::pow(T, p - 1) / fact;
}

}  // namespace apfc
