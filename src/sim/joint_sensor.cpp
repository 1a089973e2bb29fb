#include "apfc/sim/joint_sensor.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace apfc {

namespace {
constexpr double kTwoPi = 6.283185307179586;  // one turn [rad]
}  // namespace

std::vector<std::string> JointSensorParams::violations() const {
  std::vector<std::string> v;
  auto bad = [&v](const char* key, const std::string& what, double got) {
    std::ostringstream os;
    os << key << ": expected " << what << ", got " << got;
    v.push_back(os.str());
  };
  if (counts_per_turn < 0)
    bad("sensor.counts_per_turn", ">= 0", static_cast<double>(counts_per_turn));
  if (!(q_noise_std >= 0.0) || !std::isfinite(q_noise_std))
    bad("sensor.q_noise_std", "a finite number >= 0", q_noise_std);
  if (!(qd_noise_std >= 0.0) || !std::isfinite(qd_noise_std))
    bad("sensor.qd_noise_std", "a finite number >= 0", qd_noise_std);
  if (!(qd_filter_time_constant >= 0.0) || !std::isfinite(qd_filter_time_constant))
    bad("sensor.velocity_filter", "a finite number >= 0", qd_filter_time_constant);
  if (delay_samples < 0 || delay_samples > 16)
    bad("sensor.delay_samples", "an integer in 0..16", delay_samples);
  return v;
}

bool JointSensorParams::ideal() const {
  return counts_per_turn == 0 && q_noise_std == 0.0 && qd_noise_std == 0.0 && delay_samples == 0 &&
         velocity == Velocity::Direct && qd_filter_time_constant == 0.0;
}

JointSensor::JointSensor(int n, const JointSensorParams& params)
    : p_(params),
      n_(n),
      res_(params.counts_per_turn > 0 ? kTwoPi / static_cast<double>(params.counts_per_turn) : 0.0),
      gen_(params.seed),
      q_line_(Matrix::Zero(n, params.delay_samples + 1)),
      qd_line_(Matrix::Zero(n, params.delay_samples + 1)),
      q_prev_(Vector::Zero(n)),
      qd_filt_(Vector::Zero(n)),
      q_out_(Vector::Zero(n)),
      qd_out_(Vector::Zero(n)) {
  if (n < 1) throw std::invalid_argument("JointSensor: expected n >= 1 joints");
  const auto v = params.violations();
  if (!v.empty()) {
    std::string msg = "JointSensor:";
    for (const auto& s : v) msg += " " + s + ";";
    throw std::invalid_argument(msg);
  }
}

double JointSensor::quantise(double x) const noexcept {
  return res_ > 0.0 ? res_ * std::round(x / res_) : x;
}

void JointSensor::reset(const VectorCRef& q, const VectorCRef& qd) noexcept {
  gen_.seed(p_.seed);
  normal_.reset();
  head_ = 0;
  measure(q, qd, 0.0, true);
  // the delay line starts full of the first sample
  for (int c = 1; c < q_line_.cols(); ++c) {
    q_line_.col(c) = q_line_.col(0);
    qd_line_.col(c) = qd_line_.col(0);
  }
  q_out_ = q_line_.col(0);
  qd_out_ = qd_line_.col(0);
}

void JointSensor::sample(const VectorCRef& q, const VectorCRef& qd, double dt) noexcept {
  const int cols = static_cast<int>(q_line_.cols());
  head_ = (head_ + 1) % cols;
  measure(q, qd, dt, false);
  // the oldest column is the reading delay_samples ago
  const int oldest = (head_ + 1) % cols;
  q_out_ = q_line_.col(oldest);
  qd_out_ = qd_line_.col(oldest);
}

void JointSensor::measure(const VectorCRef& q, const VectorCRef& qd, double dt,
                          bool first) noexcept {
  for (int i = 0; i < n_; ++i) {
    const double wq = p_.q_noise_std > 0.0 ? p_.q_noise_std * normal_(gen_) : 0.0;
    const double qm = quantise(q[i] + wq);
    double qdm;
    if (p_.velocity == JointSensorParams::Velocity::Difference && !first && dt > 0.0) {
      qdm = (qm - q_prev_[i]) / dt;
    } else {
      // direct reading (and the first sample of the difference, which has no predecessor)
      const double wqd = p_.qd_noise_std > 0.0 ? p_.qd_noise_std * normal_(gen_) : 0.0;
      qdm = qd[i] + wqd;
    }
    // the optional low-pass, started on the first reading
    const double tf = p_.qd_filter_time_constant;
    if (tf > 0.0) {
      qd_filt_[i] = first || !(dt > 0.0) ? qdm : qd_filt_[i] + dt / (tf + dt) * (qdm - qd_filt_[i]);
      qdm = qd_filt_[i];
    }
    q_prev_[i] = qm;
    q_line_(i, head_) = qm;
    qd_line_(i, head_) = qdm;
  }
}

}  // namespace apfc
