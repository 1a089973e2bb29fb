#include "apfc/constraint/task_stacked.hpp"

#include <cassert>
#include <stdexcept>
#include <string>
#include <utility>

namespace apfc {

StackedConstraint::StackedConstraint(
    std::vector<std::shared_ptr<const HolonomicConstraint>> members)
    : members_(std::move(members)) {
  if (members_.empty()) throw std::invalid_argument("StackedConstraint: no members");
  for (std::size_t k = 0; k < members_.size(); ++k) {
    if (!members_[k]) throw std::invalid_argument("StackedConstraint: null member");
    if (k == 0) nq_ = members_[k]->nq();
    if (members_[k]->nq() != nq_) {
      throw std::invalid_argument("StackedConstraint: member " + std::to_string(k) + " acts on " +
                                  std::to_string(members_[k]->nq()) + " joints, expected " +
                                  std::to_string(nq_));
    }
    dim_ += members_[k]->dim();
    if (sensor_member_ < 0 && members_[k]->sensorDim() > 0) sensor_member_ = static_cast<int>(k);
  }
}

std::unique_ptr<ConstraintData> StackedConstraint::createData() const {
  auto data = std::make_unique<StackedConstraintData>();
  for (const auto& m : members_) data->members.push_back(m->createData());
  return data;
}

namespace {

StackedConstraintData& stackedData(ConstraintData& data) {
  assert(dynamic_cast<StackedConstraintData*>(&data) != nullptr);
  return static_cast<StackedConstraintData&>(data);
}

}  // namespace

void StackedConstraint::phi(const VectorCRef& q, ConstraintData& data, VectorRef phi) const {
  assert(phi.size() == dim_);
  StackedConstraintData& d = stackedData(data);
  Eigen::Index row = 0;
  for (std::size_t k = 0; k < members_.size(); ++k) {
    const int r = members_[k]->dim();
    members_[k]->phi(q, *d.members[k], phi.segment(row, r));
    row += r;
  }
}

void StackedConstraint::jacobian(const VectorCRef& q, ConstraintData& data, MatrixRef J) const {
  assert(J.rows() == dim_ && J.cols() == nq_);
  StackedConstraintData& d = stackedData(data);
  Eigen::Index row = 0;
  for (std::size_t k = 0; k < members_.size(); ++k) {
    const int r = members_[k]->dim();
    members_[k]->jacobian(q, *d.members[k], J.middleRows(row, r));
    row += r;
  }
}

void StackedConstraint::jdotQd(const VectorCRef& q, const VectorCRef& qd, ConstraintData& data,
                               VectorRef out) const {
  assert(out.size() == dim_);
  StackedConstraintData& d = stackedData(data);
  Eigen::Index row = 0;
  for (std::size_t k = 0; k < members_.size(); ++k) {
    const int r = members_[k]->dim();
    members_[k]->jdotQd(q, qd, *d.members[k], out.segment(row, r));
    row += r;
  }
}

bool StackedConstraint::directJacobianRate(const VectorCRef& q, const VectorCRef& qd,
                                           ConstraintData& data, MatrixRef Jd) const {
  assert(Jd.rows() == dim_ && Jd.cols() == nq_);
  // direct when every member has its direct form
  StackedConstraintData& d = stackedData(data);
  Eigen::Index row = 0;
  for (std::size_t k = 0; k < members_.size(); ++k) {
    const int r = members_[k]->dim();
    const auto* m = dynamic_cast<const JacobianRate*>(members_[k].get());
    if (!m || !m->directJacobianRate(q, qd, *d.members[k], Jd.middleRows(row, r))) return false;
    row += r;
  }
  return true;
}

int StackedConstraint::sensorDim() const {
  return sensor_member_ < 0 ? 0 : members_[static_cast<std::size_t>(sensor_member_)]->sensorDim();
}

void StackedConstraint::sensorJacobian(const VectorCRef& q, ConstraintData& data,
                                       MatrixRef Js) const {
  if (sensor_member_ < 0) return;
  const auto k = static_cast<std::size_t>(sensor_member_);
  members_[k]->sensorJacobian(q, *stackedData(data).members[k], Js);
}

}  // namespace apfc
