#include "apfc/study/study.hpp"

#include <cstdio>
#include <functional>
#include <map>

#include "apfc/study/controller_registry.hpp"

namespace apfc::study {

namespace {

using Overrides = std::vector<std::string>;

// One grid point before it is crossed with the controllers.
struct Point {
  std::string tag;  // its part of the case id
  std::vector<std::pair<std::string, std::string>> params;
  Overrides overrides;
};

struct Definition {
  const char* name;
  const char* title;
  const char* question;
  std::vector<std::string> default_controllers;
  std::vector<std::string> params;  // after "controller"
  std::vector<MetricColumn> metrics;
  FigureSpec figure;
  std::function<std::vector<Point>()> grid;
};

// the metric columns shared by the studies (keys of summary.json "metrics")
const MetricColumn kPosMax{"max_q_error_after_transient", "max |q - q_d| [rad]"};
const MetricColumn kPosRms{"rms_q_error_after_transient", "RMS |q - q_d| [rad]"};
const MetricColumn kForceMax{"max_lambda_minus_lambda_d_after_transient",
                             "max |lambda - lambda_d| [N]"};
const MetricColumn kForceRms{"rms_lambda_minus_lambda_d_after_transient",
                             "RMS |lambda - lambda_d| [N]"};
const MetricColumn kEstMax{"max_lambda_minus_lambda_hat_after_transient",
                           "max |lambda - lambda_hat| [N]"};
const MetricColumn kEstRms{"rms_lambda_minus_lambda_hat_after_transient",
                           "RMS |lambda - lambda_hat| [N]"};
const MetricColumn kTauTv{"tau_total_variation_per_s", "TV(tau)/s [N m/s]"};
const MetricColumn kTauMax{"max_abs_tau", "peak |tau_i| [N m]"};
const MetricColumn kTheta{"final_theta_hat", "final theta_hat"};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

const std::vector<Definition>& definitions() {
  static const std::vector<Definition> defs = {
      {"kf",
       "Force gain K_f and the force tracking bound (Remark 2)",
       "Remark 2: a proper choice of K_f decreases the bound of the force tracking error. The "
       "force error max |lambda - lambda_d| after the transient is measured for K_f = k I over "
       "k in {0.25 ... 20}, for each multiplier estimator.",
       {"paper", "paper_model_multiplier", "paper_momentum_observer"},
       {"K_f"},
       {kForceMax, kForceRms, kEstMax, kEstRms, kPosMax, kTauTv},
       {"K_f", "controller", {kForceMax.key, kEstMax.key}, true, true, false},
       [] {
         std::vector<Point> g;
         for (double k : {0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0})
           g.push_back({"Kf" + num(k), {{"K_f", num(k)}}, {"controller.K_f=" + num(k)}});
         return g;
       }},
      {"taylor",
       "Taylor order p and interval T of the multiplier estimate",
       "Section II: lambda is expanded in p Taylor terms over intervals of length T. The "
       "estimation error |lambda - lambda_hat| and the torque chattering (total variation of tau "
       "per second) are measured over p in {1, 2, 3, 4} and T in {0.05 ... 0.8} s.",
       {"paper"},
       {"p", "T"},
       {kEstMax, kEstRms, kForceMax, kPosMax, kTauTv},
       {"T", "p", {kEstRms.key, kTauTv.key}, true, true, false},
       [] {
         std::vector<Point> g;
         for (int p : {1, 2, 3, 4})
           for (double T : {0.05, 0.1, 0.2, 0.4, 0.8})
             g.push_back(
                 {"p" + std::to_string(p) + "_T" + num(T),
                  {{"p", std::to_string(p)}, {"T", num(T)}},
                  {"controller.taylor.p=" + std::to_string(p), "controller.taylor.T=" + num(T)}});
         return g;
       }},
      {"mismatch",
       "Initial parameter error",
       "The adaptation starts from theta_hat(0) = (1 + e) theta_true (controller.theta_hat0_scale) "
       "for e from -80% to +80%; tracking and force errors after the transient and the final "
       "estimate.",
       {"paper", "paper_model_multiplier"},
       {"error_pct"},
       {kPosMax, kPosRms, kForceMax, kEstMax, kTheta},
       {"error_pct", "controller", {kPosMax.key, kForceMax.key}, false, true, false},
       [] {
         std::vector<Point> g;
         for (int e : {-80, -60, -40, -20, 0, 20, 40, 60, 80}) {
           const std::string tag = (e < 0 ? "m" : "p") + std::to_string(e < 0 ? -e : e);
           g.push_back({"err" + tag,
                        {{"error_pct", std::to_string(e)}},
                        {"controller.theta_hat0=null",
                         "controller.theta_hat0_scale=" + num(1.0 + e / 100.0)}});
         }
         return g;
       }},
      {"noise",
       "Joint measurement: quantisation, finite-difference velocity, white noise",
       "Sampled mode at 1 kHz; the controller reads the joints through an encoder model "
       "(sensor.*): 2^17 counts per turn, velocity read directly or by backward difference of the "
       "counts (optionally low-passed), white noise on q and qd. The log and the metrics use the "
       "true state.",
       {"paper", "paper_model_multiplier", "paper_momentum_observer"},
       {"sensor"},
       {kPosMax, kForceMax, kEstMax, kTauTv, kTauMax},
       {"sensor", "controller", {kForceMax.key, kTauTv.key}, false, true, true},
       [] {
         const Overrides sampled = {"simulation.mode=sampled", "simulation.control_rate=1000"};
         auto with = [&](Overrides extra) {
           Overrides o = sampled;
           o.insert(o.end(), extra.begin(), extra.end());
           return o;
         };
         return std::vector<Point>{
             {"ideal", {{"sensor", "ideal"}}, sampled},
             {"q17",
              {{"sensor", "2^17 counts, direct qd"}},
              with({"sensor.counts_per_turn=131072"})},
             {"q17_diff",
              {{"sensor", "2^17 counts, difference qd"}},
              with({"sensor.counts_per_turn=131072", "sensor.velocity=difference"})},
             {"q17_diff_lp2ms",
              {{"sensor", "2^17 counts, difference qd, 2 ms low-pass"}},
              with({"sensor.counts_per_turn=131072", "sensor.velocity=difference",
                    "sensor.velocity_filter=0.002"})},
             {"white",
              {{"sensor", "white noise 1e-4 rad, 1e-2 rad/s"}},
              with({"sensor.q_noise_std=1e-4", "sensor.qd_noise_std=1e-2"})},
             {"white_diff_lp5ms",
              {{"sensor", "white noise 1e-4 rad, difference qd, 5 ms low-pass"}},
              with({"sensor.q_noise_std=1e-4", "sensor.velocity=difference",
                    "sensor.velocity_filter=0.005"})},
         };
       }},
      {"rate",
       "Control rate and a one-sample measurement delay",
       "Sampled mode (torque held between samples) at 250 Hz to 10 kHz, with the joint readings "
       "fresh or one sample old (sensor.delay_samples = 1). Logged at the control rate, so the "
       "torque's total variation counts every step of the held torque.",
       {"paper"},
       {"rate_hz", "delay"},
       {kPosMax, kForceMax, kEstMax, kTauTv, kTauMax},
       {"rate_hz", "delay", {kPosMax.key, kForceMax.key, kTauTv.key}, true, true, false},
       [] {
         std::vector<Point> g;
         for (int d : {0, 1})
           for (int hz : {250, 500, 1000, 4000, 10000})
             g.push_back(
                 {std::to_string(hz) + "Hz_delay" + std::to_string(d),
                  {{"rate_hz", std::to_string(hz)}, {"delay", std::to_string(d)}},
                  {"simulation.mode=sampled", "simulation.control_rate=" + std::to_string(hz),
                   "simulation.output_dt=" + num(1.0 / hz),
                   "sensor.delay_samples=" + std::to_string(d)}});
         return g;
       }},
      {"disturbance",
       "Joint disturbances T_d and the robust term's bound eta (eq. 16)",
       "T_d constant [0.5, 0.5] N m, sinusoidal 0.5 sin(2 t) N m, or friction (viscous 0.2 N m s, "
       "Coulomb 0.2 N m per joint), each with the controller's eta = 0 (bound ignored) and eta = "
       "a bound of |T_d| (eq. 16): |[0.5, 0.5]| = 0.7071 for the first two, and |0.2 qd_max + "
       "0.2| = 0.75 for friction (qd_max = [1, 2] rad/s, the reference's peak joint rates).",
       {"paper"},
       {"T_d", "eta"},
       {kPosMax, kForceMax, kEstMax, kTauTv, kTauMax},
       {"T_d", "eta", {kPosMax.key, kForceMax.key, kTauTv.key}, false, true, true},
       [] {
         struct Kind {
           const char* tag;
           const char* label;
           Overrides o;
           const char* bound;
         };
         const std::vector<Kind> kinds = {
             {"none", "none", {"disturbance.type=none"}, "0"},
             {"constant",
              "constant",
              {"disturbance.type=constant", "disturbance.amplitude=[0.5, 0.5]"},
              "0.7071"},
             {"sine",
              "sinusoidal",
              {"disturbance.type=sinusoidal", "disturbance.amplitude=[0.5, 0.5]",
               "disturbance.omega=2"},
              "0.7071"},
             {"friction",
              "friction",
              {"disturbance.type=friction", "disturbance.viscous=[0.2, 0.2]",
               "disturbance.coulomb=[0.2, 0.2]"},
              "0.75"},
         };
         std::vector<Point> g;
         for (const auto& k : kinds)
           for (bool bounded : {false, true}) {
             if (bounded && std::string(k.bound) == "0") continue;
             const std::string eta = bounded ? k.bound : "0";
             Overrides o = k.o;
             o.push_back("controller.eta=" + eta);
             g.push_back({std::string(k.tag) + "_eta" + eta, {{"T_d", k.label}, {"eta", eta}}, o});
           }
         return g;
       }},
      {"eps",
       "Boundary-layer schedule: k_eps and eps_min (eq. 35)",
       "eps(t) of the robust terms decays at the rate set by k_eps down to the floor eps_min. "
       "Chattering (total variation of tau per second) against tracking, over k_eps in {0.1, 1, "
       "10} s and eps_min in {0, 0.001, 0.01, 0.1, 1}.",
       {"paper"},
       {"k_eps", "eps_min"},
       {kTauTv, kTauMax, kPosMax, kForceMax, kEstMax},
       {"eps_min", "k_eps", {kTauTv.key, kPosMax.key, kForceMax.key}, true, true, false},
       [] {
         std::vector<Point> g;
         for (double k : {0.1, 1.0, 10.0})
           for (double e : {0.0, 0.001, 0.01, 0.1, 1.0})
             g.push_back({"keps" + num(k) + "_epsmin" + num(e),
                          {{"k_eps", num(k)}, {"eps_min", num(e)}},
                          {"controller.k_eps=" + num(k), "controller.eps_min=" + num(e)}});
         return g;
       }},
  };
  return defs;
}

}  // namespace

const std::vector<std::string>& studyNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& d : definitions()) v.push_back(d.name);
    return v;
  }();
  return names;
}

std::string studyNameList() {
  std::string s;
  for (const auto& n : studyNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

Study makeStudy(const std::string& name, const std::vector<std::string>& controllers) {
  const Definition* def = nullptr;
  for (const auto& d : definitions())
    if (name == d.name) def = &d;
  if (def == nullptr)
    throw StudyError("unknown study '" + name + "' (known: " + studyNameList() + ")");
  const std::vector<std::string>& names =
      controllers.empty() ? def->default_controllers : controllers;
  std::vector<const ControllerEntry*> entries;
  for (const auto& c : names) {
    const ControllerEntry* e = findController(c);
    if (e == nullptr)
      throw StudyError("study " + name + ": unknown controller '" + c +
                       "' (known: " + controllerNames() + ")");
    entries.push_back(e);
  }
  Study s;
  s.name = def->name;
  s.title = def->title;
  s.question = def->question;
  s.params.push_back("controller");
  s.params.insert(s.params.end(), def->params.begin(), def->params.end());
  s.metrics = def->metrics;
  s.figure = def->figure;
  // controllers outermost: a shard of a few cases still mixes the grid
  for (const auto* e : entries)
    for (const auto& p : def->grid()) {
      StudyCase c;
      c.id = std::string(e->name) + "_" + p.tag;
      c.params.emplace_back("controller", e->name);
      c.params.insert(c.params.end(), p.params.begin(), p.params.end());
      c.overrides = e->overrides;
      c.overrides.insert(c.overrides.end(), p.overrides.begin(), p.overrides.end());
      s.cases.push_back(std::move(c));
    }
  return s;
}

Shard parseShard(const std::string& text) {
  const auto bad = [&] {
    return StudyError("--shard " + text + ": expected K/N with integers 1 <= K <= N");
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw bad();
  Shard s;
  try {
    size_t used = 0;
    s.k = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw bad();
    const std::string tail = text.substr(slash + 1);
    s.n = std::stoi(tail, &used);
    if (used != tail.size()) throw bad();
  } catch (const std::logic_error&) {
    throw bad();
  }
  if (s.n < 1 || s.k < 1 || s.k > s.n) throw bad();
  return s;
}

}  // namespace apfc::study
