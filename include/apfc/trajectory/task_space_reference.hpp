// Desired joint motion of a (possibly redundant) arm whose tool point follows a task-space path
// on the constraint surface.
//
// Before the run, the tool-point inverse kinematics is solved on a uniform grid t_k = t0 + k h:
//   q_k = argmin |q - q_posture|  subject to  p(q_k) = p_d(t_k)
// by damped least squares with a null-space pull to the posture (warm-started from q_{k-1}):
//   dq = J^+ (p_d - p(q)) + (I - J^+ J) k_null (q_posture - q),  J^+ = J^T (J J^T + mu^2 I)^-1.
// A natural cubic spline through the q_k gives q_d, qd_d, qdd_d consistently (C2 in time). Each
// evaluation then projects onto the manifold exactly: q_d onto Phi = 0, qd_d onto J qd = 0, and
// qdd_d onto J qdd + Jdot qd = 0 (corrections of the order of the spline error, ~1e-12).
#pragma once

#include <Eigen/Cholesky>
#include <memory>

#include "apfc/constraint/projection.hpp"
#include "apfc/trajectory/reference_generator.hpp"
#include "apfc/trajectory/task_path.hpp"

namespace apfc {

// Tool-point kinematics for the inverse kinematics: position (m) and Jacobian (m x n).
class PointKinematics {
 public:
  virtual ~PointKinematics() = default;
  virtual int dim() const = 0;
  virtual int nq() const = 0;
  virtual void position(const VectorCRef& q, VectorRef p) = 0;
  virtual void jacobian(const VectorCRef& q, MatrixRef J) = 0;
};

// The sensor point of a constraint (sensorJacobian() rows) as point kinematics; `position` is
// given as a callable since constraints expose the point in their own way.
std::unique_ptr<PointKinematics> makePointKinematics(
    const HolonomicConstraint& constraint,
    std::function<void(const VectorCRef& q, ConstraintData& data, VectorRef p)> position);

struct TaskReferenceOptions {
  double grid_dt = 1e-3;  // IK grid step h [s], > 0
  double k_null = 0.5;    // null-space pull per iteration, in (0, 1]
  double mu = 1e-6;       // damping of the least squares [m]
  double tol = 1e-12;     // position tolerance of each IK solve [m]
  int max_iter = 200;     // iterations per grid node
};

class TaskSpaceReference final : public ReferenceGenerator {
 public:
  // Solves the IK on [t0, t0 + duration] (allocates, throws std::runtime_error naming the time
  // at which the IK fails). q_seed: initial guess at t0 (n); posture: q_posture (n).
  TaskSpaceReference(const HolonomicConstraint& constraint, PointKinematics& kinematics,
                     const TaskPath& path, const Vector& q_seed, const Vector& posture, double t0,
                     double duration, const TaskReferenceOptions& options);

  Status evaluate(double t, Reference& ref) noexcept override;

  // Largest |p(q_k) - p_d(t_k)| over the grid [m].
  double maxIkError() const { return max_ik_error_; }

 private:
  const HolonomicConstraint& c_;
  std::unique_ptr<ConstraintData> data_;
  ManifoldProjector projector_;
  double t0_, h_;
  long nodes_;
  int n_, r_;
  Matrix Q_, D2_;  // node positions and spline second derivatives (n x nodes)
  Matrix J_, JJt_;
  Vector y_, jdqd_;
  Eigen::LLT<Matrix> llt_;
  double max_ik_error_ = 0.0;
};

}  // namespace apfc
