// What the joint encoders of a sampled controller read: quantisation, white noise and a pure delay
// applied to the true joint state at each control instant.
//
//   q_m(t_k)  = res * round((q(t_k) + w_q) / res),        res = 2 pi / counts_per_turn  [rad]
//   qd_m(t_k) = qd(t_k) + w_qd                            (velocity: direct)
//             = (q_m(t_k) - q_m(t_k-1)) / (t_k - t_k-1)   (velocity: difference of the counts)
//   qd_f(t_k) = qd_f(t_k-1) + dt / (T_f + dt) (qd_m(t_k) - qd_f(t_k-1))  (optional first-order
//               low-pass of time constant T_f, backward Euler; T_f = 0: none)
//   reading at t_k = (q_m, qd_m)(t_k-delay)
//
// with w_q ~ N(0, q_noise_std^2), w_qd ~ N(0, qd_noise_std^2) independent per joint and sample,
// drawn from a seeded std::mt19937_64 (the same seed gives the same readings). Before delay samples
// exist, the reading is the first sample (taken at reset). With the defaults the reading is the
// true state, bit for bit.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "apfc/core/types.hpp"

namespace apfc {

struct JointSensorParams {
  enum class Velocity { Direct, Difference };

  long counts_per_turn = 0;   // encoder counts per revolution, >= 0 (0: no quantisation)
  double q_noise_std = 0.0;   // std dev of the white noise added to q [rad], >= 0
  double qd_noise_std = 0.0;  // std dev of the white noise added to qd [rad/s], >= 0 (direct only)
  int delay_samples = 0;      // pure delay of the readings [control samples], 0..16
  Velocity velocity = Velocity::Direct;  // direct: true qd + noise; difference: of the counts
  double qd_filter_time_constant = 0.0;  // low-pass T_f on the velocity reading [s], >= 0 (0: none)
  std::uint64_t seed = 1;                // noise seed (std::mt19937_64)

  // Every violated bound, one "key: what" per entry (empty: valid).
  std::vector<std::string> violations() const;
  // True when the reading is the true state (no quantisation, no noise, no delay, direct).
  bool ideal() const;
};

class JointSensor {
 public:
  // n joints. Throws std::invalid_argument listing every violation of params.
  JointSensor(int n, const JointSensorParams& params);

  // Restarts the sensor on the state at the first control instant: reseeds the noise, fills the
  // delay line with this sample. Real-time safe.
  void reset(const VectorCRef& q, const VectorCRef& qd) noexcept;
  // One sample of the true state dt after the previous one [s]. Real-time safe.
  void sample(const VectorCRef& q, const VectorCRef& qd, double dt) noexcept;

  // The reading available now (n).
  const Vector& q() const { return q_out_; }
  const Vector& qd() const { return qd_out_; }
  const JointSensorParams& params() const { return p_; }

 private:
  void measure(const VectorCRef& q, const VectorCRef& qd, double dt, bool first) noexcept;
  double quantise(double x) const noexcept;

  JointSensorParams p_;
  int n_;
  double res_;  // quantisation step [rad], 0: none
  std::mt19937_64 gen_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Matrix q_line_, qd_line_;  // delay line, one column per sample (n x (delay + 1))
  int head_ = 0;             // column of the newest sample
  Vector q_prev_;            // previous quantised position (difference velocity)
  Vector qd_filt_;           // filtered velocity reading (n)
  Vector q_out_, qd_out_;
};

}  // namespace apfc
