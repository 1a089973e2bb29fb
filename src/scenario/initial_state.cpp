#include "apfc/scenario/initial_state.hpp"

#include <sstream>

#include "apfc/constraint/projection.hpp"
#include "apfc/trajectory/constrained_reference.hpp"

namespace apfc {

InitialStateResult configureInitialState(const HolonomicConstraint& constraint,
                                         const std::vector<int>& independent,
                                         const std::vector<SineLaw>& laws,
                                         const InitialStateOptions& o, Vector& q0, Vector& qd0) {
  InitialStateResult res;
  const bool joint = !independent.empty();
  if (o.complete && joint) {
    // the dependent coordinates from Phi(q) = 0 and J qd = 0, the independent ones kept
    ConstrainedReference completion(constraint, independent, JointTrajectory(laws), q0);
    const Status s = completion.complete(q0, qd0);
    if (s != Status::Ok) {
      res.ok = false;
      res.key = "q";
      res.message =
          std::string("cannot complete the dependent coordinates from Phi(q) = 0: ") + toString(s);
    }
    return res;
  }
  ManifoldProjector proj(constraint);
  auto cdata = constraint.createData();
  Matrix J(constraint.dim(), constraint.nq());
  constraint.jacobian(q0, *cdata, J);
  const double phi = proj.residual(q0);
  const double vel = (J * qd0).cwiseAbs().maxCoeff();
  if (o.project || o.complete) {
    // onto Phi = 0, then the velocity onto J qd = 0
    if (proj.projectConfiguration(q0) != Status::Ok ||
        proj.projectVelocity(q0, qd0) != Status::Ok) {
      res.ok = false;
      res.key = "q";
      res.message = "cannot project the initial state onto the constraint";
    }
  } else if (phi > o.tolerance || vel > o.tolerance) {
    std::ostringstream os;
    os << "initial state off the constraint: |Phi(q0)| = " << phi << ", |J qd0| = " << vel
       << " > tolerance " << o.tolerance << " (set initial.project: true to project it)";
    res.ok = false;
    res.key = phi > o.tolerance ? "q" : "qd";
    res.message = os.str();
  }
  return res;
}

}  // namespace apfc
