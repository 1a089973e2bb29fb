#include "apfc/control/free_space_controller.hpp"

#include <stdexcept>
#include <string>

namespace apfc {
namespace {

void requirePositive(const Vector& v, int size, const char* name) {
  if (v.size() != size)
    throw std::invalid_argument(std::string("FreeSpaceController: ") + name + ": expected " +
                                std::to_string(size) + " entries, got " + std::to_string(v.size()));
  if (!v.allFinite() || (v.array() <= 0.0).any())
    throw std::invalid_argument(std::string("FreeSpaceController: ") + name +
                                ": every entry must be finite and > 0");
}

}  // namespace

FreeSpaceController::FreeSpaceController(const RobotModel& model, FreeSpaceControllerParams params)
    : model_(model), p_(std::move(params)), n_(model.nq()), l_(model.numParameters()) {
  requirePositive(p_.K_v, n_, "K_v");
  requirePositive(p_.Lambda, n_, "Lambda");
  requirePositive(p_.Gamma, l_, "Gamma");
  if (p_.theta_hat0.size() != l_ || !p_.theta_hat0.allFinite())
    throw std::invalid_argument("FreeSpaceController: theta_hat0: expected " + std::to_string(l_) +
                                " finite entries");
  const bool box = p_.theta_min.size() > 0 || p_.theta_max.size() > 0;
  if (box && (p_.theta_min.size() != l_ || p_.theta_max.size() != l_ ||
              (p_.theta_min.array() > p_.theta_hat0.array()).any() ||
              (p_.theta_max.array() < p_.theta_hat0.array()).any()))
    throw std::invalid_argument(
        "FreeSpaceController: theta_min, theta_max: expected l entries each with theta_min <= "
        "theta_hat0 <= theta_max");
  data_ = model_.createData();
  e_.setZero(n_);
  s_.setZero(n_);
  qr_d_.setZero(n_);
  qr_dd_.setZero(n_);
  tau_.setZero(n_);
  Y_.setZero(n_, l_);
}

void FreeSpaceController::initialState(double /*t0*/, VectorRef z) { z = p_.theta_hat0; }

Status FreeSpaceController::evaluate(double /*t*/, const VectorCRef& q, const VectorCRef& qd,
                                     const Reference& ref, const VectorCRef& z, VectorRef tau,
                                     VectorRef zdot) noexcept {
  // real-time safe: every buffer sized at construction
  // tracking errors and the reference velocity (eq. 24 with P = Lambda)
  e_ = q - ref.q;
  qr_d_ = ref.qd - p_.Lambda.cwiseProduct(e_);
  qr_dd_ = ref.qdd - p_.Lambda.cwiseProduct(qd - ref.qd);
  s_ = qd - qr_d_;
  // tau = Y theta_hat - K_v s (eq. 30 without force terms, Y = -Y1 of eq. 26)
  model_.regressor(q, qd, qr_d_, qr_dd_, *data_, Y_);
  tau_.noalias() = Y_ * z;
  tau_ -= p_.K_v.cwiseProduct(s_);
  // theta_hat_dot = -Gamma^-1 Y^T s (eq. 31)
  zdot.noalias() = Y_.transpose() * s_;
  zdot.array() /= -p_.Gamma.array();
  if (p_.theta_min.size() == l_) {
    for (int i = 0; i < l_; ++i)
      if ((z[i] <= p_.theta_min[i] && zdot[i] < 0.0) || (z[i] >= p_.theta_max[i] && zdot[i] > 0.0))
        zdot[i] = 0.0;
  }
  tau = tau_;
  if (!tau_.allFinite() || !zdot.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

void FreeSpaceController::normalize(VectorRef z) const noexcept {
  if (p_.theta_min.size() == l_) z = z.cwiseMax(p_.theta_min).cwiseMin(p_.theta_max);
}

}  // namespace apfc
