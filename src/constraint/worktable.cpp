#include "apfc/constraint/worktable.hpp"

#include <cmath>

namespace apfc {

PlanarWorktable::PlanarWorktable(std::vector<double> lengths, double y0)
    : l_(std::move(lengths)), y0_(y0) {}

std::unique_ptr<ConstraintData> PlanarWorktable::createData() const {
  return std::make_unique<ConstraintData>();
}

Eigen::Vector2d PlanarWorktable::tip(const VectorCRef& q) const {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double th = 0.0;
  for (int i = 0; i < nq(); ++i) {
    th += q[i];
    p[0] += l_[i] * std::cos(th);
    p[1] += l_[i] * std::sin(th);
  }
  return p;
}

void PlanarWorktable::phi(const VectorCRef& q, ConstraintData&, VectorRef phi) const {
  // eq. 61: tip height minus table height (the sines of tip() alone)
  double th = 0.0, y = 0.0;
  for (int i = 0; i < nq(); ++i) {
    th += q[i];
    y += l_[i] * std::sin(th);
  }
  phi[0] = y - y0_;
}

void PlanarWorktable::jacobian(const VectorCRef& q, ConstraintData&, MatrixRef J) const {
  // J_j = sum_{i >= j} l_i cos(theta_i), accumulated from the tip backwards
  const int n = nq();
  double th = 0.0;
  for (int i = 0; i < n; ++i) {
    th += q[i];
    J(0, i) = l_[i] * std::cos(th);
  }
  for (int i = n - 2; i >= 0; --i) J(0, i) += J(0, i + 1);
}

void PlanarWorktable::jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData&,
                             VectorRef out) const {
  double th = 0.0, thd = 0.0, acc = 0.0;
  for (int i = 0; i < nq(); ++i) {
    th += q[i];
    thd += qd[i];
    acc -= l_[i] * std::sin(th) * thd * thd;
  }
  out[0] = acc;
}

void PlanarWorktable::sensorJacobian(const VectorCRef& q, ConstraintData&, MatrixRef Js) const {
  // eq. 63: J_e rows dx/dq and dy/dq, summed from the tip backwards
  const int n = nq();
  double th = 0.0;
  for (int i = 0; i < n; ++i) {
    th += q[i];
    Js(0, i) = -l_[i] * std::sin(th);
    Js(1, i) = l_[i] * std::cos(th);
  }
  for (int i = n - 2; i >= 0; --i) Js.col(i) += Js.col(i + 1);
}

}  // namespace apfc
