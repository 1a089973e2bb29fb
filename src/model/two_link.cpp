#include "apfc/model/two_link.hpp"

#include <cmath>

namespace apfc {

namespace {

// C(q, qd) qd + G(q) (eq. 60) from the base parameters pi and sin q2: bias() and massAndBias()
void biasOf(const Eigen::Matrix<double, 5, 1>& pi, double g, double s2, const VectorCRef& q,
            const VectorCRef& qd, VectorRef h) {
  const double hh = pi[1] * s2;
  h[0] = -hh * (2.0 * qd[0] + qd[1]) * qd[1];
  h[1] = hh * qd[0] * qd[0];
  // out of gravity (the paper's horizontal table) the gravity terms and their cosines vanish
  if (g == 0.0) return;
  const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
  h[0] += g * (pi[3] * c1 + pi[4] * c12);
  h[1] += g * pi[4] * c12;
}

}  // namespace

TwoLinkModel::TwoLinkModel(const TwoLinkParams& params, TwoLinkParameterization parameterization)
    : p_(params), kind_(parameterization), k1_(params.I1 / params.m1), k2_(params.I2 / params.m2) {
  K_ << p_.lc1 * p_.lc1 + k1_, p_.l1 * p_.l1, 0.0, p_.l1 * p_.lc2, 0.0, p_.lc2 * p_.lc2 + k2_,
      p_.lc1, p_.l1, 0.0, p_.lc2;
  if (kind_ == TwoLinkParameterization::Masses) {
    theta_.resize(2);
    theta_ << p_.m1, p_.m2;
  } else {
    const Eigen::Matrix<double, 5, 1> pi =
        (Eigen::Matrix<double, 5, 1>() << p_.m1 * p_.lc1 * p_.lc1 + p_.I1 + p_.m2 * p_.l1 * p_.l1,
         p_.m2 * p_.l1 * p_.lc2, p_.m2 * p_.lc2 * p_.lc2 + p_.I2, p_.m1 * p_.lc1 + p_.m2 * p_.l1,
         p_.m2 * p_.lc2)
            .finished();
    theta_ = pi;
  }
}

int TwoLinkModel::numParameters() const { return kind_ == TwoLinkParameterization::Masses ? 2 : 5; }

std::vector<std::string> TwoLinkModel::parameterNames() const {
  if (kind_ == TwoLinkParameterization::Masses) return {"m1", "m2"};
  return {"pi1", "pi2", "pi3", "pi4", "pi5"};
}

std::unique_ptr<RobotData> TwoLinkModel::createData() const {
  auto d = std::make_unique<RobotData>();
  d->C.setZero(2, 2);
  d->g.setZero(2);
  return d;
}

Eigen::Matrix<double, 5, 1> TwoLinkModel::baseParameters(const VectorCRef& theta) const {
  Eigen::Matrix<double, 5, 1> pi;
  if (kind_ == TwoLinkParameterization::Masses) {
    // the masses enter linearly: I_i = m_i k_i
    const double m1 = theta[0], m2 = theta[1];
    pi << m1 * (p_.lc1 * p_.lc1 + k1_) + m2 * p_.l1 * p_.l1, m2 * p_.l1 * p_.lc2,
        m2 * (p_.lc2 * p_.lc2 + k2_), m1 * p_.lc1 + m2 * p_.l1, m2 * p_.lc2;
  } else {
    pi = theta.head<5>();
  }
  return pi;
}

void TwoLinkModel::mass(const VectorCRef& theta, const VectorCRef& q, RobotData&,
                        MatrixRef M) const {
  // eq. 60 written in the base parameters
  const auto pi = baseParameters(theta);
  const double c2 = std::cos(q[1]);
  M(0, 0) = pi[0] + pi[2] + 2.0 * pi[1] * c2;
  M(0, 1) = pi[2] + pi[1] * c2;
  M(1, 0) = M(0, 1);
  M(1, 1) = pi[2];
}

void TwoLinkModel::coriolis(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                            RobotData&, MatrixRef C) const {
  // eq. 60: Christoffel-consistent C, so Mdot - 2C is skew-symmetric
  const auto pi = baseParameters(theta);
  const double h = pi[1] * std::sin(q[1]);
  C(0, 0) = -h * qd[1];
  C(0, 1) = -h * (qd[0] + qd[1]);
  C(1, 0) = h * qd[0];
  C(1, 1) = 0.0;
}

void TwoLinkModel::gravity(const VectorCRef& theta, const VectorCRef& q, RobotData&,
                           VectorRef G) const {
  const auto pi = baseParameters(theta);
  const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
  G[0] = p_.g * (pi[3] * c1 + pi[4] * c12);
  G[1] = p_.g * pi[4] * c12;
}

void TwoLinkModel::bias(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                        RobotData&, VectorRef h) const {
  // C qd + G in closed form
  biasOf(baseParameters(theta), p_.g, std::sin(q[1]), q, qd, h);
}

void TwoLinkModel::massAndBias(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                               MatrixRef M, VectorRef h) const {
  // mass() then bias() (eq. 60) with pi, sin q2 and cos q2 shared
  const auto pi = baseParameters(theta);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  M(0, 0) = pi[0] + pi[2] + 2.0 * pi[1] * c2;
  M(0, 1) = pi[2] + pi[1] * c2;
  M(1, 0) = M(0, 1);
  M(1, 1) = pi[2];
  biasOf(pi, p_.g, s2, q, qd, h);
}

void TwoLinkModel::regressor(const VectorCRef& q, const VectorCRef& qd, const VectorCRef& v,
                             const VectorCRef& a, RobotData&, MatrixRef Y) const {
  TwoLinkAngles an;
  an.c2 = std::cos(q[1]);
  an.s2 = std::sin(q[1]);
  // out of gravity the gravity columns vanish without their cosines
  if (p_.g != 0.0) {
    an.c1 = std::cos(q[0]);
    an.c12 = std::cos(q[0] + q[1]);
  }
  regressorAt(an, qd, v, a, Y);
}

}  // namespace apfc
