// controller.*: the name (controller_names.hpp), the paper law's parameters (ranges from
// paperControllerParamSpecs(), checked by PaperControllerParams::violations()) and the baselines'.
#include "apfc/control/natural_adaptation_law.hpp"
#include "apfc/core/matrix_checks.hpp"
#include "apfc/scenario/controller_names.hpp"
#include "component_readers.hpp"

namespace apfc::scenario {

namespace {

std::vector<std::string> registryNames() {
  std::vector<std::string> v;
  for (const auto& c : controllerNameTable()) v.emplace_back(c.name);
  return v;
}

// A symmetric positive (semi)definite dim x dim matrix at key.
Matrix spdMatrix(const Reader& rd, const char* key, int dim, bool semi = false) {
  Matrix A = rd.matrix(key, dim, dim);
  const std::string bad = semi ? checkPsd(A) : checkSpd(A);
  if (!bad.empty()) rd.fail(key, bad);
  return A;
}

// natural.gamma (L + E, or a scalar for all), when given; the law's layout checked here
void readNaturalGamma(const Reader& rd, const RobotModel& model, PaperControllerParams& p) {
  int links = 0, extra = 0;
  try {
    naturalLayout(model, links, extra);
  } catch (const std::exception& e) {
    rd.fail("controller.adaptation", e.what());
  }
  const std::string bad = naturalStartProblem(p.theta_hat0, links, extra);
  if (!bad.empty())
    rd.fail(rd.has("controller.theta_hat0_scale") ? "controller.theta_hat0_scale"
                                                  : "controller.theta_hat0",
            bad);
  p.natural.step =
      parseNaturalStep(rd.choice("controller.natural.step", {"exponential", "retraction"}));
  p.natural.metric_every = static_cast<int>(rd.integer("controller.natural.metric_every"));
  if (!rd.has("controller.natural.gamma")) return;
  const char* key = "controller.natural.gamma";
  if (rd.node(key).IsScalar())
    p.natural_gamma = Vector::Constant(links + extra, rd.toNumber(key, rd.node(key)));
  else
    p.natural_gamma = rd.vector(key, links + extra);
  if (!(p.natural_gamma.array() > 0.0).all()) rd.fail(key, "expected entries > 0");
}

void readPaperParams(const Reader& rd, Scenario& sc, const ControllerName& name,
                     const LoadState& ls) {
  const int n = ls.n, r = ls.r, l = ls.l;
  PaperControllerParams& p = sc.paper;
  p.taylor.p = static_cast<int>(rd.integer("controller.taylor.p"));
  p.taylor.T = rd.number("controller.taylor.T");
  p.taylor.continuity = rd.boolean("controller.taylor.continuity");
  // a Taylor interval shorter than the step the law is evaluated at cannot be resolved
  const SimulationOptions& so = sc.sim;
  const double step = so.mode == SimulationOptions::Mode::Sampled          ? so.control_period
                      : so.integrator.kind == IntegratorOptions::Kind::Rk4 ? so.integrator.dt
                                                                           : so.integrator.dt_max;
  if (p.taylor.T < step)
    rd.fail("controller.taylor.T", "expected an interval >= the step " + fmt(step) +
                                       " s it is evaluated at, got " + fmt(p.taylor.T));
  // gains: shapes by the reader (before allocation), the rest by violations() below
  p.K_f = rd.matrix("controller.K_f", n, n);
  p.Gamma3 = rd.matrix("controller.Gamma3", r * p.taylor.p, r * p.taylor.p);
  p.B = rd.matrix("controller.B", n, n);
  p.rho_f = rd.unchecked("controller.rho_f");
  if (rd.has("controller.lambda_p_bound")) {
    const Vector G = rd.vector("controller.lambda_p_bound", r);
    if (!(G.minCoeff() >= 0.0)) rd.fail("controller.lambda_p_bound", "expected bounds >= 0");
    p.rho_lambda = rhoLambdaFromBound(G, p.taylor.T, p.taylor.p);
    rd.record("controller.rho_lambda", p.rho_lambda);
  } else {
    p.rho_lambda = rd.unchecked("controller.rho_lambda");
  }
  p.eta = rd.unchecked("controller.eta");
  p.k_eps = rd.unchecked("controller.k_eps");
  p.eps0 = rd.unchecked("controller.eps0");
  if (rd.has("controller.theta_hat0") == rd.has("controller.theta_hat0_scale"))
    rd.fail("controller", "expected exactly one of theta_hat0 or theta_hat0_scale");
  if (rd.has("controller.theta_hat0")) {
    p.theta_hat0 = rd.vector("controller.theta_hat0", l);
  } else {
    p.theta_hat0 = rd.number("controller.theta_hat0_scale") * sc.model->parameters();
    rd.recordVector("controller.theta_hat0", p.theta_hat0);
  }
  // the multiplier source and the adaptation law: the name's, unless given
  const std::vector<std::string> sources = {"taylor", "model_multiplier", "momentum_observer",
                                            "blend", "measured"};
  const std::string est =
      rd.has("controller.estimator") ? rd.choice("controller.estimator", sources) : name.estimator;
  p.estimator = parseMultiplierEstimator(est);
  if (sc.controller_type == "adaptive_sensor") {
    // the paper's law with the force sensor's reading in place of W_lambda psi_hat
    if (p.estimator != MultiplierEstimator::Taylor && p.estimator != MultiplierEstimator::Measured)
      sc.warnings.push_back(rd.file() + ": controller.estimator: " + toString(p.estimator) +
                            " replaced by measured (controller.type adaptive_sensor)");
    p.estimator = MultiplierEstimator::Measured;
  }
  rd.record("controller.estimator", toString(p.estimator));
  p.model_multiplier.torque =
      parseMultiplierTorque(rd.choice("controller.model_multiplier.torque", {"current", "held"}));
  p.model_multiplier.time_constant = rd.unchecked("controller.model_multiplier.time_constant");
  p.momentum_observer.gain = rd.unchecked("controller.momentum_observer.gain");
  p.blend.weight = rd.unchecked("controller.blend.weight");
  p.blend.source = parseMultiplierEstimator(
      rd.choice("controller.blend.source", {"model_multiplier", "momentum_observer"}));
  const std::string adapt =
      rd.has("controller.adaptation")
          ? rd.choice("controller.adaptation",
                      {"gradient", "composite", "natural", "natural_composite"})
          : name.adaptation;
  rd.record("controller.adaptation", adapt);
  p.adaptation = parseAdaptationLaw(adapt);
  if (p.adaptation == AdaptationLaw::Natural || p.adaptation == AdaptationLaw::NaturalComposite)
    readNaturalGamma(rd, *sc.model, p);
  // K_v, P, eps_min, Gamma1, composite.*: the file's, else designed (controller.tuning)
  readGains(rd, sc, ls);
  p.inertia_floor = rd.unchecked("controller.inertia_floor");
  if (rd.has("controller.theta_min") != rd.has("controller.theta_max"))
    rd.fail("controller", "expected both theta_min and theta_max, or neither");
  if (rd.has("controller.theta_min")) {
    p.theta_min = rd.vector("controller.theta_min", l);
    p.theta_max = rd.vector("controller.theta_max", l);
  }
  // every violation at once, each on its key's line
  std::vector<std::pair<std::string, std::string>> bad;
  for (const auto& v : p.violations(n, r, l)) {
    const auto colon = v.find(':');
    bad.emplace_back("controller." + v.substr(0, colon), v.substr(colon + 2));
  }
  if (!bad.empty()) rd.failAll(bad);
  // Theorem 1's gain condition: (46) asks K_vm > 1/2 and P_m > 1/2, which is Young's bound on the
  // cross term x1^T x2 of eq. 48; what eq. 48 needs is the quadratic form [[P, -I/2], [-I/2,
  // K_v]] > 0, i.e. K_v - P^-1 / 4 > 0. The check is the latter (a designed K_v = omega_v M_hat(q0)
  // has eigenvalues below 1/2 on a light wrist: it breaks (46) as written and meets eq. 48).
  if (minEigenvalue(p.P) > 0.0 && !(minEigenvalue(p.K_v - 0.25 * p.P.inverse()) > 0.0))
    sc.warnings.push_back(rd.file() +
                          ": controller.K_v: K_v - P^-1/4 is not positive definite, so eq. 48's "
                          "quadratic form is indefinite and Theorem 1's condition (46) fails too");
  if (!(minEigenvalue(p.P) > 0.5))
    sc.warnings.push_back(rd.file() +
                          ": controller.P: smallest eigenvalue <= 1/2 violates "
                          "Theorem 1's condition (46) P_m > 1/2");
}

}  // namespace

void readController(const Reader& rd, Scenario& sc, const LoadState& ls) {
  const int n = ls.n, r = ls.r;
  const std::string type = rd.choice("controller.type", registryNames());
  const ControllerName& name = *findControllerName(type);
  sc.controller_type = name.law;
  rd.record("controller.law", name.law);
  readPaperParams(rd, sc, name, ls);

  // the baselines (docs/baselines.md)
  ReducedStateParams& rs = sc.reduced_state;
  rs.K_p = spdMatrix(rd, "controller.reduced_state.K_p", n);
  rs.K_d = spdMatrix(rd, "controller.reduced_state.K_d", n);
  rs.K_F = spdMatrix(rd, "controller.reduced_state.K_F", r, true);
  rs.theta = sc.model->parameters();
  ImpedanceParams& im = sc.impedance;
  im.K = spdMatrix(rd, "controller.impedance.K", n);
  im.D = spdMatrix(rd, "controller.impedance.D", n);
  im.k_env = rd.number("controller.impedance.k_env");
  im.theta_hat0 = sc.paper.theta_hat0;
}

}  // namespace apfc::scenario
