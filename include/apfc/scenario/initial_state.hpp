// The initial state of a run put on the constraint manifold: Phi(q0) = 0, J(q0) qd0 = 0.
#pragma once

#include <string>
#include <vector>

#include "apfc/constraint/constraint.hpp"
#include "apfc/trajectory/joint_trajectory.hpp"

namespace apfc {

struct InitialStateOptions {
  // true: the dependent entries of q0, qd0 follow from Phi = 0 and J qd = 0 (the paper's q2(0),
  // qd2(0)), the given ones seeding Newton (joint trajectories; otherwise a projection)
  bool complete = true;
  // with complete false: project an off-manifold state instead of refusing it
  bool project = false;
  // with complete and project false: the largest accepted |Phi(q0)|_inf and |J qd0|_inf
  double tolerance = 1e-9;
};

struct InitialStateResult {
  bool ok = true;
  std::string key;      // the offending key when !ok: "q" or "qd"
  std::string message;  // what went wrong
};

// Completes (independent joints and their laws given: a joint trajectory), projects or checks
// (q0, qd0) in place. Allocates; configuration time only.
InitialStateResult configureInitialState(const HolonomicConstraint& constraint,
                                         const std::vector<int>& independent,
                                         const std::vector<SineLaw>& laws,
                                         const InitialStateOptions& options, Vector& q0,
                                         Vector& qd0);

}  // namespace apfc
