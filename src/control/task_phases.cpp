#include "apfc/control/task_phases.hpp"

#include <cmath>
#include <stdexcept>

#include "smooth_step.hpp"

namespace apfc {

const char* toString(TaskEvent::Kind k) noexcept {
  // in the order of TaskEvent::Kind
  static const char* const names[] = {
      "phase_start",    "calibrated",       "identified",   "contact_detected",
      "force_reached",  "contact_released", "contact_lost", "switch_to_constrained",
      "switch_to_free", "aborted",          "done"};
  const int i = static_cast<int>(k);
  return i >= 0 && i <= static_cast<int>(TaskEvent::Kind::Done) ? names[i] : "?";
}

TaskPhases::TaskPhases(const TaskPhasesParams& params, FreeSpaceController& free,
                       Controller& constrained, StateSeeder seeder, const RobotModel& model,
                       const HolonomicConstraint& constraint, PointKinematics& kinematics,
                       FourierExcitation* excitation, ReferenceGenerator* path)
    : p_(params),
      free_(free),
      con_(constrained),
      seed_(std::move(seeder)),
      constraint_(constraint),
      cdata_(constraint.createData()),
      excite_(excitation),
      path_(path),
      obs_(model, params.observer_gain),
      det_(params.detector),
      ident_(model, params.identification),
      guard_(model.nq()),
      approach_(kinematics, params.normal, params.approach_move),
      retract_(kinematics, -params.normal, params.retract_move),
      n_(model.nq()),
      r_(constrained.numMultipliers()) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("TaskPhases: " + what); };
  if (free.nq() != n_ || constrained.nq() != n_ || constraint.nq() != n_)
    bad("the laws, the model and the constraint differ in joint count");
  if (free.numParameters() != constrained.numParameters() ||
      free.numParameters() != model.numParameters())
    bad("the two laws must adapt the same theta (the model's)");
  if (!seed_) bad("a StateSeeder is required");
  if (!(p_.loss_fraction >= 0.0 && p_.loss_fraction < 1.0)) bad("loss_fraction: expected [0, 1)");
  if (!(p_.identification_blend > 0.0)) bad("identification_blend: expected > 0");
  if (!(p_.period > 0.0) || !(p_.blend_time >= p_.period)) bad("expected 0 < period <= blend_time");
  if (p_.phases.empty()) bad("phases: expected at least one");
  for (size_t k = 0; k < p_.phases.size(); ++k) {
    const TaskPhase& ph = p_.phases[k];
    const std::string at = "phases[" + std::to_string(k) + "] (" + ph.name + "): ";
    using K = TaskPhase::Kind;
    if (ph.kind != K::Excite && ph.kind != K::Retract && !(ph.duration > 0.0))
      bad(at + "duration: expected > 0");
    if (ph.kind == K::Move && ph.q_target.size() != n_) bad(at + "q_target: expected n entries");
    if (ph.kind == K::Excite && !excitation) bad(at + "an excitation trajectory is required");
    if ((ph.kind == K::Approach || ph.kind == K::Retract) && !(ph.speed > 0.0))
      bad(at + "speed: expected > 0");
    const NormalMoveParams& rm = p_.retract_move;
    if (ph.kind == K::Retract &&
        !(ph.distance > 0.0 && ph.distance >= 0.5 * ph.speed * (rm.accel_time + rm.stop_time)))
      bad(at + "distance: expected > 0 and >= speed (accel_time + stop_time) / 2");
    if ((ph.kind == K::Ramp || ph.kind == K::Press || ph.kind == K::Release) && !path)
      bad(at + "a constrained path is required");
    if (ph.kind == K::Ramp && !(ph.lambda_d > 0.0)) bad(at + "lambda_d: expected > 0");
  }
  const int l = model.numParameters();
  z_free_.setZero(free.stateSize());
  zd_free_.setZero(free.stateSize());
  z_con_.setZero(constrained.stateSize());
  z_free_keep_ = z_free_;
  z_con_keep_ = z_con_;
  zd_con_.setZero(constrained.stateSize());
  tau_free_.setZero(n_);
  tau_con_.setZero(n_);
  tau_prev_.setZero(n_);
  theta_.setZero(l);
  theta_switch_.setZero(l);
  theta_ls_.setZero(l);
  theta_from_.setZero(l);
  q_from_.setZero(n_);
  qv_.setZero(n_);
  qdv_.setZero(n_);
  J_.setZero(constraint.dim(), n_);
  free_ref_ = Reference(n_, 0, 0);
  con_ref_ = Reference(n_, r_, constraint.sensorDim());
  path_ref_ = con_ref_;
}

void TaskPhases::log(double t, TaskEvent::Kind kind, double value) noexcept {
  if (n_events_ < kMaxEvents) events_[static_cast<size_t>(n_events_)] = {t, kind, phase_, value};
  ++n_events_;
}

void TaskPhases::reset(double t0, const VectorCRef& q0, const VectorCRef& qd0) noexcept {
  // real-time safe: every buffer was sized by the constructor
  n_events_ = 0;
  aborted_ = con_active_ = blending_ = force_reached_ = retract_stop_ = false;
  ident_start_ = identified_ = false;
  first_ = true;
  beta_ = 0.0;
  t_press_ = -1.0;
  det_ = ContactDetector(p_.detector);
  free_.initialState(t0, z_free_);
  free_.thetaHat(z_free_, theta_);
  free_ref_.q = q0;
  free_ref_.qd.setZero();
  free_ref_.qdd.setZero();
  con_ref_.lambda_d.setZero();
  obs_.reset(theta_, q0, qd0);
  tau_prev_.setZero();
  guard_.reset();
  lambda_det_ = 0.0;
  enter(0, t0, q0);
}

void TaskPhases::enter(int phase, double t, const VectorCRef& q) noexcept {
  phase_ = phase;
  t_phase_ = t;
  if (done()) {
    log(t, TaskEvent::Kind::Done);
    return;
  }
  log(t, TaskEvent::Kind::PhaseStart, phase);
  const TaskPhase& ph = current();
  switch (ph.kind) {
    case TaskPhase::Kind::Move:
      q_from_ = free_ref_.q;
      break;
    case TaskPhase::Kind::Excite:
      excite_->setStartTime(t);
      ident_start_ = p_.identify;  // the filters start at this sample's (q, qd), after the law
      break;
    case TaskPhase::Kind::Hold:
      break;
    case TaskPhase::Kind::Approach:
      approach_.setProfile(ph.speed, 0.0);
      approach_.start(free_ref_.q);
      break;
    case TaskPhase::Kind::Ramp:
      // from the force at detection (the detector's lambda_hat - b), so that the law does not
      // unload the fresh contact
      force_reached_ = false;
      lambda_from_ = std::min(ph.lambda_d, std::max(0.0, det_.deviation()));
      break;
    case TaskPhase::Kind::Press:
      t_press_ = t;
      break;
    case TaskPhase::Kind::Release:
      t_path_end_ = t_press_ >= 0.0 ? t - t_press_ : 0.0;
      lambda_from_ = con_ref_.lambda_d.size() ? con_ref_.lambda_d[0] : 0.0;
      break;
    case TaskPhase::Kind::Retract:
      retract_.setProfile(ph.speed, ph.distance);
      retract_.start(q);
      break;
  }
}

void TaskPhases::startSwitch(bool to_constrained, double t, const VectorCRef& q,
                             const VectorCRef& qd) noexcept {
  qv_ = q;
  qdv_ = qd;
  if (to_constrained) {
    // theta_hat of the free-space law into the constrained law's fresh state
    free_.thetaHat(z_free_, theta_);
    seed_(theta_, qv_, qdv_, t, z_con_);
    theta_switch_ = theta_;
    con_active_ = true;
    log(t, TaskEvent::Kind::SwitchToConstrained);
  } else {
    con_.thetaHat(z_con_, theta_);
    free_.setThetaHat(theta_, z_free_);
    free_ref_.q = q;
    free_ref_.qd.setZero();
    free_ref_.qdd.setZero();
    con_active_ = false;
    log(t, TaskEvent::Kind::SwitchToFree);
  }
  blending_ = true;
  t_blend_ = t;
}

Status TaskPhases::update(double t, const VectorCRef& q, const VectorCRef& qd,
                          VectorRef tau) noexcept {
  // real-time safe: no allocation, no exceptions, no I/O
  // 0. the guard's watchdog and measurement check: a non-finite reading changes no state
  if (!guard_.begin(t, q, qd, p_.period)) {
    guard_.safeTorque(tau, p_.period, false);
    tau_prev_ = tau;
    return Status::NonFinite;
  }
  // 1. the detector: momentum residual over the last sample, its normal component, hysteresis
  if (first_)
    first_ = false;
  else
    obs_.step(theta_, q, qd, tau_prev_, p_.period);
  constraint_.jacobian(q, *cdata_, J_);
  lambda_det_ = ContactDetector::normalForce(obs_.residual(), J_);
  const ContactDetector::Event ev = det_.update(t, lambda_det_);
  if (ev == ContactDetector::Event::Contact)
    log(t, TaskEvent::Kind::ContactDetected, det_.deviation());
  if (ev == ContactDetector::Event::Release)
    log(t, TaskEvent::Kind::ContactReleased, det_.deviation());

  // 2. transitions on events and elapsed time
  if (!done()) {
    const TaskPhase& ph = current();
    const double el = t - t_phase_ + 1e-9 * p_.period;
    switch (ph.kind) {
      case TaskPhase::Kind::Move:
      case TaskPhase::Kind::Hold:
        if (ph.calibrate && el >= ph.settle) det_.addCalibrationSample(lambda_det_);
        if (el >= ph.duration) {
          const bool next_cal = phase_ + 1 < static_cast<int>(p_.phases.size()) &&
                                p_.phases[static_cast<size_t>(phase_ + 1)].calibrate;
          if (ph.calibrate && !next_cal && det_.calibrate())
            log(t, TaskEvent::Kind::Calibrated, det_.onThreshold());
          enter(phase_ + 1, t, q);
        }
        break;
      case TaskPhase::Kind::Excite:
        if (p_.identify && !ident_start_) ident_.step(t, q, qd, tau_prev_, p_.period);
        if (el >= excite_->duration()) {
          // the least-squares estimate into the free-space law (towards its own where unexcited)
          free_.thetaHat(z_free_, theta_);
          if (p_.identify && ident_.solve(theta_, theta_ls_)) {
            theta_from_ = theta_;  // blended to theta_ls_ over identification_blend (step 3)
            t_ident_ = t;
            identified_ = true;
            log(t, TaskEvent::Kind::Identified, ident_.conditionNumber());
          }
          enter(phase_ + 1, t, q);
        }
        break;
      case TaskPhase::Kind::Approach:
        if (ev == ContactDetector::Event::Contact) {
          startSwitch(true, t, q, qd);
          enter(phase_ + 1, t, q);
        } else if (el >= ph.duration) {
          aborted_ = true;
          log(t, TaskEvent::Kind::Aborted, phase_);
          enter(static_cast<int>(p_.phases.size()), t, q);
        }
        break;
      case TaskPhase::Kind::Ramp:
        if (!force_reached_ && lambda_det_ >= p_.force_reached_fraction * ph.lambda_d) {
          force_reached_ = true;
          log(t, TaskEvent::Kind::ForceReached, lambda_det_);
        }
        if (el >= ph.duration) enter(phase_ + 1, t, q);
        break;
      case TaskPhase::Kind::Press:
        // a loss: the detector's release, or lambda_hat - b below loss_fraction lambda_d
        if (ev == ContactDetector::Event::Release ||
            det_.deviation() < p_.loss_fraction * lambda_target_) {
          det_.setInContact(false);
          // loss policy Stop: the free-space law at once, then the next Retract, aborted
          log(t, TaskEvent::Kind::ContactLost, det_.deviation());
          startSwitch(false, t, q, qd);
          blending_ = false;
          aborted_ = true;
          log(t, TaskEvent::Kind::Aborted, phase_);
          int k = phase_ + 1;
          while (k < static_cast<int>(p_.phases.size()) &&
                 p_.phases[static_cast<size_t>(k)].kind != TaskPhase::Kind::Retract)
            ++k;
          if (k < static_cast<int>(p_.phases.size())) {
            retract_stop_ = true;
            enter(k, t, q);
          } else {
            enter(static_cast<int>(p_.phases.size()), t, q);
          }
        } else if (el >= ph.duration) {
          enter(phase_ + 1, t, q);
        }
        break;
      case TaskPhase::Kind::Release:
        if (el >= ph.duration) {
          startSwitch(false, t, q, qd);
          enter(phase_ + 1, t, q);
        }
        break;
      case TaskPhase::Kind::Retract:
        if (retract_.finished())
          enter(retract_stop_ ? static_cast<int>(p_.phases.size()) : phase_ + 1, t, q);
        break;
    }
  }

  // 3. the laws: the active one, both while blending (their states kept for the guard)
  const bool run_free = !con_active_ || blending_, run_con = con_active_ || blending_;
  Status st = Status::Ok;
  z_free_keep_ = z_free_;
  z_con_keep_ = z_con_;
  if (run_free) {
    // after the identification: theta_hat from the law's to the estimate, smoothly (no torque step)
    if (identified_ && t - t_ident_ < p_.identification_blend + p_.period) {
      const double b = smoothStep((t - t_ident_) / p_.identification_blend);
      theta_ = theta_from_ + b * (theta_ls_ - theta_from_);
      free_.setThetaHat(theta_, z_free_);
    }
    st = freeReference(t);
    const Status s = free_.evaluate(t, q, qd, free_ref_, z_free_, tau_free_, zd_free_);
    if (st == Status::Ok) st = s;
    if (identified_ && !p_.adapt_after_identification) zd_free_.setZero();
    free_.advance(p_.period, zd_free_, z_free_);
    free_.normalize(z_free_);
  }
  if (run_con) {
    while (con_.nextEventTime() <= t + 1e-6 * p_.period) con_.applyEvent(z_con_);
    const Status s1 = constrainedReference(t);
    const Status s2 = con_.evaluate(t, q, qd, con_ref_, z_con_, tau_con_, zd_con_);
    if (st == Status::Ok) st = s1 != Status::Ok ? s1 : s2;
    con_.advance(p_.period, zd_con_, z_con_);
    if (!p_.adapt_in_contact) z_con_.head(theta_switch_.size()) = theta_switch_;
    con_.normalize(z_con_);
  }
  // 4. tau: (1 - beta) tau_from + beta tau_to over blend_time
  double w_con = con_active_ ? 1.0 : 0.0;
  if (blending_) {
    const double b = smoothStep((t - t_blend_) / p_.blend_time);
    w_con = con_active_ ? b : 1.0 - b;
    if (t - t_blend_ + 1e-9 * p_.period >= p_.blend_time) blending_ = false;
  }
  beta_ = w_con;
  tau = (1.0 - w_con) * tau_free_ + w_con * tau_con_;
  if (!run_free) tau = tau_con_;
  if (!run_con) tau = tau_free_;
  // 5. the guard: a failed law leaves both states as they were and applies the safe torque; a
  // saturated torque is clamped and, with anti-windup, theta_hat keeps its value over the sample
  if (st == Status::Ok && !tau.allFinite()) st = Status::NonFinite;
  const int l = static_cast<int>(theta_.size());
  if (st != Status::Ok) {
    z_free_ = z_free_keep_;
    z_con_ = z_con_keep_;
    guard_.safeTorque(tau, p_.period, true);
  } else if (guard_.saturate(tau)) {
    z_free_.head(l) = z_free_keep_.head(l);
    z_con_.head(l) = z_con_keep_.head(l);
  }
  tau_prev_ = tau;
  if (ident_start_) {
    ident_.reset(t, q, qd);
    ident_start_ = false;
  }
  // the estimate the observer uses next: the active law's
  if (con_active_)
    con_.thetaHat(z_con_, theta_);
  else
    free_.thetaHat(z_free_, theta_);
  return st;
}

}  // namespace apfc
