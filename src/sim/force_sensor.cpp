#include "apfc/sim/force_sensor.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace apfc {

void ForceSensorParams::validate() const {
  if (!(bandwidth >= 0.0) || !std::isfinite(bandwidth))
    throw std::invalid_argument("force_sensor.bandwidth: expected a finite number >= 0 [Hz]");
  if (!(noise_std >= 0.0) || !std::isfinite(noise_std))
    throw std::invalid_argument("force_sensor.noise_std: expected a finite number >= 0 [N]");
  if (!std::isfinite(bias))
    throw std::invalid_argument("force_sensor.bias: expected a finite number [N]");
}

ForceSensor::ForceSensor(int r, const ForceSensorParams& params)
    : r_(r), prm_(params), y_(Vector::Zero(r)), meas_(Vector::Zero(r)), gen_(params.seed) {
  if (r < 1) throw std::invalid_argument("force sensor: expected at least one multiplier");
  prm_.validate();
}

void ForceSensor::reset(const VectorCRef& lambda0) noexcept {
  y_ = lambda0;
  meas_ = lambda0;
  gen_.seed(prm_.seed);
  normal_.reset();
}

double ForceSensor::filterGain(double bandwidth, double dt) noexcept {
  if (bandwidth == 0.0) return 1.0;
  return -std::expm1(-2.0 * M_PI * bandwidth * dt);
}

const Vector& ForceSensor::measure(double dt, const VectorCRef& lambda) noexcept {
  // real-time safe: sized buffers, no exceptions, no I/O
  // low pass, exact for lambda held over dt
  const double a = filterGain(prm_.bandwidth, dt);
  y_ += a * (lambda - y_);
  // bias and white noise
  meas_ = y_.array() + prm_.bias;
  if (prm_.noise_std > 0.0)
    for (int i = 0; i < r_; ++i) meas_[i] += prm_.noise_std * normal_(gen_);
  return meas_;
}

}  // namespace apfc
