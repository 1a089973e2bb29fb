#include "apfc/model/joint_friction_model.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace apfc {

void JointFrictionParams::validate(int n) const {
  auto check = [n](const Vector& v, const char* key) {
    if (v.size() != n) {
      throw std::invalid_argument(std::string("JointFrictionParams: ") + key + ": expected " +
                                  std::to_string(n) + " entries, got " + std::to_string(v.size()));
    }
    for (Eigen::Index k = 0; k < n; ++k) {
      if (!(v(k) >= 0.0) || !std::isfinite(v(k))) {
        throw std::invalid_argument(std::string("JointFrictionParams: ") + key + "[" +
                                    std::to_string(k) + "]: expected finite >= 0");
      }
    }
  };
  check(damping, "damping");
  check(friction, "friction");
  check(armature, "armature");
  if (!(coulomb_velocity > 0.0) || !std::isfinite(coulomb_velocity)) {
    throw std::invalid_argument("JointFrictionParams: coulomb_velocity: expected finite > 0");
  }
}

JointFrictionParams jointFrictionFromChain(const rbd::Chain& chain, const Vector& armature,
                                           double coulomb_velocity) {
  JointFrictionParams p;
  const int n = chain.nq();
  p.damping.resize(n);
  p.friction.resize(n);
  for (int k = 0; k < n; ++k) {
    p.damping(k) = chain.joint(k).damping;
    p.friction(k) = chain.joint(k).friction;
  }
  p.armature = armature;
  p.coulomb_velocity = coulomb_velocity;
  return p;
}

JointFrictionModel::JointFrictionModel(std::shared_ptr<const RobotModel> inner,
                                       JointFrictionParams params)
    : inner_(std::move(inner)), params_(std::move(params)) {
  if (!inner_) throw std::invalid_argument("JointFrictionModel: null inner model");
  n_ = inner_->nq();
  l_inner_ = inner_->numParameters();
  params_.validate(n_);
  theta_.resize(l_inner_ + 3 * n_);
  theta_.head(l_inner_) = inner_->parameters();
  for (int k = 0; k < n_; ++k) {
    theta_(l_inner_ + 3 * k) = params_.damping(k);
    theta_(l_inner_ + 3 * k + 1) = params_.friction(k);
    theta_(l_inner_ + 3 * k + 2) = params_.armature(k);
  }
}

std::vector<std::string> JointFrictionModel::parameterNames() const {
  std::vector<std::string> names = inner_->parameterNames();
  for (int k = 1; k <= n_; ++k) {
    for (const char* p : {"fv", "fc", "ia"}) names.push_back(p + std::to_string(k));
  }
  return names;
}

std::unique_ptr<RobotData> JointFrictionModel::createData() const {
  auto d = std::make_unique<JointFrictionData>();
  d->inner = inner_->createData();
  d->C = Matrix::Zero(n_, n_);
  d->g = Vector::Zero(n_);
  return d;
}

namespace {

RobotData& innerData(RobotData& data) {
  assert(dynamic_cast<JointFrictionData*>(&data) != nullptr);
  return *static_cast<JointFrictionData&>(data).inner;
}

}  // namespace

void JointFrictionModel::mass(const VectorCRef& theta, const VectorCRef& q, RobotData& data,
                              MatrixRef M) const {
  // M_inner + diag(ia)
  inner_->mass(theta.head(l_inner_), q, innerData(data), M);
  for (int k = 0; k < n_; ++k) M(k, k) += theta(l_inner_ + 3 * k + 2);
}

void JointFrictionModel::coriolis(const VectorCRef& theta, const VectorCRef& q,
                                  const VectorCRef& qd, RobotData& data, MatrixRef C) const {
  inner_->coriolis(theta.head(l_inner_), q, qd, innerData(data), C);
}

void JointFrictionModel::gravity(const VectorCRef& theta, const VectorCRef& q, RobotData& data,
                                 VectorRef G) const {
  inner_->gravity(theta.head(l_inner_), q, innerData(data), G);
}

void JointFrictionModel::regressor(const VectorCRef& q, const VectorCRef& qd,
                                   const VectorCRef& qr_d, const VectorCRef& qr_dd, RobotData& data,
                                   MatrixRef Y) const {
  assert(Y.rows() == n_ && Y.cols() == numParameters());
  inner_->regressor(q, qd, qr_d, qr_dd, innerData(data), Y.leftCols(l_inner_));
  // friction at the reference velocity (Slotine-Li convention, file comment)
  frictionColumns(qr_d, qr_dd, Y.rightCols(3 * n_));
}

void JointFrictionModel::bias(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                              RobotData& data, VectorRef h) const {
  // C qd + G of the rigid body, then the friction of the measured velocity
  inner_->bias(theta.head(l_inner_), q, qd, innerData(data), h);
  for (int k = 0; k < n_; ++k) {
    h(k) += theta(l_inner_ + 3 * k) * qd(k) +
            theta(l_inner_ + 3 * k + 1) * std::tanh(qd(k) / params_.coulomb_velocity);
  }
}

void JointFrictionModel::frictionColumns(const VectorCRef& v, const VectorCRef& a,
                                         MatrixRef Yf) const {
  assert(v.size() == n_ && a.size() == n_ && Yf.rows() == n_ && Yf.cols() == 3 * n_);
  Yf.setZero();
  for (int k = 0; k < n_; ++k) {
    Yf(k, 3 * k) = v(k);
    Yf(k, 3 * k + 1) = std::tanh(v(k) / params_.coulomb_velocity);
    Yf(k, 3 * k + 2) = a(k);
  }
}

void JointFrictionModel::frictionTorque(const VectorCRef& theta, const VectorCRef& qd,
                                        VectorRef tau) const {
  for (int k = 0; k < n_; ++k) {
    tau(k) = theta(l_inner_ + 3 * k) * qd(k) +
             theta(l_inner_ + 3 * k + 1) * std::tanh(qd(k) / params_.coulomb_velocity);
  }
}

}  // namespace apfc
