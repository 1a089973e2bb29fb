#include "apfc/model/rbd/chain_kinematics.hpp"

#include "apfc/model/rbd/chain.hpp"

namespace apfc::rbd {

namespace {

// the innermost sharing scope alive on this thread (nullptr: none)
thread_local ChainKinematicsSharing* active_scope = nullptr;

}  // namespace

ChainKinematics::ChainKinematics(const Chain& model) : chain(&model) {
  const auto n = static_cast<std::size_t>(model.nq());
  q = Vector::Zero(model.nq());
  X.resize(n);
  oX.resize(n);
  Sx.resize(n * n);
  J6 = Matrix::Zero(6, model.nq());
}

ChainKinematicsSharing::ChainKinematicsSharing() : outer_(active_scope) { active_scope = this; }

ChainKinematicsSharing::~ChainKinematicsSharing() { active_scope = outer_; }

std::shared_ptr<ChainKinematics> ChainKinematicsSharing::acquire(const Chain& model) {
  ChainKinematicsSharing* scope = active_scope;
  if (!scope) return std::make_shared<ChainKinematics>(model);
  for (const auto& c : scope->caches_)
    if (c->chain == &model && c->q.size() == model.nq()) return c;
  scope->caches_.push_back(std::make_shared<ChainKinematics>(model));
  return scope->caches_.back();
}

}  // namespace apfc::rbd
