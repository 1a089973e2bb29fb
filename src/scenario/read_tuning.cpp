// controller.tuning and the gains of the paper's law (control/tuning.hpp, docs/tuning.md): with
// tuning auto (the default) the gains a file leaves out are designed from the model, explicit
// gains win, and explicit gains that violate the sampled loop's margin are warned about with the
// margin's number. The design and its margins are recorded as controller.tuning_design (the
// `tuning` block of summary.json).
#include <cmath>
#include <stdexcept>

#include "apfc/estimation/observability_floor.hpp"
#include "apfc/scenario/tuning_problem.hpp"
#include "component_readers.hpp"

namespace apfc {

TuningProblem scenarioTuningProblem(const Scenario& s) {
  TuningProblem p;
  p.model = s.model.get();
  p.constraint = s.constraint.get();
  p.theta_hat0 = s.paper.theta_hat0;
  p.q0 = s.q0;
  p.Ts = s.sim.control_period;
  p.rho = s.paper.rho_f;
  const Vector& theta = s.model->parameters();
  p.param_error = theta.norm() > 0.0 ? (s.paper.theta_hat0 - theta).norm() / theta.norm() : 0.0;
  p.path_dt = 0.01;
  if (s.sim.sensor.q_noise_std > 0.0) p.encoder_noise = s.sim.sensor.q_noise_std;
  auto ref = s.makeMotionReference();
  Reference r(s.model->nq(), s.constraint->dim(), 0);
  for (double t = s.sim.t0; t < s.sim.t0 + s.sim.duration; t += p.path_dt) {
    if (ref->evaluate(t, r) != Status::Ok)
      throw std::invalid_argument("the reference failed at t = " + std::to_string(t) + " s");
    p.path.push_back({r.q, r.qd, r.qdd});
  }
  return p;
}

nlohmann::json forceErrorFloorJson(const Scenario& s) {
  nlohmann::json out = {{"force_error_floor", nullptr},
                        {"force_error_floor_cutoff", nullptr},
                        {"force_error_floor_unidentified", nullptr}};
  try {
    const TuningProblem p = scenarioTuningProblem(s);
    ObservabilityFloorOptions o;
    if (s.sim.sensor.q_noise_std > 0.0) o.encoder_noise = s.sim.sensor.q_noise_std;
    o.Ts = s.sim.control_period;
    o.filter_bandwidth = s.paper.composite.filter_bandwidth;
    const ObservabilityFloor f = observabilityFloor(*s.model, *s.constraint, s.model->parameters(),
                                                    s.paper.theta_hat0, p.path, 0.01, o);
    out = {{"force_error_floor", f.floor},
           {"force_error_floor_cutoff", f.cutoff},
           {"force_error_floor_unidentified", f.unidentified}};
  } catch (const std::exception&) {
    // a reference or model the floor cannot be computed on: left null
  }
  return out;
}

namespace scenario {

namespace {

void recordMatrix(const Reader& rd, const std::string& key, const Matrix& M) {
  std::vector<std::vector<double>> rows(static_cast<size_t>(M.rows()));
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) rows[static_cast<size_t>(i)].push_back(M(i, j));
  rd.record(key, rows);
}

std::vector<double> stdVector(const Vector& v) { return {v.data(), v.data() + v.size()}; }

nlohmann::json marginsJson(const TuningMargins& m) {
  return {{"sampled_loop_bound", m.bound},
          {"sampled_loop_limit", 2.0},
          {"worst_joint", m.joint + 1},
          {"worst_path_sample", m.sample},
          {"joint_radius", stdVector(m.joint_radius)},
          {"condition46", m.condition46},
          {"composite_step_bound", m.composite_bound},
          {"stable", m.stable()}};
}

}  // namespace

void readGains(const Reader& rd, Scenario& sc, const LoadState& ls) {
  PaperControllerParams& p = sc.paper;
  const int n = ls.n, l = ls.l;
  const bool composite =
      p.adaptation == AdaptationLaw::Composite || p.adaptation == AdaptationLaw::NaturalComposite;
  const bool auto_tune = rd.choice("controller.tuning", {"auto", "off"}) == "auto" &&
                         (sc.controller_type == "paper" || sc.controller_type == "adaptive_sensor");
  const bool sampled = sc.sim.mode == SimulationOptions::Mode::Sampled;
  // the designed gains: the keys of the design, those the file gives win
  const std::vector<std::string> keys = {
      "K_v", "P", "eps_min", "Gamma1", "composite.gain", "composite.filter_bandwidth"};
  std::vector<std::string> filled, given;
  for (const auto& k : keys) {
    const bool used = composite || k.rfind("composite.", 0) != 0;
    if (!used) continue;
    (rd.has("controller." + k) ? given : filled).push_back(k);
  }
  const bool design = auto_tune && !filled.empty();
  const bool check = auto_tune && sampled && !given.empty();
  if (!design) filled.clear();
  auto is_filled = [&filled](const char* k) {
    for (const auto& f : filled)
      if (f == k) return true;
    return false;
  };
  TuningProblem problem;
  TuningResult g;
  bool have_problem = false;
  if (design || check) {
    try {
      problem = scenarioTuningProblem(sc);
      have_problem = true;
      if (design) g = designGains(problem);
    } catch (const std::exception& e) {
      // a design that cannot be made fails the load; a check that cannot be made is skipped
      if (design)
        rd.fail("controller.tuning", std::string("cannot design the gains: ") + e.what() +
                                         " (name the gains, or set controller.tuning: off)");
    }
  }
  // each gain: the file's, the design's, or the table's default
  if (is_filled("K_v")) {
    p.K_v = g.K_v;
    recordMatrix(rd, "controller.K_v", p.K_v);
  } else {
    p.K_v = rd.matrix("controller.K_v", n, n);
  }
  if (is_filled("P")) {
    p.P = g.P.asDiagonal();
    recordMatrix(rd, "controller.P", p.P);
  } else {
    p.P = rd.matrix("controller.P", n, n);
  }
  if (is_filled("eps_min")) {
    p.eps_min = g.eps_min;
    rd.record("controller.eps_min", p.eps_min);
  } else {
    p.eps_min = rd.unchecked("controller.eps_min");
  }
  if (is_filled("Gamma1")) {
    p.Gamma1 = g.Gamma1.asDiagonal();
    rd.recordVector("controller.Gamma1", g.Gamma1);
  } else {
    p.Gamma1 = rd.matrix("controller.Gamma1", l, l);
  }
  if (is_filled("composite.gain")) {
    p.composite.gain = g.composite_gain;
    rd.record("controller.composite.gain", p.composite.gain);
  } else {
    p.composite.gain = rd.unchecked("controller.composite.gain");
  }
  if (is_filled("composite.filter_bandwidth")) {
    p.composite.filter_bandwidth = g.filter_bandwidth;
    rd.record("controller.composite.filter_bandwidth", p.composite.filter_bandwidth);
  } else {
    p.composite.filter_bandwidth = rd.unchecked("controller.composite.filter_bandwidth");
  }
  // the composite term's metric: normalised per direction when its gain is designed, the plain
  // term when the file names the gain (its results stay as they were)
  if (composite) {
    const std::string metric =
        rd.has("controller.composite.metric")
            ? rd.choice("controller.composite.metric", {"plain", "least_squares"})
            : (is_filled("composite.gain") ? "least_squares" : "plain");
    rd.record("controller.composite.metric", metric);
    p.composite.least_squares = metric == "least_squares";
    p.composite.forgetting = rd.unchecked("controller.composite.forgetting");
    // the cutoff's schedule: designed with the gains (tuning auto), the file's keys win
    auto cutoff = [&](const char* key, double designed) {
      const std::string k = std::string("controller.composite.") + key;
      if (!design || !p.composite.least_squares || rd.has(k)) return rd.unchecked(k);
      rd.record(k, designed);
      return designed;
    };
    p.composite.cutoff = cutoff("cutoff", g.composite_cutoff);
    p.composite.cutoff_start = cutoff("cutoff_start", g.composite_cutoff_start);
    p.composite.cutoff_time = cutoff("cutoff_time", g.composite_cutoff_time);
    // the normalised prediction error (off unless named: the resolved keys of other files stay)
    if (rd.has("controller.composite.normalisation"))
      p.composite.normalisation = rd.unchecked("controller.composite.normalisation");
    if (rd.has("controller.composite.normalise_record"))
      p.composite.normalise_record = rd.boolean("controller.composite.normalise_record");
    // the term held off during the start's transient (off unless named)
    if (rd.has("controller.composite.gate"))
      p.composite.gate = rd.unchecked("controller.composite.gate");
    if (rd.has("controller.composite.gate_time"))
      p.composite.gate_time = rd.unchecked("controller.composite.gate_time");
    if (rd.has("controller.composite.settle_time"))
      p.composite.settle_time = rd.unchecked("controller.composite.settle_time");
    // the filter's sample period: a multiple of the control period in sampled mode (off unless
    // named; continuous mode takes no sampled steps, so the filter runs undecimated)
    if (rd.has("controller.composite.filter_period")) {
      const double fp = rd.unchecked("controller.composite.filter_period");
      const double k = sampled ? std::round(fp / sc.sim.control_period) : 1.0;
      if (sampled && fp > 0.0 &&
          !(k >= 1.0 && std::abs(k * sc.sim.control_period - fp) <= 1e-9 * fp))
        rd.fail("controller.composite.filter_period",
                "expected 0 or a multiple of the control period");
      p.composite.filter_period = fp;
    }
  }
  if (!have_problem) return;

  // the margins of the gains in effect; a violation of explicit gains is warned about
  nlohmann::json block = {{"mode", "auto"}, {"designed", filled}, {"explicit", given}};
  if (design) {
    block["omega_v"] = g.omega_v;
    block["omega_a"] = g.omega_a;
    block["design_margins"] = marginsJson(g.margins);
  }
  if (p.K_v.allFinite() && p.P.allFinite() && p.Gamma1.allFinite()) {
    try {
      const TuningMargins m =
          checkGains(problem, p.K_v, p.P, p.eps_min, p.Gamma1, composite ? p.composite.gain : 0.0);
      block["margins"] = marginsJson(m);
      if (sampled && !given.empty() && !m.stable()) {
        std::string which;
        for (const auto& k : given) which += (which.empty() ? "" : ", ") + k;
        sc.warnings.push_back(rd.file() + ": controller: the explicit gains (" + which +
                              ") violate the sampled loop's margin: " + m.violation());
      }
    } catch (const std::exception& e) {
      block["margins"] = std::string("not computed: ") + e.what();
    }
  }
  rd.record("controller.tuning_design", block);
}

}  // namespace scenario
}  // namespace apfc
