// A simulated force sensor reading the constraint multipliers lambda (r), for the controllers that
// use a force measurement (reduced_state, adaptive_sensor; docs/baselines.md):
//
//   y_dot = 2 pi f_c (lambda - y)            first-order low pass, bandwidth f_c (none when 0)
//   lambda_meas = y + b + n,  n ~ N(0, sigma^2) per reading, independent per component
//
// Each reading advances the filter over the time dt since the previous one, exactly for an input
// held over dt: y += (1 - exp(-2 pi f_c dt)) (lambda - y). The noise comes from a seeded
// std::mt19937_64, so a run is reproducible; reset() restarts the sequence.
// Lifecycle: construct (validates, sizes, may throw), reset(), then measure() in the loop:
// real-time safe (no allocation, no exceptions, no I/O).
#pragma once

#include <cstdint>
#include <random>

#include "apfc/core/types.hpp"

namespace apfc {

struct ForceSensorParams {
  double bandwidth = 100.0;  // low-pass cut-off f_c [Hz], >= 0 (0: no filter, the raw multiplier)
  double noise_std = 0.0;    // white-noise standard deviation sigma per reading [N], >= 0
  double bias = 0.0;         // constant offset b added to every component [N], finite
  std::uint64_t seed = 1;    // seed of the noise sequence

  // Throws std::invalid_argument naming the first field out of range ("force_sensor.KEY: ...").
  void validate() const;
};

class ForceSensor {
 public:
  // r: number of multipliers read. May throw (validation).
  ForceSensor(int r, const ForceSensorParams& params);

  int dim() const { return r_; }
  const ForceSensorParams& params() const { return prm_; }
  // Filter at steady state on lambda0 (r), noise sequence restarted from the seed.
  void reset(const VectorCRef& lambda0) noexcept;
  // One reading of the true multipliers lambda (r), dt >= 0 after the previous one [s].
  // Returns the measurement (valid until the next call). Real-time safe.
  const Vector& measure(double dt, const VectorCRef& lambda) noexcept;
  // The last measurement (r).
  const Vector& last() const { return meas_; }
  // The filter gain 1 - exp(-2 pi f_c dt) of one reading after dt (1 without a filter, f_c = 0).
  static double filterGain(double bandwidth, double dt) noexcept;

 private:
  int r_;
  ForceSensorParams prm_;
  Vector y_, meas_;  // filter state and last measurement (r each)
  std::mt19937_64 gen_;
  std::normal_distribution<double> normal_;
};

}  // namespace apfc
