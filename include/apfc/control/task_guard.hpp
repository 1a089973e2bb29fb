// The sample guard of a phased task (control/task_phases.hpp): what SampledController does for one
// law (control/sample_guard.hpp), for the task's two laws at once. Per sample:
//   watchdog      the sample's time against the last one's: late or missed samples counted;
//   measurement   a NaN or Inf in q or qd: the safe torque, Status::NonFinite, no state change;
//   law failure   a law's evaluation fails or the torque is not finite: the safe torque, its
//                 status, both laws' states as before the sample;
//   saturation    |tau_i| above torque_limit_i: clamped; with freeze_adaptation_on_saturation the
//                 active laws' theta_hat keep their values over that sample (anti-windup).
// The safe torque is -D qd_last exp(-t_fault / fault_decay), clamped to the limits.
// setOptions() validates and sizes (throws std::invalid_argument); the rest is real-time safe.
#pragma once

#include "apfc/control/sample_guard.hpp"

namespace apfc {

class TaskGuard {
 public:
  explicit TaskGuard(int n) : n_(n) { qd_last_.setZero(n); }

  void setOptions(const SampleGuardOptions& options);
  const SampleGuardOptions& options() const { return opt_; }
  void reset() noexcept;

  // The watchdog and the measurement check at the start of a sample: false for a non-finite
  // reading (then call safeTorque). Real-time safe.
  bool begin(double t, const VectorCRef& q, const VectorCRef& qd, double period) noexcept;
  // The safe torque after a fault (the law-failure count when law_failed). Real-time safe.
  void safeTorque(VectorRef tau, double period, bool law_failed) noexcept;
  // After the laws' torque: clamps tau to the limits; true when the laws' adaptation is to be
  // frozen over this sample. Real-time safe.
  bool saturate(VectorRef tau) noexcept;

  const SampleFaults& faults() const { return faults_; }
  const FaultCounters& counters() const { return counters_; }

 private:
  int clamp(VectorRef tau) const noexcept;

  int n_;
  SampleGuardOptions opt_;
  Vector qd_last_;
  double t_prev_ = 0.0, t_fault_ = 0.0;
  bool have_prev_ = false;
  SampleFaults faults_;
  FaultCounters counters_;
};

}  // namespace apfc
