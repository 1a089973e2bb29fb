// A contact task as a sequence of phases (issue 12, docs/contact-tasks.md): free motion,
// excitation for identification, a hold that calibrates the contact detector, a guarded approach
// along the surface normal, a force ramp, pressing along a path, release and retract.
//
// Two laws run it: a FreeSpaceController (Slotine-Li) in the free phases and any constrained
// Controller (e.g. PaperController with the model multiplier and composite adaptation) in Ramp,
// Press and Release. The contact detector (ContactDetector on the residual of a
// FreeMomentumObserver, both at the active law's theta_hat) fires the events.
//
// Transitions:
//   Move, Excite, Hold      -> next   on time elapsed (with calibrate: the detector's window)
//   Approach                -> next   on contact detected; aborts on its duration (a timeout)
//   Ramp                    -> next   on time elapsed (force reached is logged); lambda_d rises
//                                     smoothly from the detected force to the phase's lambda_d
//   Press                   -> next   on time elapsed; on contact lost: the loss policy
//   Release                 -> next   on time elapsed (lambda_d ramped down), then free-space law
//   Retract                 -> next   on distance covered (contact release is logged)
// Contact loss while pressing: lambda_hat - b below loss_fraction * lambda_d (or the detector's
// release). After a step of the true force from lambda_d to 0, the observer's first-order lag
// declares it after ln(1 / loss_fraction) / K_O (3.6 ms at 0.7 and K_O = 100 1/s), plus the
// encoder's velocity filter and a sample.
// Loss policy (stated): Stop. A loss detected while pressing logs ContactLost, switches to the
// free-space law at once (no blend) and runs the first Retract phase after Press from the current
// pose; the task then ends, aborted(). Without a later Retract the arm holds its pose.
//
// Bumpless switch. At a change of law both laws run for blend_time and the torque is
//   tau = (1 - beta) tau_from + beta tau_to,   beta = (1 - cos(pi t_b / blend_time)) / 2,
// so the switch adds at most |tau_to - tau_from|_inf * pi h / (2 blend_time) to any one sample's
// torque step. theta_hat carries across: into the constrained law's state through the StateSeeder
// (theta_hat, q, qd, t, z) -> z, back into the free-space law's by setThetaHat.
//
// Lifecycle: the constructor validates and sizes everything (throws std::invalid_argument);
// reset() and update() are real-time safe.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "apfc/constraint/constraint.hpp"
#include "apfc/control/free_space_controller.hpp"
#include "apfc/control/task_guard.hpp"
#include "apfc/estimation/contact_detector.hpp"
#include "apfc/estimation/free_identification.hpp"
#include "apfc/estimation/free_momentum_observer.hpp"
#include "apfc/trajectory/fourier_excitation.hpp"
#include "apfc/trajectory/normal_move.hpp"

namespace apfc {

struct TaskPhase {
  enum class Kind { Move, Excite, Hold, Approach, Ramp, Press, Release, Retract };
  Kind kind = Kind::Hold;
  std::string name;
  double duration = 0.0;   // [s]: Move, Hold, Ramp, Press, Release; Approach: its timeout
  Vector q_target;         // Move: joint target (n), reached by a quintic at rest
  bool calibrate = false;  // Move, Hold: calibrate the detector on this phase's samples after
                           // `settle`; consecutive calibrating phases form one window, whose
                           // thresholds are set when the last of them ends
  double settle = 0.0;     // Move, Hold: [s]
  double speed = 0.0;      // Approach, Retract: tool speed [m/s]
  double distance = 0.0;   // Retract: [m]
  double lambda_d = 0.0;   // Ramp: the force reached [N]; Release: the force ramped down to [N]
};

struct TaskPhasesParams {
  std::vector<TaskPhase> phases;
  double period = 1e-3;          // control period h [s]
  double blend_time = 0.02;      // crossfade of a switch of laws [s], >= period
  Vector normal;                 // approach direction in the tool-point space (m), tool -> surface
  double observer_gain = 200.0;  // K_O of the detector's observer [1/s]
  ContactDetectorParams detector;
  double force_reached_fraction = 0.95;  // ForceReached when lambda_hat >= this * lambda_d
  double loss_fraction = 0.7;  // Press: a contact loss when lambda_hat - b < this * lambda_d, or
                               // on the detector's release; in [0, 1)
  // false: theta_hat is held in the constrained phases at its value at the switch (in contact the
  // weight along the normal cannot be told from the contact force, docs/contact-tasks.md)
  bool adapt_in_contact = true;
  // Excite: least-squares identification over the phase (estimation/free_identification.hpp),
  // its estimate written into the free-space law's theta_hat at the phase's end
  bool identify = false;
  FreeIdentificationParams identification;
  // false: after that identification the free-space law's theta_hat is held (no more gradient
  // adaptation, which drifts along what the motion after the excitation does not excite)
  bool adapt_after_identification = true;
  // the free-space law's theta_hat moves to the estimate smoothly over this time [s] (> 0)
  double identification_blend = 0.2;
  NormalMoveParams approach_move;  // IK and smoothing of Approach (speed: the phase's)
  NormalMoveParams retract_move;   // IK and smoothing of Retract (speed, distance: phase's)
};

struct TaskEvent {
  enum class Kind {
    PhaseStart,       // value: phase index
    Calibrated,       // value: the contact threshold [N]
    Identified,       // value: the condition number of the least-squares regressor
    ContactDetected,  // value: lambda_hat - bias [N]
    ForceReached,     // value: lambda_hat [N]
    ContactReleased,  // value: lambda_hat - bias [N]
    ContactLost,      // a release while pressing (the loss policy runs)
    SwitchToConstrained,
    SwitchToFree,
    Aborted,  // value: phase index
    Done
  };
  double t = 0.0;
  Kind kind = Kind::PhaseStart;
  int phase = -1;
  double value = 0.0;
};
const char* toString(TaskEvent::Kind kind) noexcept;

// Writes theta_hat (and the initial state at (q, qd, t)) into the constrained law's state z.
using StateSeeder = std::function<void(const Vector& theta_hat, const Vector& q, const Vector& qd,
                                       double t, VectorRef z)>;

class TaskPhases {
 public:
  // Every object must outlive the task. constraint: the surface (its first Jacobian row is the
  // normal the detector projects on); kinematics: the tool point of Approach and Retract;
  // excitation: required when a phase is Excite; path: the constrained reference of Ramp, Press
  // and Release, evaluated at the time since Press started (0 before, its end after).
  TaskPhases(const TaskPhasesParams& params, FreeSpaceController& free, Controller& constrained,
             StateSeeder seeder, const RobotModel& model, const HolonomicConstraint& constraint,
             PointKinematics& kinematics, FourierExcitation* excitation, ReferenceGenerator* path);

  // Starts the first phase at t0 from (q0, qd0) under the free-space law. Real-time safe.
  void reset(double t0, const VectorCRef& q0, const VectorCRef& qd0) noexcept;
  // One control sample at t with the joint readings: the torque for [t, t + h). Real-time safe.
  Status update(double t, const VectorCRef& q, const VectorCRef& qd, VectorRef tau) noexcept;

  int phase() const { return phase_; }  // index into params().phases; size() when done
  bool done() const { return phase_ >= static_cast<int>(p_.phases.size()); }
  bool aborted() const { return aborted_; }
  bool constrainedActive() const { return con_active_; }
  double blend() const { return beta_; }            // weight of the constrained law in tau
  double lambdaHat() const { return lambda_det_; }  // the detector's normal force estimate [N]
  double lambdaDesired() const { return con_ref_.lambda_d.size() ? con_ref_.lambda_d[0] : 0.0; }
  const Vector& thetaHat() const { return theta_; }
  const Reference& freeReference() const { return free_ref_; }
  const Reference& constrainedReference() const { return con_ref_; }
  const ContactDetector& detector() const { return det_; }
  const FreeMomentumObserver& observer() const { return obs_; }
  const FreeIdentification& identification() const { return ident_; }
  bool identified() const { return identified_; }
  // The events so far, in time order (at most kMaxEvents kept; eventCount() counts all).
  static constexpr int kMaxEvents = 128;
  int eventCount() const { return n_events_; }
  const TaskEvent& event(int i) const { return events_[static_cast<size_t>(i)]; }
  const TaskPhasesParams& params() const { return p_; }
  // The sample guard (control/task_guard.hpp): torque limits, safe torque, watchdog, as
  // SampledController's. setGuard allocates and throws std::invalid_argument on bad options.
  void setGuard(const SampleGuardOptions& options) { guard_.setOptions(options); }
  const TaskGuard& guard() const { return guard_; }

 private:
  void log(double t, TaskEvent::Kind kind, double value = 0.0) noexcept;
  void enter(int phase, double t, const VectorCRef& q) noexcept;
  void startSwitch(bool to_constrained, double t, const VectorCRef& q,
                   const VectorCRef& qd) noexcept;
  Status freeReference(double t) noexcept;
  Status constrainedReference(double t) noexcept;
  const TaskPhase& current() const { return p_.phases[static_cast<size_t>(phase_)]; }

  TaskPhasesParams p_;
  FreeSpaceController& free_;
  Controller& con_;
  StateSeeder seed_;
  const HolonomicConstraint& constraint_;
  std::unique_ptr<ConstraintData> cdata_;
  FourierExcitation* excite_;
  ReferenceGenerator* path_;
  FreeMomentumObserver obs_;
  ContactDetector det_;
  FreeIdentification ident_;
  TaskGuard guard_;
  NormalMove approach_, retract_;
  int n_, r_;
  Vector z_free_, zd_free_, z_con_, zd_con_, z_free_keep_, z_con_keep_, tau_free_, tau_con_,
      tau_prev_, theta_, q_from_, qv_, qdv_, theta_switch_, theta_ls_, theta_from_;
  Matrix J_;
  Reference free_ref_, con_ref_, path_ref_;
  int phase_ = 0;
  double t_phase_ = 0.0, t_press_ = -1.0, t_path_end_ = 0.0, lambda_from_ = 0.0,
         lambda_target_ = 0.0;
  double t_blend_ = -1.0, beta_ = 0.0, lambda_det_ = 0.0, t_ident_ = -1.0;
  bool con_active_ = false, blending_ = false, first_ = true, aborted_ = false;
  bool force_reached_ = false, retract_stop_ = false, ident_start_ = false, identified_ = false;
  std::array<TaskEvent, kMaxEvents> events_{};
  int n_events_ = 0;
};

}  // namespace apfc
