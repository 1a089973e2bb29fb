// Desired joint motion on the constraint manifold from a time law of the independent coordinates
// (the paper's q2 from eq. 61; the Appendix's q^2 = sigma(q^1)).
//
// With q = (q^1 independent, q^2 dependent) and J = [J_1 J_2] (J_2 square, r x r):
//   Phi(q^1, q^2) = 0                       solved for q^2 by Newton from the previous solution
//   J_2 qd^2 = -J_1 qd^1                    velocity
//   J_2 qdd^2 = -J_1 qdd^1 - Jdot qd        acceleration
// The branch (e.g. the elbow branch of the two-link) is the one reached from the initial guess.
#pragma once

#include <Eigen/LU>
#include <limits>
#include <memory>
#include <vector>

#include "apfc/constraint/projection.hpp"
#include "apfc/trajectory/joint_trajectory.hpp"
#include "apfc/trajectory/reference.hpp"
#include "apfc/trajectory/reference_generator.hpp"

namespace apfc {

class PlanarWorktable;

class ConstrainedReference final : public ReferenceGenerator {
 public:
  // independent: indices of the n - r independent joints, in the order of `law`'s coordinates.
  // q_guess: a configuration (n) on the wanted branch; its dependent entries seed the Newton solve.
  ConstrainedReference(const HolonomicConstraint& constraint, std::vector<int> independent,
                       JointTrajectory law, const Vector& q_guess);

  // Fills ref.q, ref.qd, ref.qdd at time t (force fields untouched); real-time safe.
  Status evaluate(double t, Reference& ref) noexcept override;

  // Completes a state from its independent entries: q's dependent coordinates by Newton from
  // q_guess, qd's from J qd = 0. Used for the initial state. May be called before evaluate().
  Status complete(VectorRef q, VectorRef qd) noexcept;

  const std::vector<int>& independent() const { return indep_; }

  // With one dependent coordinate (r = 1) the Newton solve is written out for the scalar (the
  // same operations as ManifoldProjector::solveDependent, so the same bits); true: that general
  // route instead (the baseline of the benchmark and the test).
  void setGenericSolve(bool generic) { generic_ = generic; }

 private:
  Status solveOneDependent(VectorRef q) noexcept;
  // evaluate() for a two-link worktable (one independent, one dependent coordinate) in scalars
  Status evaluateTable(double t, Reference& ref) noexcept;
  // Phi, J and Jdot qd (into phi_, J_, jdqd_): the constraint's, or for a two-link worktable its
  // functions' operations on one sine and cosine of q1 and q1 + q2 kept for the last q
  void phiAt(const VectorCRef& q) noexcept;
  void jacobianAt(const VectorCRef& q) noexcept;
  void jdotQdAt(const VectorCRef& q, const VectorCRef& qd) noexcept;
  void anglesAt(const VectorCRef& q) noexcept;

  const HolonomicConstraint& c_;
  std::vector<int> indep_, dep_;
  JointTrajectory law_;
  std::unique_ptr<ConstraintData> data_;
  ManifoldProjector projector_;
  Eigen::Array<bool, Eigen::Dynamic, 1> fixed_;
  Vector q_last_, qd_last_, x_, xd_, xdd_, rhs_, phi_, sol_, jdqd_;
  double t_last_ = 0.0;
  bool have_last_ = false;
  bool generic_ = false;
  const PlanarWorktable* table_ = nullptr;  // a two-link worktable (else null)
  // the sines and cosines of the last angles theta_1, theta_2 (each kept while its angle holds:
  // Newton moves theta_2 alone; NaN: none yet)
  double th1_ = std::numeric_limits<double>::quiet_NaN(), th2_ = th1_;
  double c1_ = 0, s1_ = 0, c12_ = 0, s12_ = 0;
  Matrix J_, J2_;
  Eigen::PartialPivLU<Matrix> lu_;
};

}  // namespace apfc
