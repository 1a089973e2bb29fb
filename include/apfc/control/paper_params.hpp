// Parameters of the paper's controller (eq. 24-35) and of its sensorless extensions
// (docs/sensorless.md), with their validation. The law itself: paper_controller.hpp.
#pragma once

#include <string>
#include <vector>

#include "apfc/control/adaptation.hpp"
#include "apfc/control/natural_law_options.hpp"
#include "apfc/core/parameter.hpp"
#include "apfc/core/types.hpp"
#include "apfc/estimation/model_multiplier.hpp"
#include "apfc/estimation/momentum_observer.hpp"
#include "apfc/estimation/multiplier_estimator.hpp"
#include "apfc/estimation/taylor_estimator.hpp"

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

  // ---- sensorless extensions (docs/sensorless.md); the defaults are the paper's law
  // Multiplier estimate used in eq. 30: taylor | model_multiplier | momentum_observer | blend |
  // measured (a force sensor's reading).
  MultiplierEstimator estimator = MultiplierEstimator::Taylor;
  // Model multiplier: torque current | held; filter time constant [s], >= 0.
  ModelMultiplierParams model_multiplier;
  // Momentum observer: gain K_O [1/s], > 0.
  MomentumObserverParams momentum_observer;
  struct Blend {
    // w in lambda_hat = (1 - w) taylor + w observable, dimensionless, in [0, 1] (blend.weight).
    double weight = 0.5;
    // The observable estimate: model_multiplier or momentum_observer (blend.source).
    MultiplierEstimator source = MultiplierEstimator::ModelMultiplier;
  } blend;
  // Parameter adaptation: gradient (eq. 31) | composite | natural | natural_composite.
  AdaptationLaw adaptation = AdaptationLaw::Gradient;
  // Composite law: prediction-error weight k_e [(rad/s)/(N m)], >= 0; filter bandwidth [1/s], > 0.
  CompositeAdaptationParams composite;
  // Natural law: weight gamma of each link's log-det divergence, then of each extra parameter
  // (L + E, > 0), or empty: from Gamma1 (naturalGammaFromGamma1, natural_adaptation_law.hpp).
  Vector natural_gamma;
  // Natural law: its per-link step and D_e's grid (natural.step, natural.metric_every).
  NaturalLawOptions natural;
  // Box for theta_hat (l each, theta_min <= theta_hat0 <= theta_max), or both empty: no bounds.
  // Bounds need a diagonal Gamma1 (the projection is coordinate-wise).
  Vector theta_min, theta_max;
  // Floor delta of the smallest eigenvalue of M(theta_hat, q) [kg m^2], finite, >= 0; 0: off.
  // At lambda_min(M_hat(q)) <= delta the rate along Gamma1^-1 d lambda_min / d theta is raised
  // so that the adaptation no longer lowers lambda_min and restores the floor at 100 1/s
  // (projection onto the convex set {theta: lambda_min(M(theta, q)) >= delta}, which holds the
  // truth when delta is below the plant's smallest inertia eigenvalue along the motion): the
  // model multiplier and the observer then never meet an indefinite M_hat (docs/sensorless.md).
  double inertia_floor = 0.0;

  // Every field out of range or mis-sized, one "key: what was expected" per entry (keys as in
  // paperControllerParamSpecs()); empty: valid. The ranges are the table's.
  std::vector<std::string> violations(int n, int r, int l) const;
  // Throws std::invalid_argument listing every violation ("; "-separated).
  void validate(int n, int r, int l) const;
};

// The parameters' declaration: name (the scenario key under controller.), type, unit, default,
// range and doc line. validate(), the scenario loader and docs/scenario-reference.md use it.
const std::vector<ParamSpec>& paperControllerParamSpecs();

// rho_lambda from eq. 14 with m = 1 (only the active interval's remainder enters, see
// docs/paper-notes.md): rho_lambda = sum_k T^(p-1) / (p-1)! G_k for bounds |lambda_k^(p)| <= G_k.
double rhoLambdaFromBound(const Vector& lambda_p_bound, double T, int p);

}  // namespace apfc
