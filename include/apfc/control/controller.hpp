// The controller interface: a control law with an internal state z, usable in continuous time
// (z integrated with the plant in one ODE, as in the paper) and sampled (SampledController).
//
// Lifecycle: construct (validates, sizes every buffer, may throw), then evaluate()/update() in the
// loop: real-time safe (no heap allocation, no exceptions, no I/O), trouble reported as a Status.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "apfc/control/sample_guard.hpp"
#include "apfc/core/types.hpp"
#include "apfc/trajectory/reference.hpp"

namespace apfc {

class Controller {
 public:
  virtual ~Controller() = default;

  virtual int nq() const = 0;
  // Number of multipliers r the controller estimates or regulates.
  virtual int numMultipliers() const = 0;
  // Length l of theta_hat (0 for a controller without parameter adaptation).
  virtual int numParameters() const = 0;
  // Length of the controller's state z.
  virtual int stateSize() const = 0;
  // The state at t0 (also resets any event schedule to start at t0).
  virtual void initialState(double t0, VectorRef z) = 0;

  // Joint torque tau (n) and the state derivative zdot at (t, q, qd, z). Real-time safe.
  virtual Status evaluate(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                          const VectorCRef& z, VectorRef tau, VectorRef zdot) noexcept = 0;

  // Discrete changes of z at scheduled instants (e.g. a new Taylor interval).
  virtual double nextEventTime() const { return std::numeric_limits<double>::infinity(); }
  virtual void applyEvent(VectorRef /*z*/) noexcept {}
  // Advances z over a sample of length h with zdot held (sampled mode). Default: explicit Euler.
  virtual void advance(double h, const VectorCRef& zdot, VectorRef z) const noexcept {
    z.noalias() += h * zdot;
  }
  // Keeps z in its domain after an integration step (e.g. eps >= eps_min).
  virtual void normalize(VectorRef /*z*/) const noexcept {}
  // One sample without a guard between its steps: evaluate() at z, then, when it returns Ok,
  // advance(h) and normalize() of z (SampledController's update when it neither checks the
  // outputs nor clamps the torque). A controller may run the three as one (the paper
  // controller's fixed-size path); the same operations in the same order. Real-time safe.
  virtual Status evaluateAndAdvance(double t, const VectorCRef& q, const VectorCRef& qd,
                                    const Reference& ref, double h, VectorRef z, VectorRef tau,
                                    VectorRef zdot) noexcept {
    const Status s = evaluate(t, q, qd, ref, z, tau, zdot);
    if (s != Status::Ok) return s;
    advance(h, zdot, z);
    normalize(z);
    return s;
  }
  // True when an evaluate() that returns Ok has checked that tau and zdot are finite (and fails
  // with NonFinite otherwise): SampledController then does not check them again.
  virtual bool checksFiniteOutputs() const { return false; }

  // Force measurement (controllers with a force sensor, docs/baselines.md). When
  // usesForceMeasurement(), the loop passes the sensor's reading of the multipliers (r) before
  // each evaluate(): sampled mode, the force at the sample under the torque held over the last
  // sample; continuous mode, the force at the last accepted integrator step (one step of lag).
  virtual bool usesForceMeasurement() const { return false; }
  virtual void setForceMeasurement(const VectorCRef& /*lambda_meas*/) noexcept {}

  // Signals of the last evaluate(), for logging: the multiplier estimate lambda_hat (r), the
  // desired multipliers in effect (r), the parameter estimate (l) read from z, the actuator torque
  // Gamma = B^-1 tau (n), and extra named scalars.
  virtual const Vector& lambdaHat() const = 0;
  // False for a law that forms no estimate of lambda (its lambdaHat() is then not an estimate
  // and comparisons report the estimation error as n/a).
  virtual bool estimatesMultipliers() const { return true; }
  virtual const Vector& lambdaDesired() const = 0;
  virtual void thetaHat(const VectorCRef& z, VectorRef theta_hat) const = 0;
  virtual const Vector& actuatorTorque() const = 0;
  virtual std::vector<std::string> signalNames() const { return {}; }
  virtual void signals(VectorRef /*out*/) const noexcept {}
  // After a failed evaluation or a diverged step: its cause named from the last evaluated state
  // (why: one line with the numbers), and the status that names it; Ok and why empty when no
  // cause is found. Ts: the control period (0: continuous). Not for the loop (allocates).
  virtual Status explainFailure(double /*Ts*/, std::string& /*why*/) const { return Status::Ok; }
};

// Runs a Controller at a fixed sample period: the adaptive laws are integrated over each sample
// and the torque is held between samples (how it runs on a real arm). Guards the law against
// run-time faults (sample_guard.hpp): non-finite measurements, a failing law, torque saturation
// with anti-windup, late or missed samples.
class SampledController {
 public:
  SampledController(Controller& controller, double period);

  // Torque limits, safe-torque damping and the watchdog's tolerance (allocates: call before the
  // loop). Throws std::invalid_argument on a wrong size or a non-positive limit.
  void setGuard(const SampleGuardOptions& options);
  const SampleGuardOptions& guard() const { return opt_; }

  // Resets the state to the controller's initial state at t0, and the fault counters.
  void reset(double t0);
  // One control sample: events due at t, the torque for [t, t + period), the state advanced to
  // t + period. Real-time safe: no allocation, no exceptions, no I/O. On a fault (see
  // sample_guard.hpp) tau is the bounded safe torque and the status says what failed.
  Status update(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                VectorRef tau) noexcept;

  const Vector& state() const { return z_; }
  double period() const { return h_; }
  Controller& controller() { return c_; }
  const SampleFaults& faults() const { return faults_; }
  const FaultCounters& counters() const { return counters_; }

 private:
  void safeTorque(VectorRef tau) noexcept;
  // Clamps tau to the limits; the number of joints clamped.
  int saturate(VectorRef tau) const noexcept;

  Controller& c_;
  double h_;
  Vector z_, zdot_;
  SampleGuardOptions opt_;
  Vector theta_keep_, qd_last_;
  double t_prev_ = 0.0, t_fault_ = 0.0;
  bool have_prev_ = false;
  bool outputs_checked_;  // c_.checksFiniteOutputs()
  SampleFaults faults_;
  FaultCounters counters_;
};

}  // namespace apfc
