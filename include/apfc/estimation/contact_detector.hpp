// Sensorless contact detection from the generalized-momentum residual (De Luca and Mattone 2005;
// Haddadin et al., "Robot collisions: a survey on detection, isolation, and identification", 2017),
// projected onto the surface normal.
//
// Normal force estimate. The residual r (n) of FreeMomentumObserver estimates the external joint
// torque tau_ext = -J^T lambda (eq. 15, 19), J (1 x n) the surface's constraint Jacobian (its
// normal row nu^T J_p, J_p the tool Jacobian). Its component along J^T is
//   lambda_hat = -J r / (J J^T)                                  [N] (> 0: the tool presses)
// (the least-squares lambda of r = -J^T lambda; J^T lambda = r exactly once r = tau_ext).
//
// Threshold rule (calibrate(), after identification). Over a window of free motion with the
// encoder model on, the detector records lambda_hat and sets
//   b = mean(lambda_hat),   sigma = std(lambda_hat),
//   on  = max(k_on  sigma, on_floor),    off = max(k_off sigma, off_floor),    k_on > k_off
// (defaults k_on = 6, k_off = 3: for Gaussian noise one false sample in ~1e9 at 6 sigma). b is the
// bias left by the remaining parameter error at the approach pose; it is subtracted.
//
// Hysteresis. With d = lambda_hat - b: contact when d > on for `on_samples` consecutive samples,
// release when d < off for `off_samples` consecutive samples. Each change is an event with its
// time.
// update() is real-time safe (no allocation, no exceptions).
#pragma once

#include "apfc/core/types.hpp"

namespace apfc {

struct ContactDetectorParams {
  double k_on = 6.0;                  // contact threshold in noise standard deviations, > k_off
  double k_off = 3.0;                 // release threshold in noise standard deviations, > 0
  double on_floor = 0.05;             // smallest contact threshold [N], >= 0
  double off_floor = 0.02;            // smallest release threshold [N], >= 0, <= on_floor
  int on_samples = 1;                 // consecutive samples above `on` for a contact, >= 1
  int off_samples = 1;                // consecutive samples below `off` for a release, >= 1
  int min_calibration_samples = 100;  // calibrate() refuses fewer, >= 2
};

class ContactDetector {
 public:
  enum class Event { None, Contact, Release };

  // Throws std::invalid_argument naming the first bad field.
  explicit ContactDetector(const ContactDetectorParams& params = {});

  // lambda_hat = -J r / (J J^T) (J: first row of the constraint Jacobian, n). Real-time safe.
  static double normalForce(const VectorCRef& residual, const MatrixCRef& J) noexcept;

  // Calibration: clear, add samples of lambda_hat in free motion, then calibrate(): false (and
  // thresholds unchanged) with fewer than min_calibration_samples. Real-time safe.
  void beginCalibration() noexcept;
  void addCalibrationSample(double lambda_hat) noexcept;
  bool calibrate() noexcept;
  // Sets the thresholds directly (no calibration). Real-time safe.
  void setThresholds(double bias, double on, double off) noexcept;

  // One sample of lambda_hat at time t: the event it triggers (None, Contact, Release).
  Event update(double t, double lambda_hat) noexcept;
  // Forces the state (e.g. a task that starts in contact) without an event.
  void setInContact(bool in_contact) noexcept;

  bool inContact() const { return in_contact_; }
  bool calibrated() const { return calibrated_; }
  double bias() const { return bias_; }
  double noiseStd() const { return sigma_; }
  double onThreshold() const { return on_; }
  double offThreshold() const { return off_; }
  long calibrationSamples() const { return count_; }
  // lambda_hat - bias of the last update.
  double deviation() const { return dev_; }
  double lastContactTime() const { return t_contact_; }
  double lastReleaseTime() const { return t_release_; }
  const ContactDetectorParams& params() const { return p_; }

 private:
  ContactDetectorParams p_;
  // Welford's running mean and variance of the calibration window
  long count_ = 0;
  double mean_ = 0.0, m2_ = 0.0;
  bool calibrated_ = false;
  double bias_ = 0.0, sigma_ = 0.0, on_ = 0.0, off_ = 0.0, dev_ = 0.0;
  bool in_contact_ = false;
  int run_ = 0;
  double t_contact_ = -1.0, t_release_ = -1.0;
};

}  // namespace apfc
