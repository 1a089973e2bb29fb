#include "apfc/estimation/contact_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace apfc {

ContactDetector::ContactDetector(const ContactDetectorParams& params) : p_(params) {
  auto bad = [](const char* what) {
    throw std::invalid_argument(std::string("ContactDetector: ") + what);
  };
  if (!(p_.k_off > 0.0) || !std::isfinite(p_.k_off)) bad("k_off: expected finite > 0");
  if (!(p_.k_on > p_.k_off) || !std::isfinite(p_.k_on)) bad("k_on: expected finite > k_off");
  if (!(p_.on_floor >= 0.0) || !std::isfinite(p_.on_floor)) bad("on_floor: expected >= 0");
  if (!(p_.off_floor >= 0.0) || p_.off_floor > p_.on_floor)
    bad("off_floor: expected 0 <= off_floor <= on_floor");
  if (p_.on_samples < 1) bad("on_samples: expected >= 1");
  if (p_.off_samples < 1) bad("off_samples: expected >= 1");
  if (p_.min_calibration_samples < 2) bad("min_calibration_samples: expected >= 2");
}

double ContactDetector::normalForce(const VectorCRef& residual, const MatrixCRef& J) noexcept {
  // lambda_hat = -J r / (J J^T): the least-squares multiplier of r = -J^T lambda (eq. 19)
  const double jj = J.row(0).squaredNorm();
  if (!(jj > 0.0)) return 0.0;
  return -J.row(0).dot(residual) / jj;
}

void ContactDetector::beginCalibration() noexcept {
  count_ = 0;
  mean_ = 0.0;
  m2_ = 0.0;
}

void ContactDetector::addCalibrationSample(double lambda_hat) noexcept {
  if (!std::isfinite(lambda_hat)) return;
  ++count_;
  const double d = lambda_hat - mean_;
  mean_ += d / static_cast<double>(count_);
  m2_ += d * (lambda_hat - mean_);
}

bool ContactDetector::calibrate() noexcept {
  if (count_ < p_.min_calibration_samples) return false;
  // b = mean, sigma = std; on = max(k_on sigma, on_floor), off = max(k_off sigma, off_floor)
  const double sigma = std::sqrt(m2_ / static_cast<double>(count_ - 1));
  setThresholds(mean_, std::max(p_.k_on * sigma, p_.on_floor),
                std::max(p_.k_off * sigma, p_.off_floor));
  sigma_ = sigma;
  return true;
}

void ContactDetector::setThresholds(double bias, double on, double off) noexcept {
  bias_ = bias;
  on_ = on;
  off_ = std::min(off, on);
  sigma_ = 0.0;
  calibrated_ = true;
  run_ = 0;
}

ContactDetector::Event ContactDetector::update(double t, double lambda_hat) noexcept {
  // real-time safe: hysteresis on d = lambda_hat - b with consecutive-sample counts
  dev_ = lambda_hat - bias_;
  if (!calibrated_) return Event::None;
  if (!in_contact_) {
    run_ = dev_ > on_ ? run_ + 1 : 0;
    if (run_ >= p_.on_samples) {
      in_contact_ = true;
      run_ = 0;
      t_contact_ = t;
      return Event::Contact;
    }
  } else {
    run_ = dev_ < off_ ? run_ + 1 : 0;
    if (run_ >= p_.off_samples) {
      in_contact_ = false;
      run_ = 0;
      t_release_ = t;
      return Event::Release;
    }
  }
  return Event::None;
}

void ContactDetector::setInContact(bool in_contact) noexcept {
  in_contact_ = in_contact;
  run_ = 0;
}

}  // namespace apfc
