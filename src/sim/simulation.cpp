#include "apfc/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "apfc/constraint/projection.hpp"
#include "apfc/constraint/worktable.hpp"
#include "rk4_step.hpp"
#include "row_writer.hpp"
#include "two_link_table_projection.hpp"

namespace apfc {

namespace {

using sim_detail::logColumns;
using sim_detail::RowWriter;
using Clock = std::chrono::steady_clock;

// Accumulates the time of the controller's calls: one call in kEvery timed, a cheap clock read
// either side, the others counted at the mean of the timed ones (two clock reads cost about one
// two-link controller update, so timing every call would double what it measures).
class CallTimer {
 public:
  static constexpr long kEvery = 16;
  explicit CallTimer(SimulationResult& res) : res_(res) {}
  template <typename F>
  Status operator()(F&& call) {
    if (res_.controller_calls++ % kEvery != 0) {
      res_.controller_time_s += mean_;
      return call();
    }
    const auto c0 = Clock::now();
    const Status st = call();
    const double dt = std::chrono::duration<double>(Clock::now() - c0).count();
    res_.controller_time_s += dt;
    mean_ += (dt - mean_) / static_cast<double>(++timed_);
    return st;
  }

 private:
  SimulationResult& res_;
  double mean_ = 0.0;
  long timed_ = 0;
};

bool bounded(const VectorCRef& v, double bound) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() < bound;
}

void fail(SimulationResult& res, Status s, double t, const std::string& what,
          const Controller* ctrl = nullptr, double Ts = 0.0) {
  res.status = s;
  res.t_end = t;
  res.message = what + " at t = " + std::to_string(t) + " s: " + toString(s);
  // the cause, named from the controller's last state, before the symptom
  std::string why;
  const Status cause = ctrl ? ctrl->explainFailure(Ts, why) : Status::Ok;
  if (why.empty()) return;
  if (cause != Status::Ok) res.status = cause;
  res.message = what + " at t = " + std::to_string(t) + " s: " + why;
  if (cause != s) res.message += std::string(" (then: ") + toString(s) + ")";
}

long numOutputs(const SimulationOptions& o) {
  return static_cast<long>(std::llround(o.duration / o.output_dt));
}

long numSamples(const SimulationOptions& o) {
  return static_cast<long>(std::llround(o.duration / o.control_period));
}

long samplesPerOutput(const SimulationOptions& o) {
  return std::max(1L, static_cast<long>(std::llround(o.output_dt / o.control_period)));
}

}  // namespace

double lastOutputTime(const SimulationOptions& o) {
  if (o.mode == SimulationOptions::Mode::Continuous)
    return o.t0 + static_cast<double>(numOutputs(o)) * o.output_dt;
  const long every = samplesPerOutput(o);
  return o.t0 + static_cast<double>(numSamples(o) / every * every) * o.control_period;
}

SimulationResult simulateContinuous(ConstrainedDynamics& dyn, Controller& ctrl,
                                    ReferenceGenerator& reference, Reference ref, const Vector& q0,
                                    const Vector& qd0, const SimulationOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const int n = dyn.nq(), r = dyn.dim(), l = ctrl.numParameters(), nz = ctrl.stateSize();
  SimulationResult res;
  res.log = TrajectoryLog(logColumns(n, r, l, ctrl));
  res.log.attach(opt.log_sink, opt.keep_log);
  const long nout = numOutputs(opt);
  res.log.reserve(nout + 1);
  RowWriter writer(res.log, ctrl);
  ManifoldProjector projector(dyn.constraint());
  OdeIntegrator integ(opt.integrator);

  // x = [q; qd; z]
  OdeIntegrator::State x(static_cast<size_t>(2 * n + nz));
  Eigen::Map<Vector> xq(x.data(), n), xqd(x.data() + n, n), xz(x.data() + 2 * n, nz);
  xq = q0;
  xqd = qd0;
  ctrl.initialState(opt.t0, xz);
  Vector tau(n), zdot(nz), qdd(n), lambda(r);
  CallTimer timed(res);

  // the reference once per distinct instant (RK4's two middle stages share theirs, a step's last
  // stage is often the next one's first): a generator fills the same ref for the same t
  double ref_t = std::numeric_limits<double>::quiet_NaN();
  Status ref_status = Status::Ok;
  auto referenceAt = [&](double t) {
    if (!(t == ref_t)) {
      ref_status = reference.evaluate(t, ref);
      ref_t = t;
    }
    return ref_status;
  };

  // force measurement: the multiplier of the last accepted step (see simulation.hpp)
  const bool sensing = ctrl.usesForceMeasurement();
  std::unique_ptr<ForceSensor> sensor;
  double t_read = opt.t0;
  if (sensing) {
    sensor = std::make_unique<ForceSensor>(r, opt.force_sensor);
    const Vector zero = Vector::Zero(n);
    const Status s0 = dyn.solve(opt.t0, xq, xqd, zero, qdd, lambda);
    if (s0 != Status::Ok) {
      fail(res, s0, opt.t0, "initial force reading");
      return res;
    }
    sensor->reset(lambda);
    ctrl.setForceMeasurement(sensor->last());
  }
  auto readForce = [&](const VectorCRef& q, const VectorCRef& qd, const VectorCRef& z, double t) {
    Status st = referenceAt(t);
    if (st == Status::Ok) st = ctrl.evaluate(t, q, qd, ref, z, tau, zdot);
    if (st == Status::Ok) st = dyn.solve(t, q, qd, tau, qdd, lambda);
    if (st != Status::Ok) return st;
    ctrl.setForceMeasurement(sensor->measure(t - t_read, lambda));
    t_read = t;
    return Status::Ok;
  };

  // RK4: OdeIntegrator's steps written out on x (rk4_step.hpp), and the two-link on its table
  // projected in scalars (two_link_table_projection.hpp), whose angles at x serve the solve at x
  // (a step's first stage, the row): the same bits, without std::function or vector algebra
  const bool rk4 = opt.integrator.kind == IntegratorOptions::Kind::Rk4;
  const auto* table = dynamic_cast<const PlanarWorktable*>(&dyn.constraint());
  const bool scalar_table = dyn.twoLinkTable() && table != nullptr && table->nq() == 2;
  sim_detail::TwoLinkTableProjection table_proj{scalar_table ? table->lengths()[0] : 0.0,
                                                scalar_table ? table->lengths()[1] : 0.0,
                                                scalar_table ? table->height() : 0.0};
  double trig[4] = {0, 0, 0, 0}, phi_x = 0.0;  // of x's q when at_angles
  bool at_angles = false;
  auto solveAt = [&](double t, const VectorCRef& q, const VectorCRef& qd, VectorRef qdd) {
    if (at_angles && q.data() == x.data())
      return dyn.solveAtAngles(t, q, qd, tau, qdd, lambda, trig);
    return dyn.solve(t, q, qd, tau, qdd, lambda);
  };
  auto rhsAt = [&](const double* s, double* ds, double t) {
    Eigen::Map<const Vector> q(s, n), qd(s + n, n), z(s + 2 * n, nz);
    Eigen::Map<Vector> dq(ds, n), dqd(ds + n, n), dz(ds + 2 * n, nz);
    Status st = referenceAt(t);
    if (st != Status::Ok) return st;
    st = timed([&] { return ctrl.evaluate(t, q, qd, ref, z, tau, dz); });
    if (st != Status::Ok) return st;
    dq = qd;
    return solveAt(t, q, qd, dqd);
  };
  auto rhs = [&](const OdeIntegrator::State& s, OdeIntegrator::State& ds, double t) {
    return rhsAt(s.data(), ds.data(), t);
  };
  auto post = [&](OdeIntegrator::State& s, double t) {
    Eigen::Map<Vector> q(s.data(), n), qd(s.data() + n, n), z(s.data() + 2 * n, nz);
    ctrl.normalize(z);
    at_angles = false;
    if (!bounded(q, opt.divergence_bound) || !bounded(qd, opt.divergence_bound))
      return Status::Diverged;
    if (opt.project && rk4 && scalar_table) {
      const Status st = table_proj.project(s.data(), s.data() + n);
      if (st != Status::Ok) return st;
      const auto& p = table_proj;
      trig[0] = p.c1, trig[1] = p.s1, trig[2] = p.c12, trig[3] = p.s12, phi_x = p.phi();
      at_angles = true;
    } else if (opt.project) {
      Status st = projector.projectConfiguration(q);
      if (st == Status::Ok) st = projector.projectVelocity(q, qd);
      if (st != Status::Ok) return st;
    }
    return sensing ? readForce(q, qd, z, t) : Status::Ok;
  };
  std::vector<double> stages(rk4 ? 5 * x.size() : 0);
  long rk4_steps = 0;
  double rk4_min = std::numeric_limits<double>::infinity();
  auto integrate = [&](double t0, double t1) {
    if (!rk4) return integ.integrate(x, t0, t1, rhs, post);
    // OdeIntegrator::integrate's RK4: fixed steps, the last one landing on t1
    double h = 0.0;
    auto post_raw = [&](double*, double t) { return post(x, t); };  // the state stepped is x
    const Status st =
        sim_detail::rk4Integrate(x.data(), static_cast<int>(x.size()), t0, t1, opt.integrator.dt,
                                 rhsAt, post_raw, stages.data(), rk4_steps, h);
    if (st != Status::Ok) return st;
    rk4_min = std::min(rk4_min, h);
    return Status::Ok;
  };
  auto steps = [&] { return integ.steps() + rk4_steps; };
  // the row at time t: the law re-evaluated at the state (it is a function of the state)
  auto record = [&](double t) {
    Status st = referenceAt(t);
    if (st == Status::Ok) st = timed([&] { return ctrl.evaluate(t, xq, xqd, ref, xz, tau, zdot); });
    if (st == Status::Ok) st = solveAt(t, xq, xqd, qdd);
    if (st == Status::Ok && !bounded(tau, opt.divergence_bound)) st = Status::Diverged;
    const double phi = at_angles ? std::abs(phi_x) : projector.residual(xq);
    if (st == Status::Ok) writer.write(t, xq, xqd, ref, lambda, xz, tau, phi);
    return st;
  };

  double t = opt.t0;
  Status st = record(t);
  if (st != Status::Ok) {
    fail(res, st, t, "initial state");
    return res;
  }
  for (long k = 1; k <= nout; ++k) {
    const double t_out = opt.t0 + static_cast<double>(k) * opt.output_dt;
    // integrate to the output instant, stopping at each controller event on the way
    while (t < t_out) {
      double t_stop = t_out;
      const double te = ctrl.nextEventTime();
      const double tol = 1e-9 * opt.output_dt;
      if (te <= t + tol) {
        ctrl.applyEvent(xz);
        continue;
      }
      if (te < t_out - tol) t_stop = te;
      st = integrate(t, t_stop);
      if (st != Status::Ok) {
        fail(res, st, t, "integration", &ctrl);
        res.steps = steps();
        return res;
      }
      t = (t_stop == t_out) ? t_out : t_stop;
      if (te <= t + tol) ctrl.applyEvent(xz);
    }
    st = record(t);
    if (st != Status::Ok) {
      fail(res, st, t, "output", &ctrl);
      res.steps = steps();
      return res;
    }
    if (opt.progress) opt.progress(static_cast<double>(k) / nout);
  }
  res.t_end = t;
  res.steps = steps();
  res.rejected = integ.rejected();
  res.min_step = std::min(integ.minStepTaken(), rk4_min);
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

SimulationResult simulateSampled(Plant& plant, Controller& ctrl, ReferenceGenerator& reference,
                                 Reference ref, const Vector& q0, const Vector& qd0,
                                 const SimulationOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const int n = plant.nq(), r = plant.numMultipliers(), l = ctrl.numParameters();
  SimulationResult res;
  res.log = TrajectoryLog(logColumns(n, r, l, ctrl));
  res.log.attach(opt.log_sink, opt.keep_log);
  SampledController sampled(ctrl, opt.control_period);
  sampled.setGuard(opt.guard);
  const long nsamples = numSamples(opt);
  const long every = samplesPerOutput(opt);
  res.log.reserve(nsamples / every + 1);
  RowWriter writer(res.log, ctrl);

  Status st = plant.reset(opt.t0, q0, qd0);
  if (st != Status::Ok) {
    fail(res, st, opt.t0, "plant reset");
    return res;
  }
  sampled.reset(opt.t0);
  Vector tau = Vector::Zero(n), lambda(r), z_before(ctrl.stateSize()), lambda_read(r);
  const bool sensing = ctrl.usesForceMeasurement();
  std::unique_ptr<ForceSensor> force_sensor;
  if (sensing) force_sensor = std::make_unique<ForceSensor>(r, opt.force_sensor);
  // the encoders: the controller reads these, the log keeps the truth
  const bool sensed = !opt.sensor.ideal();
  JointSensor sensor(n, opt.sensor);
  CallTimer timed(res);

  for (long k = 0; k <= nsamples; ++k) {
    const double t = opt.t0 + static_cast<double>(k) * opt.control_period;
    st = reference.evaluate(t, ref);
    // the force sensor's reading: the multiplier now under the torque held over the last sample
    // (tau is still that torque; zero before the first sample)
    if (sensing && st == Status::Ok) {
      st = plant.multipliers(tau, lambda_read);
      if (st == Status::Ok) {
        if (k == 0)
          force_sensor->reset(lambda_read);
        else
          force_sensor->measure(opt.control_period, lambda_read);
        ctrl.setForceMeasurement(force_sensor->last());
      }
    }
    // one controller sample on what the encoders read
    z_before = sampled.state();
    if (sensed) {
      if (k == 0)
        sensor.reset(plant.q(), plant.qd());
      else
        sensor.sample(plant.q(), plant.qd(), opt.control_period);
    }
    const Vector& q_read = sensed ? sensor.q() : plant.q();
    const Vector& qd_read = sensed ? sensor.qd() : plant.qd();
    if (st == Status::Ok) st = timed([&] { return sampled.update(t, q_read, qd_read, ref, tau); });
    ++res.controller_updates;
    if (st == Status::Ok && !bounded(tau, opt.divergence_bound)) st = Status::Diverged;
    res.faults = sampled.counters();
    if (st != Status::Ok) {
      fail(res, st, t, "controller", &ctrl, opt.control_period);
      res.steps = plant.steps();
      return res;
    }
    if (k % every == 0) {
      st = plant.multipliers(tau, lambda);
      if (st != Status::Ok) {
        fail(res, st, t, "plant multipliers");
        res.steps = plant.steps();
        return res;
      }
      writer.write(t, plant.q(), plant.qd(), ref, lambda, z_before, tau,
                   plant.constraintResidual());
    }
    if (k == nsamples) break;
    st = plant.advance(opt.control_period, tau);
    if (st == Status::Ok &&
        (!bounded(plant.q(), opt.divergence_bound) || !bounded(plant.qd(), opt.divergence_bound)))
      st = Status::Diverged;
    if (st != Status::Ok) {
      fail(res, st, t, "plant integration", &ctrl, opt.control_period);
      res.steps = plant.steps();
      return res;
    }
    if (opt.progress && k % 50 == 0) opt.progress(static_cast<double>(k) / nsamples);
  }
  res.t_end = opt.t0 + opt.duration;
  res.steps = plant.steps();
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace apfc
