#include "apfc/scenario/phase_task.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "apfc/scenario/scenario.hpp"
#ifdef APFC_HAVE_MUJOCO
#include <mujoco/mujoco.h>

#include "apfc/mujoco/mujoco_plant.hpp"
#endif

namespace apfc {

#ifdef APFC_HAVE_MUJOCO
namespace {

using Clock = std::chrono::steady_clock;
using Kind = TaskPhase::Kind;

// the unphased CSV's columns (sim/simulation.cpp), the task's, then each law's signals: the
// constrained law's under their own names, the free-space law's prefixed free_ (NaN in a sample
// where that law did not run)
std::vector<std::string> columns(int n, int l, const Controller& con, const Controller& free) {
  std::vector<std::string> cols{"t"};
  for (const char* base : {"q", "dq", "qd", "dqd"})
    for (auto& s : indexedNames(base, n)) cols.push_back(s);
  for (const char* base : {"lambda", "lambda_hat", "lambda_d"})
    cols.push_back(std::string(base) + "_1");
  for (auto& s : indexedNames("theta_hat", l)) cols.push_back(s);
  for (const char* base : {"tau", "Gamma"})
    for (auto& s : indexedNames(base, n)) cols.push_back(s);
  for (const char* c : {"phi", "phase", "beta", "lambda_detector", "contact_mujoco"})
    cols.emplace_back(c);
  for (auto& s : con.signalNames()) cols.push_back(s);
  for (auto& s : free.signalNames()) cols.push_back("free_" + s);
  return cols;
}

const char* kindName(Kind k) {
  static const char* names[] = {"move", "excite", "hold",    "approach",
                                "ramp", "press",  "release", "retract"};
  return names[static_cast<int>(k)];
}

// What each phase's samples add up to.
struct PhaseAcc {
  double start = -1.0, end = -1.0;
  long samples = 0;
  double max_f = 0.0, sum_f2 = 0.0, sum_lambda = 0.0, max_lambda = 0.0, max_q = 0.0, max_step = 0.0,
         max_est = 0.0;
  Vector theta_end;
};

nlohmann::json orNull(double v) { return v >= 0.0 ? nlohmann::json(v) : nlohmann::json(nullptr); }
// b - a when both times are known (>= 0), else null
nlohmann::json since(double a, double b) {
  return a >= 0.0 && b >= 0.0 ? nlohmann::json(a - b) : nlohmann::json(nullptr);
}

}  // namespace

PhaseRunOutput runPhaseTask(const Scenario& sc, MujocoPlant& plant, const SimulationOptions& opt) {
  const auto wall0 = Clock::now();
  const PhaseTaskSpec& spec = *sc.phase_task;
  const int n = sc.model->nq(), l = sc.model->numParameters();
  const double h = opt.control_period;
  PhaseRunOutput out;
  SimulationResult& res = out.result;
  auto fail = [&](Status s, double t, const std::string& what) {
    res.status = s;
    res.t_end = t;
    res.message = what + " at t = " + std::to_string(t) + " s: " + toString(s);
    if (plant.lastError()[0] != '\0') res.message += ": " + std::string(plant.lastError());
  };

  // the two laws, the path, the excitation and the task (allocates: before the loop)
  auto constrained = sc.makeController();
  auto& paper = dynamic_cast<PaperController&>(*constrained);
  FreeSpaceController free(*sc.model, spec.free);
  auto path_raw = sc.makeMotionReference();
  SmoothStartReference path(*path_raw, spec.path_start_time);
  auto kin = makePointKinematics(*sc.constraint, sc.tool_point);
  std::unique_ptr<FourierExcitation> excitation;
  if (spec.excite)
    excitation =
        std::make_unique<FourierExcitation>(spec.excitation.q0, spec.design.a, spec.design.b,
                                            spec.excitation.period, spec.excitation.cycles);
  StateSeeder seed = [&](const Vector& th, const Vector& q, const Vector& qd, double t,
                         VectorRef z) {
    paper.setInitialJointState(q, qd);
    paper.initialState(t, z);
    z.head(th.size()) = th;
  };
  TaskPhases task(spec.params, free, *constrained, seed, *sc.model, *sc.constraint, *kin,
                  excitation.get(), &path);
  task.setGuard(opt.guard);  // the torque limits, safe torque and watchdog of the unphased loop
  const Vector theta_true = sc.payload && sc.payload->theta_shift.size() == l
                                ? Vector(sc.model->parameters() + sc.payload->theta_shift)
                                : Vector(sc.model->parameters());
  const bool theta_known = !sc.payload || sc.payload->theta_shift.size() == l;

  res.log = TrajectoryLog(columns(n, l, *constrained, free));
  Vector sig_con(static_cast<int>(constrained->signalNames().size())),
      sig_free(static_cast<int>(free.signalNames().size())), gamma(n);
  res.log.attach(opt.log_sink, opt.keep_log);
  const long nsamples = static_cast<long>(std::llround(opt.duration / h));
  const long every = std::max(1L, static_cast<long>(std::llround(opt.output_dt / h)));
  std::vector<double> row(static_cast<size_t>(res.log.numColumns()));
  const size_t np = spec.params.phases.size();
  std::vector<PhaseAcc> acc(np);
  std::vector<char> event_contact;  // MuJoCo's contact at each event's sample
  const double timeout = sc.mujoco->contact_loss_timeout;
  double no_contact = 0.0, impact_peak = 0.0, impact_50ms = 0.0;
  const Vector theta_start = spec.free.theta_hat0;

  Status st = plant.reset(opt.t0, spec.q_start, Vector::Zero(n));
  if (st != Status::Ok) {
    fail(st, opt.t0, "plant reset");
    return out;
  }
  JointSensor sensor(n, opt.sensor);
  const bool sensed = !opt.sensor.ideal();
  sensor.reset(plant.q(), plant.qd());
  task.reset(opt.t0, sensed ? sensor.q() : plant.q(), sensed ? sensor.qd() : plant.qd());
  Vector tau = Vector::Zero(n), tau_prev = Vector::Zero(n), lam(1), theta(l);
  double t = opt.t0, press_start = -1.0;
  bool table_moved = false;
  const int table_geom = mj_name2id(plant.model(), mjOBJ_GEOM, plant.options().table_geom.c_str());
  for (long k = 0; k <= nsamples; ++k) {
    t = opt.t0 + static_cast<double>(k) * h;
    if (sensed && k > 0) sensor.sample(plant.q(), plant.qd(), h);
    const bool contact = plant.inContact();
    const auto c0 = Clock::now();
    const int p_before = task.phase();
    st = task.update(t, sensed ? sensor.q() : plant.q(), sensed ? sensor.qd() : plant.qd(), tau);
    res.controller_time_s += std::chrono::duration<double>(Clock::now() - c0).count();
    res.faults = task.guard().counters();
    ++res.controller_calls;
    ++res.controller_updates;
    if (st == Status::Ok && !(tau.allFinite() && tau.cwiseAbs().maxCoeff() < opt.divergence_bound))
      st = Status::Diverged;
    if (st != Status::Ok) {
      fail(st, t, "task");
      break;
    }
    const int seen = std::min(task.eventCount(), TaskPhases::kMaxEvents);
    while (static_cast<int>(event_contact.size()) < seen) event_contact.push_back(contact);
    if ((st = plant.multipliers(tau, lam)) != Status::Ok) {
      fail(st, t, "plant multipliers");
      break;
    }
    const int p = task.phase();
    const bool con = task.constrainedActive();
    const Reference& ref = con ? task.constrainedReference() : task.freeReference();
    const double lambda_d = task.lambdaDesired();
    const double lam_det = task.lambdaHat() - task.detector().bias();
    const double lam_hat = con ? constrained->lambdaHat()[0] : lam_det;
    if (plant.firstContactTime() >= 0.0) {
      const double tc = plant.firstContactTime();
      const bool before_press =
          p < static_cast<int>(np) && spec.params.phases[static_cast<size_t>(p)].kind <= Kind::Ramp;
      if (before_press) impact_peak = std::max(impact_peak, lam[0]);
      if (t < tc + 0.05) impact_50ms = std::max(impact_50ms, lam[0]);
    }
    // a phase's theta_hat at its end: as its last update left it (e.g. the identification's)
    if (p != p_before && p_before < static_cast<int>(np))
      acc[static_cast<size_t>(p_before)].theta_end = task.thetaHat();
    if (p < static_cast<int>(np)) {
      PhaseAcc& a = acc[static_cast<size_t>(p)];
      if (a.samples == 0) a.start = t;
      a.end = t + h;
      ++a.samples;
      const double e = std::abs(lam[0] - lambda_d);
      a.max_f = std::max(a.max_f, e);
      a.sum_f2 += e * e;
      a.sum_lambda += lam[0];
      a.max_lambda = std::max(a.max_lambda, lam[0]);
      a.max_est = std::max(a.max_est, std::abs(lam[0] - lam_hat));
      a.max_q = std::max(a.max_q, (plant.q() - ref.q).cwiseAbs().maxCoeff());
      if (k > 0) a.max_step = std::max(a.max_step, (tau - tau_prev).cwiseAbs().maxCoeff());
      a.theta_end = task.thetaHat();
    }
    tau_prev = tau;
    if (k % every == 0) {
      size_t c = 0;
      auto put = [&](const auto& v) {
        for (int i = 0; i < v.size(); ++i) row[c++] = v[i];
      };
      row[c++] = t;
      put(plant.q());
      put(plant.qd());
      put(ref.q);
      put(ref.qd);
      row[c++] = lam[0];
      row[c++] = lam_hat;
      row[c++] = lambda_d;
      put(task.thetaHat());
      put(tau);
      // Gamma: the law's torque before the guard (the paper's Gamma, eq. 30), blended as tau
      const double b = task.blend();
      gamma = (1.0 - b) * free.actuatorTorque();
      if (b > 0.0) gamma += b * constrained->actuatorTorque();
      put(gamma);
      row[c++] = plant.constraintResidual();
      row[c++] = p;
      row[c++] = task.blend();
      row[c++] = lam_det;
      row[c++] = contact ? 1.0 : 0.0;
      // a law's signals while it runs (both while blending), NaN otherwise
      const bool con_runs = b > 0.0 || task.constrainedActive(), free_runs = b < 1.0;
      if (con_runs) constrained->signals(sig_con);
      if (free_runs) free.signals(sig_free);
      for (int i = 0; i < sig_con.size(); ++i) row[c++] = con_runs ? sig_con[i] : NAN;
      for (int i = 0; i < sig_free.size(); ++i) row[c++] = free_runs ? sig_free[i] : NAN;
      res.log.append(row.data());
    }
    if (task.done() || k == nsamples) break;
    if (p < static_cast<int>(np) &&
        spec.params.phases[static_cast<size_t>(p)].kind == Kind::Press && press_start < 0.0)
      press_start = t;
    if (spec.table_move_after >= 0.0 && press_start >= 0.0 && !table_moved &&
        t >= press_start + spec.table_move_after - 0.5 * h && table_geom >= 0) {
      // the scripted contact loss: the table leaves (once)
      for (int i = 0; i < 3; ++i)
        const_cast<mjModel*>(plant.model())->geom_pos[3 * table_geom + i] += spec.table_shift[i];
      table_moved = true;
    }
    if ((st = plant.advance(h, tau)) != Status::Ok) {
      fail(st, t, "plant integration");
      break;
    }
    // mujoco.contact_loss_timeout: inside the pressing phases (ramp, press) only
    const bool pressing = p < static_cast<int>(np) &&
                          (spec.params.phases[static_cast<size_t>(p)].kind == Kind::Ramp ||
                           spec.params.phases[static_cast<size_t>(p)].kind == Kind::Press);
    no_contact = pressing && !plant.inContact() ? no_contact + h : 0.0;
    if (no_contact > timeout) {
      fail(Status::Diverged, t + h,
           "no contact between the tool and the table for " + std::to_string(no_contact) +
               " s while pressing");
      break;
    }
    if (opt.progress && k % 50 == 0) opt.progress(static_cast<double>(k) / nsamples);
  }
  if (res.ok()) res.t_end = t;
  res.steps = plant.steps();
  res.wall_time = std::chrono::duration<double>(Clock::now() - wall0).count();

  // the phases and their metrics
  // |theta_hat - theta| / |theta| over the excitation's identifiable columns (all without one)
  std::vector<int> cols = spec.excite ? spec.design.identifiable : std::vector<int>{};
  if (cols.empty())
    for (int i = 0; i < l; ++i) cols.push_back(i);
  auto thetaError = [&](const Vector& th) {
    if (!theta_known || th.size() != l) return nlohmann::json(nullptr);
    double num = 0.0, den = 0.0;
    for (int c : cols) {
      num += (th[c] - theta_true[c]) * (th[c] - theta_true[c]);
      den += theta_true[c] * theta_true[c];
    }
    return nlohmann::json(std::sqrt(num / den));
  };
  // the relative error of the torque theta_hat predicts over the excitation, sqrt(theta~^T A
  // theta~ / theta^T A theta) with the identification's A: blind to what the motion cannot tell
  const Matrix& A = task.identification().normalMatrix();
  const bool has_A = task.identification().samples() > 0;
  auto torqueError = [&](const Vector& th) {
    if (!theta_known || !has_A || th.size() != l) return nlohmann::json(nullptr);
    const Vector e = th - theta_true;
    return nlohmann::json(std::sqrt(e.dot(A * e) / theta_true.dot(A * theta_true)));
  };
  out.phases = nlohmann::json::array();
  for (size_t i = 0; i < np; ++i) {
    const TaskPhase& ph = spec.params.phases[i];
    const PhaseAcc& a = acc[i];
    nlohmann::json j{{"name", ph.name}, {"kind", kindName(ph.kind)}};
    if (a.samples == 0) {
      j["start"] = nullptr;
      j["end"] = nullptr;
      j["ran"] = false;
      out.phases.push_back(j);
      continue;
    }
    j["start"] = a.start;
    j["end"] = a.end;
    j["ran"] = true;
    j["max_abs_q_error"] = a.max_q;
    j["max_lambda_mujoco"] = a.max_lambda;
    j["max_torque_step"] = a.max_step;
    j["theta_hat_relative_error_at_end"] = thetaError(a.theta_end);
    if (has_A) j["theta_hat_torque_error_at_end"] = torqueError(a.theta_end);
    if (ph.kind == Kind::Ramp || ph.kind == Kind::Press || ph.kind == Kind::Release) {
      j["max_abs_lambda_minus_lambda_d"] = a.max_f;
      j["rms_lambda_minus_lambda_d"] = std::sqrt(a.sum_f2 / static_cast<double>(a.samples));
      j["mean_lambda_mujoco"] = a.sum_lambda / static_cast<double>(a.samples);
      j["max_abs_lambda_minus_lambda_hat"] = a.max_est;
    }
    if (ph.kind == Kind::Excite) {
      j["condition_number"] = spec.design.condition;
      j["admissible_candidates"] = spec.design.admissible;
    }
    out.phases.push_back(j);
  }

  // the events against MuJoCo's contact list
  nlohmann::json log = nlohmann::json::array();
  double detected = -1.0, released = -1.0, lost = -1.0, release_start = -1.0;
  int false_detections = 0, false_releases = 0;
  for (size_t i = 0; i < np; ++i)
    if (spec.params.phases[i].kind == Kind::Release && acc[i].samples > 0)
      release_start = acc[i].start;
  for (int i = 0; i < std::min(task.eventCount(), TaskPhases::kMaxEvents); ++i) {
    const TaskEvent& e = task.event(i);
    const bool mj = i < static_cast<int>(event_contact.size()) && event_contact[i];
    using E = TaskEvent::Kind;
    if (e.kind == E::ContactDetected) {
      if (detected < 0.0) detected = e.t;
      if (!mj) ++false_detections;
    }
    if (e.kind == E::ContactReleased) {
      if (release_start >= 0.0 && e.t >= release_start && released < 0.0) released = e.t;
      if (mj && (release_start < 0.0 || e.t < release_start)) ++false_releases;
    }
    if (e.kind == E::ContactLost && lost < 0.0) lost = e.t;
    const std::string phase =
        e.phase >= 0 && e.phase < static_cast<int>(np) ? spec.params.phases[e.phase].name : "";
    log.push_back({{"t", e.t},
                   {"event", toString(e.kind)},
                   {"phase", phase},
                   {"value", e.value},
                   {"mujoco_contact", mj}});
  }
  double mj_release = -1.0;  // MuJoCo's first loss after the release started
  for (const auto& c : plant.contactLossEvents())
    if (release_start >= 0.0 && c.lost_at >= release_start && mj_release < 0.0)
      mj_release = c.lost_at;
  // a missed loss: MuJoCo loses the contact for 10 ms or more before the release phase, and the
  // detector neither releases nor declares the loss within 10 ms of its start
  int missed_losses = 0;
  for (const auto& c : plant.contactLossEvents()) {
    const double dur = c.regained_at >= 0.0 ? c.regained_at - c.lost_at : res.t_end - c.lost_at;
    if (dur < 10e-3 || (release_start >= 0.0 && c.lost_at >= release_start)) continue;
    bool seen = false;
    for (int i = 0; i < std::min(task.eventCount(), TaskPhases::kMaxEvents); ++i) {
      const TaskEvent& e = task.event(i);
      seen |=
          (e.kind == TaskEvent::Kind::ContactReleased || e.kind == TaskEvent::Kind::ContactLost) &&
          e.t >= c.lost_at - 10e-3 && e.t <= c.lost_at + 10e-3;
    }
    missed_losses += !seen;
  }
  const double first = plant.firstContactTime();
  nlohmann::json& ev = out.events;
  ev["missed_losses"] = missed_losses;
  ev["first_contact_at"] = orNull(first);
  ev["contact_detected_at"] = orNull(detected);
  ev["detection_latency"] = since(detected, first);
  ev["release_detected_at"] = orNull(released);
  ev["mujoco_release_at"] = orNull(mj_release);
  ev["release_latency"] = since(released, mj_release);
  ev["false_detections"] = false_detections;
  ev["false_releases"] = false_releases;
  ev["contact_lost_at"] = orNull(lost);
  ev["impact_peak_lambda_mujoco"] = impact_peak;
  ev["impact_peak_first_50ms"] = impact_50ms;
  ev["aborted"] = task.aborted();
  ev["done"] = task.done();
  ev["loss_policy"] = "stop";
  ev["detector"] = {{"bias", task.detector().bias()},
                    {"noise_std", task.detector().noiseStd()},
                    {"on_threshold", task.detector().onThreshold()},
                    {"off_threshold", task.detector().offThreshold()}};
  ev["theta_hat_relative_error_at_start"] = thetaError(theta_start);
  if (has_A) ev["theta_hat_torque_error_at_start"] = torqueError(theta_start);
  ev["theta_hat_error_columns"] = cols;
  ev["excitation_condition_number"] =
      spec.excite ? nlohmann::json(spec.design.condition) : nlohmann::json(nullptr);
  if (spec.params.identify)
    ev["identification"] = {{"method", "least_squares"},
                            {"done", task.identified()},
                            {"condition_number", task.identification().conditionNumber()},
                            {"rank", task.identification().rank()},
                            {"residual_rms", task.identification().residualRms()},
                            {"samples", task.identification().samples()}};
  ev["events_truncated"] = task.eventCount() > TaskPhases::kMaxEvents;
  ev["log"] = log;
  return out;
}
#endif

}  // namespace apfc
