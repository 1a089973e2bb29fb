// Run-time faults of a sampled controller (SampledController) and what it does about them, all
// real-time safe (every buffer sized when the options are set):
//
//   non-finite measurement  a NaN or Inf in q or qd: update() returns Status::NonFinite, the
//                           law's state z is left as it was, and the torque is the safe torque;
//   law failure             evaluate() fails or gives a non-finite torque: its status (NonFinite
//                           for a non-finite torque), z left as it was, the safe torque;
//   saturation              |tau_i| above torque_limit_i (the URDF's effort): tau_i clamped; with
//                           freeze_adaptation_on_saturation (anti-windup) the parameter estimate
//                           theta_hat = z.head(l) keeps its value over that sample (the rest of z
//                           advances as usual). update() returns Ok;
//   late or missed sample   the sample's time is more than (1 + late_tolerance) periods after the
//                           previous one (the plant's clock jumped, samples were lost), or not
//                           after it at all: counted and reported (faults(), counters()); the
//                           law still advances by one period. update() returns Ok.
//
// The safe torque is tau = -D qd_last exp(-t_fault / fault_decay): damping D (fault_damping, per
// joint; empty: D = 0, i.e. zero torque) on the last finite velocity read, decaying with the time
// t_fault spent in the fault (one period per faulty sample), and clamped to the torque limits. It
// is bounded by |D_i qd_last_i| and never NaN.
//
// The finite checks are one reduction over the values checked (core/finite_sum.hpp); a
// controller whose evaluate() checks its own outputs (Controller::checksFiniteOutputs) is not
// checked again.
#pragma once

#include "apfc/core/types.hpp"

namespace apfc {

struct SampleGuardOptions {
  Vector torque_limit;  // per joint, > 0 (inf: none); empty: no limits
  bool freeze_adaptation_on_saturation = true;
  Vector fault_damping;       // per joint, >= 0 [N m s/rad]; empty: zero safe torque
  double fault_decay = 0.05;  // [s], > 0
  double late_tolerance = 0.5;
};

// What the last update() found.
struct SampleFaults {
  bool nonfinite_measurement = false;
  bool law_failed = false;
  int saturated_joints = 0;
  bool late = false;  // see above; also set for a time not after the previous sample's
  long missed = 0;    // whole periods skipped before this sample
  double gap = 0.0;   // time since the previous sample [s] (0 at the first)
  bool any() const { return nonfinite_measurement || law_failed || saturated_joints > 0 || late; }
};

// Counts over the updates since reset().
struct FaultCounters {
  long nonfinite_measurements = 0;
  long law_failures = 0;
  long saturated_samples = 0;
  long late_samples = 0;
  long missed_samples = 0;
  double max_gap = 0.0;  // [s]
};

}  // namespace apfc
