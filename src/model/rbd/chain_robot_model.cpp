#include "apfc/model/rbd/chain_robot_model.hpp"

#include <cassert>
#include <stdexcept>
#include <utility>

#include "apfc/model/rbd/coriolis.hpp"
#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/momentum_regressor.hpp"
#include "apfc/model/rbd/regressor.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "apfc/model/rbd/slotine_li_products.hpp"

namespace apfc::rbd {

ChainRobotData::ChainRobotData(const Chain& chain_model, int num_full)
    : chain(chain_model),
      pi_full(Vector::Zero(num_full)),
      Y_full(Matrix::Zero(chain_model.nq(), num_full)),
      Y_full2(Matrix::Zero(chain_model.nq(), num_full)),
      yts_full(Vector::Zero(num_full)) {
  C = Matrix::Zero(chain_model.nq(), chain_model.nq());
  g = Vector::Zero(chain_model.nq());
}

ChainRobotModel::ChainRobotModel(std::shared_ptr<const Chain> chain, const Eigen::Vector3d& gravity,
                                 ChainRobotModelOptions options)
    : chain_(std::move(chain)), gravity_(gravity), options_(std::move(options)) {
  if (!chain_) throw std::invalid_argument("ChainRobotModel: null chain");
  if (!gravity_.allFinite()) throw std::invalid_argument("ChainRobotModel: non-finite gravity");
  const int n = chain_->nq();

  // the chain's own values in the full layout
  Vector full(numFull());
  full.head(10 * n) = chain_->inertialParameters();
  if (options_.friction) {
    for (int k = 0; k < n; ++k) {
      full(10 * n + 2 * k) = chain_->joint(k).damping;
      full(10 * n + 2 * k + 1) = chain_->joint(k).friction;
    }
  }

  options_.base.friction = options_.friction;  // the map's columns are the regressor's
  if (options_.parameterisation == Parameterisation::Base) {
    base_ = computeBaseParameters(*chain_, gravity_, options_.base);
    theta_.resize(base_.rank());
    fullToBase(base_, full, theta_);
  } else {
    theta_ = std::move(full);
  }
}

std::vector<std::string> ChainRobotModel::parameterNames() const {
  if (options_.parameterisation == Parameterisation::Base) return base_.names;
  return regressorParameterNames(chain_->nq(), options_.friction);
}

std::unique_ptr<RobotData> ChainRobotModel::createData() const {
  return std::make_unique<ChainRobotData>(*chain_, numFull());
}

Eigen::Ref<const Vector> ChainRobotModel::inertial(const VectorCRef& theta,
                                                   ChainRobotData& d) const {
  assert(theta.size() == numParameters());
  const int n10 = 10 * chain_->nq();
  if (options_.parameterisation == Parameterisation::Full) return theta.head(n10);
  baseToFull(base_, theta, d.pi_full);
  return d.pi_full.head(n10);
}

namespace {

ChainRobotData& chainData(RobotData& data) {
  assert(dynamic_cast<ChainRobotData*>(&data) != nullptr);
  return static_cast<ChainRobotData&>(data);
}

}  // namespace

void ChainRobotModel::mass(const VectorCRef& theta, const VectorCRef& q, RobotData& data,
                           MatrixRef M) const {
  ChainRobotData& d = chainData(data);
  crba(*chain_, d.chain, inertial(theta, d), q, M);
}

void ChainRobotModel::coriolis(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                               RobotData& data, MatrixRef C) const {
  ChainRobotData& d = chainData(data);
  coriolisMatrix(*chain_, d.chain, inertial(theta, d), q, qd, C);
}

void ChainRobotModel::gravity(const VectorCRef& theta, const VectorCRef& q, RobotData& data,
                              VectorRef G) const {
  ChainRobotData& d = chainData(data);
  generalizedGravity(*chain_, d.chain, inertial(theta, d), q, gravity_, G);
}

void ChainRobotModel::regressor(const VectorCRef& q, const VectorCRef& qd, const VectorCRef& qr_d,
                                const VectorCRef& qr_dd, RobotData& data, MatrixRef Y) const {
  assert(Y.rows() == nq() && Y.cols() == numParameters());
  ChainRobotData& d = chainData(data);
  const int n = chain_->nq();
  // the full regressor goes straight into Y, or into the workspace for the column selection
  const bool full = options_.parameterisation == Parameterisation::Full;
  MatrixRef Yf = full ? Y : MatrixRef(d.Y_full);
  jointTorqueRegressor(*chain_, d.chain, q, qd, qr_d, qr_dd, gravity_, Yf.leftCols(10 * n));
  if (options_.friction) frictionRegressor(qd, qr_d, Yf.rightCols(2 * n));
  if (!full) baseRegressor(base_, d.Y_full, Y);
}

void ChainRobotModel::regressorProducts(const VectorCRef& q, const VectorCRef& qd,
                                        const VectorCRef& qr_d, const VectorCRef& qr_dd,
                                        const VectorCRef& theta, const VectorCRef& s,
                                        RobotData& data, MatrixRef /*Y*/, VectorRef Ytheta,
                                        VectorRef Yts) const {
  assert(Ytheta.size() == nq() && Yts.size() == numParameters() && s.size() == nq());
  ChainRobotData& d = chainData(data);
  const int n = chain_->nq();
  const bool full = options_.parameterisation == Parameterisation::Full;
  // the full vector's Y^T s into Yts itself, or into the workspace for the base selection
  VectorRef ytsf = full ? Yts : VectorRef(d.yts_full);
  slotineLiProducts(*chain_, d.chain, inertial(theta, d), q, qd, qr_d, qr_dd, s, gravity_, Ytheta,
                    ytsf.head(10 * n));
  if (options_.friction) {
    // the friction columns of frictionRegressor(): tau_f,k = fv_k qr_d,k + fc_k sign(qd_k)
    const double* phi = full ? theta.data() + 10 * n : d.pi_full.data() + 10 * n;
    for (int k = 0; k < n; ++k) {
      const double sign = static_cast<double>((qd(k) > 0.0) - (qd(k) < 0.0));
      Ytheta(k) += phi[2 * k] * qr_d(k) + phi[2 * k + 1] * sign;
      ytsf(10 * n + 2 * k) = qr_d(k) * s(k);
      ytsf(10 * n + 2 * k + 1) = sign * s(k);
    }
  }
  if (full) return;
  // the base regressor's columns are Y_full's [b] (baseRegressor), so Y_b^T s = (Y_full^T s)[b]
  const int* b = base_.independent.data();
  for (int a = 0; a < base_.rank(); ++a) Yts(a) = d.yts_full(b[a]);
}

void ChainRobotModel::momentumRegressors(const VectorCRef& q, const VectorCRef& qd, RobotData& data,
                                         MatrixRef Phi, MatrixRef Xi) const {
  assert(Phi.rows() == nq() && Phi.cols() == numParameters());
  assert(Xi.rows() == nq() && Xi.cols() == numParameters());
  ChainRobotData& d = chainData(data);
  const int n = chain_->nq();
  const bool full = options_.parameterisation == Parameterisation::Full;
  MatrixRef Pf = full ? Phi : MatrixRef(d.Y_full);
  MatrixRef Xf = full ? Xi : MatrixRef(d.Y_full2);
  rbd::momentumRegressors(*chain_, d.chain, q, qd, gravity_, Pf.leftCols(10 * n),
                          Xf.leftCols(10 * n));
  if (options_.friction) {
    auto Pfr = Pf.rightCols(2 * n);
    auto Xfr = Xf.rightCols(2 * n);
    Pfr.setZero();
    Xfr.setZero();
    // the bias regressor carries +tau_f(qd) = fv qd + fc sign(qd) (the momentum balance
    // p_dot = tau + J^T lambda + C^T qd - G - tau_f); friction has no momentum
    for (int k = 0; k < n; ++k) {
      Xfr(k, 2 * k) = qd(k);
      Xfr(k, 2 * k + 1) = static_cast<double>((qd(k) > 0.0) - (qd(k) < 0.0));
    }
  }
  if (full) return;
  baseRegressor(base_, d.Y_full, Phi);
  baseRegressor(base_, d.Y_full2, Xi);
}

void ChainRobotModel::bias(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                           RobotData& data, VectorRef h) const {
  ChainRobotData& d = chainData(data);
  nonLinearEffects(*chain_, d.chain, inertial(theta, d), q, qd, gravity_, h);
  if (!options_.friction) return;
  // friction entries of the full vector: theta itself, or the mapped one
  const int n = chain_->nq();
  const bool full = options_.parameterisation == Parameterisation::Full;
  const double* phi = full ? theta.data() + 10 * n : d.pi_full.data() + 10 * n;
  for (int k = 0; k < n; ++k) {
    const double sign = static_cast<double>((qd(k) > 0.0) - (qd(k) < 0.0));
    h(k) += phi[2 * k] * qd(k) + phi[2 * k + 1] * sign;
  }
}

}  // namespace apfc::rbd
