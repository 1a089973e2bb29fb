// The model's and the constraint's terms of the paper law at one sample, for its fixed-size path
// (paper_law.hpp): the regressor Y(q, qd, qr_d, qr_dd) of eq. 26 and the constraint Jacobian J(q)
// of eq. 19, in one call, into the workspace's fixed-size storage (no Ref temporaries).
//
// The two-link arm (two_link.hpp) on the worktable (worktable.hpp) fills both from one set of
// cosines and sines (cos q2 and sin q2 for the regressor, cos q1 and cos(q1 + q2) for J and the
// gravity columns); any other model and constraint fall back to RobotModel::regressor and
// HolonomicConstraint::jacobian. Both give the bits of the virtual calls. Real-time safe.
#pragma once

#include <memory>

#include "apfc/constraint/constraint.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

template <class Work>
class LawTerms {
 public:
  virtual ~LawTerms() = default;
  // d.Y at (q, qd, d.qr_d, d.qr_dd) and d.J at q.
  virtual void evaluate(const VectorCRef& q, const VectorCRef& qd, Work& d) const noexcept = 0;
};

// The two-link and worktable's own terms when model and constraint are those (a worktable of two
// links), else the generic ones. Configuration time (allocates).
template <class Work>
std::unique_ptr<LawTerms<Work>> makeLawTerms(const RobotModel& model,
                                             const HolonomicConstraint& constraint);

}  // namespace apfc
