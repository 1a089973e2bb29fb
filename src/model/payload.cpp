#include "apfc/model/payload.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/two_link.hpp"

namespace apfc {

void validatePayload(const Payload& p) {
  if (!std::isfinite(p.mass) || p.mass < 0.0)
    throw std::invalid_argument("payload.mass: expected finite >= 0");
  if (!p.com.allFinite()) throw std::invalid_argument("payload.com: expected finite");
  const Eigen::Matrix3d& I = p.inertia;
  if (!I.allFinite() || (I - I.transpose()).norm() > 1e-12 * (1.0 + I.norm()))
    throw std::invalid_argument("payload.inertia: expected a finite symmetric matrix");
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  const double tol = 1e-12 * (1.0 + ev.cwiseAbs().maxCoeff());
  if (ev.minCoeff() < -tol || ev[0] + ev[1] < ev[2] - tol)
    throw std::invalid_argument(
        "payload.inertia: expected positive semidefinite principal moments with I1 + I2 >= I3");
}

Vector payloadShift(const rbd::ChainRobotModel& model, const Payload& payload) {
  validatePayload(payload);
  const rbd::Chain& chain = model.chain();
  const int n = chain.nq();
  // the payload as a body in the tool frame, then in the last body's frame
  rbd::Body b;
  b.mass = payload.mass;
  b.com = payload.com;
  b.inertia = payload.inertia;
  const rbd::Body in_last = rbd::transformBody(b, chain.tipOffset());
  const int p_full = (model.options().friction ? 12 : 10) * n;
  Vector full = Vector::Zero(p_full);
  full.segment<10>(10 * (n - 1)) = rbd::inertialParameters(in_last);
  if (model.options().parameterisation == rbd::Parameterisation::Full) return full;
  Vector base(model.numParameters());
  rbd::fullToBase(model.baseParameters(), full, base);
  return base;
}

Vector payloadShift(const TwoLinkModel& model, const Payload& payload) {
  validatePayload(payload);
  if (model.parameterization() != TwoLinkParameterization::Base)
    throw std::invalid_argument(
        "payloadShift: the two-link arm absorbs a payload only in its base parameterisation");
  if (payload.com.y() != 0.0)
    throw std::invalid_argument("payload.com: the planar two-link model needs com.y = 0");
  // payload at x_p along link 2 (tool at l2): pi = [m1 (lc1^2 + k1) + m2 l1^2, m2 l1 lc2,
  // m2 lc2^2 + I2, m1 lc1 + m2 l1, m2 lc2] (two_link.hpp) gains the payload's terms
  const TwoLinkParams& a = model.params();
  const double m = payload.mass, x = a.l2 + payload.com.x();
  Vector d(5);
  d << m * a.l1 * a.l1, m * a.l1 * x, m * x * x + payload.inertia(2, 2), m * a.l1, m * x;
  return d;
}

}  // namespace apfc
