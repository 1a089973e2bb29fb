#include "apfc/constraint/worktable.hpp"

#include <cassert>
#include <cmath>
#include <cstring>

namespace apfc {

namespace {

// The sines and cosines of theta_i = q_1 + ... + q_i at the last q: phi, J, Jdot qd and J_s at
// one q (a KKT solve, a controller update) share them. theta_i, sin and cos as in tip(), so the
// same bits as evaluating them in each call.
struct WorktableData : ConstraintData {
  explicit WorktableData(int n) : q(Vector::Zero(n)), s(Vector::Zero(n)), c(Vector::Zero(n)) {}
  Vector q, s, c;
  bool valid = false;
};

const WorktableData& angles(const VectorCRef& q, ConstraintData& data) {
  assert(dynamic_cast<WorktableData*>(&data) != nullptr);
  auto& d = static_cast<WorktableData&>(data);
  const auto n = q.size();
  const std::size_t bytes = static_cast<std::size_t>(n) * sizeof(double);
  if (d.valid && std::memcmp(q.data(), d.q.data(), bytes) == 0) return d;
  double th = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    th += q[i];
    d.s[i] = std::sin(th);
    d.c[i] = std::cos(th);
  }
  d.q = q;
  d.valid = true;
  return d;
}

}  // namespace

PlanarWorktable::PlanarWorktable(std::vector<double> lengths, double y0)
    : l_(std::move(lengths)), y0_(y0) {}

std::unique_ptr<ConstraintData> PlanarWorktable::createData() const {
  return std::make_unique<WorktableData>(nq());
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

void PlanarWorktable::phi(const VectorCRef& q, ConstraintData& data, VectorRef phi) const {
  // eq. 61: tip height minus table height
  const WorktableData& a = angles(q, data);
  double y = 0.0;
  for (int i = 0; i < nq(); ++i) y += l_[i] * a.s[i];
  phi[0] = y - y0_;
}

void PlanarWorktable::jacobian(const VectorCRef& q, ConstraintData& data, MatrixRef J) const {
  // J_j = sum_{i >= j} l_i cos(theta_i), accumulated from the tip backwards
  const WorktableData& a = angles(q, data);
  const int n = nq();
  for (int i = 0; i < n; ++i) J(0, i) = l_[i] * a.c[i];
  for (int i = n - 2; i >= 0; --i) J(0, i) += J(0, i + 1);
}

void PlanarWorktable::jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
                             VectorRef out) const {
  const WorktableData& a = angles(q, data);
  double thd = 0.0, acc = 0.0;
  for (int i = 0; i < nq(); ++i) {
    thd += qd[i];
    acc -= l_[i] * a.s[i] * thd * thd;
  }
  out[0] = acc;
}

void PlanarWorktable::sensorJacobian(const VectorCRef& q, ConstraintData& data,
                                     MatrixRef Js) const {
  // eq. 63: J_e rows dx/dq and dy/dq, summed from the tip backwards
  const WorktableData& a = angles(q, data);
  const int n = nq();
  for (int i = 0; i < n; ++i) {
    Js(0, i) = -l_[i] * a.s[i];
    Js(1, i) = l_[i] * a.c[i];
  }
  for (int i = n - 2; i >= 0; --i) Js.col(i) += Js.col(i + 1);
}

}  // namespace apfc
