// Closed-loop runs of a Controller on a constrained plant, in the two ways the paper's law can run:
//
//   continuous: the plant state (q, qd) and the controller state z in one ODE (as in the paper),
//               integrated by Boost.Odeint; (q, qd) projected onto the manifold after each step.
//   sampled:    the controller updates at a fixed period (SampledController), torque held in
//               between, the plant (any Plant back-end) integrated over each sample.
//
// A controller that usesForceMeasurement() reads the true multipliers through a ForceSensor
// (options.force_sensor) before each evaluation:
//   sampled:    at each sample, the plant's multipliers under the torque held over the last sample
//               (zero torque before the first), read over one control period;
//   continuous: the true lambda depends on the current torque (an algebraic loop), so the reading
//               is the multiplier at the last accepted integrator step: after each step, the law
//               is evaluated at the new state with the previous reading and the plant's lambda
//               under that torque is read (one step of lag, h = simulation.dt); it is held over the
//               next step. At t0 the sensor reads the multiplier under zero torque.
// The sensor filter is at steady state at its first reading.
//
// Each output instant appends one row to the log: t, q, dq, qd (desired), dqd, lambda (true),
// lambda_hat, lambda_d, theta_hat, tau, then Gamma (actuator), phi (|Phi|) and the controller's
// named signals.
#pragma once

#include <functional>
#include <string>

#include "apfc/control/controller.hpp"
#include "apfc/sim/constrained_dynamics.hpp"
#include "apfc/sim/force_sensor.hpp"
#include "apfc/sim/integrator.hpp"
#include "apfc/sim/joint_sensor.hpp"
#include "apfc/sim/log.hpp"
#include "apfc/sim/plant.hpp"
#include "apfc/trajectory/reference_generator.hpp"

namespace apfc {

struct SimulationOptions {
  enum class Mode { Continuous, Sampled } mode = Mode::Continuous;
  double t0 = 0.0;                 // start time [s]
  double duration = 20.0;          // [s], > 0
  double output_dt = 1e-3;         // logging period [s], > 0
  double control_period = 1e-3;    // sampled mode's controller period [s], > 0
  IntegratorOptions integrator;    // plant (and, continuous, controller) integration
  bool project = true;             // project (q, qd) onto the manifold after each step
  double divergence_bound = 1e6;   // |q|, |qd| or |tau| beyond this ends the run (Diverged)
  ForceSensorParams force_sensor;  // for controllers that use a force measurement
  // Sampled mode: what the controller reads of the joint state at each control instant (ideal by
  // default: the true state). The log keeps the true state.
  JointSensorParams sensor;
  // Sampled mode: the controller's torque limits, safe torque and watchdog (sample_guard.hpp).
  SampleGuardOptions guard;
  // Called now and then with the fraction of the simulated time done (from the loop, not in
  // real-time code): after every output row (continuous) or every 50 samples (sampled).
  std::function<void(double)> progress;
  // The log's rows also go to this sink as they are made (null: none), and are kept in
  // SimulationResult::log only if keep_log (a long run streams them instead).
  LogSink* log_sink = nullptr;
  bool keep_log = true;
};

// Time of the last row the run logs when it completes (the end of the metrics' windows).
double lastOutputTime(const SimulationOptions& options);

struct SimulationResult {
  Status status = Status::Ok;
  double t_end = 0.0;      // time reached (the failure time if status != Ok)
  std::string message;     // what went wrong, if anything
  long steps = 0;          // integrator steps
  long rejected = 0;       // rejected adaptive steps
  double min_step = 0.0;   // smallest integrator step taken [s]
  double wall_time = 0.0;  // [s]
  long controller_updates = 0;
  // Time spent inside the controller alone, measured in the loop with steady_clock around one in
  // 16 SampledController::update (sampled) or Controller::evaluate (continuous) calls, the others
  // counted at the mean of the timed ones [s], and the number of those calls.
  double controller_time_s = 0.0;
  long controller_calls = 0;
  // Sampled mode: the run-time faults the SampledController met (saturated samples, ...).
  FaultCounters faults;
  TrajectoryLog log;
  bool ok() const { return status == Status::Ok; }
};

// Continuous mode on the analytic plant.
SimulationResult simulateContinuous(ConstrainedDynamics& dynamics, Controller& controller,
                                    ReferenceGenerator& reference, Reference ref_template,
                                    const Vector& q0, const Vector& qd0,
                                    const SimulationOptions& options);

// Sampled mode on any plant. The plant is reset to (q0, qd0) at t0.
SimulationResult simulateSampled(Plant& plant, Controller& controller,
                                 ReferenceGenerator& reference, Reference ref_template,
                                 const Vector& q0, const Vector& qd0,
                                 const SimulationOptions& options);

}  // namespace apfc
