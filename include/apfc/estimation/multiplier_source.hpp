// One interface for every way the paper's law (eq. 30) can know the multipliers lambda: the
// Taylor series of the paper (eq. 10, 33), the model multiplier (current, held or filtered torque),
// the projected momentum observer, a force sensor's reading, and a blend of two.
//
// A source owns a block x of the controller's state z; it declares the block's size and initial
// value, its derivative (continuous mode) and its exact advance over a sample with the derivative
// held (sampled mode), and its scheduled events (Taylor intervals). The estimate is affine in the
// torque of the current evaluation,
//   lambda_hat = a + B_tau tau      (a: r, B_tau: r x n),
// with B_tau = 0 for every source but the model multiplier of the current torque; the law
// (PaperLaw) solves the algebraic loop through eq. 30 once, for every source alike.
//
// Lifecycle: construct (may allocate and throw), then initialState(), estimate(), derivative(),
// advance() in the loop: real-time safe (no allocation, no exceptions, no I/O). A source keeps
// only scratch and its event schedule outside x; initialState() resets both.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "apfc/core/types.hpp"

namespace apfc {

// The joint state a run starts from, and the initial parameter estimate (known = false: a start
// from rest is assumed and q0, qd0 are unused).
struct JointStart {
  const Vector& theta_hat0;  // l
  const Vector& q0;          // n
  const Vector& qd0;         // n
  bool known;
};

// What a source sees of the law after the torque is formed (eq. 24, 27, 30, 31).
struct LawPoint {
  double t;
  const VectorCRef& q;              // joint positions (n)
  const VectorCRef& qd;             // joint velocities (n)
  const VectorCRef& theta_hat;      // parameter estimate (l)
  const VectorCRef& theta_hat_dot;  // its rate after projection (l)
  const Matrix& J;                  // constraint Jacobian (r x n)
  const Vector& xb2;                // velocity error xb2 (n, eq. 24)
  const VectorCRef& tau;            // joint torque of eq. 30 (n)
  const Vector& lambda_hat;         // the estimate eq. 30 used (r)
};

class MultiplierSource {
 public:
  virtual ~MultiplierSource() = default;

  // Length of the source's block of z (0 for a stateless source).
  virtual int stateSize() const = 0;
  // The block at t0; also restarts the event schedule at t0 and clears scratch.
  virtual void initialState(double t0, const JointStart& start, VectorRef x) = 0;

  // The affine estimate lambda_hat = a + B_tau tau at (t, q, qd) from the block x, with the model
  // at theta_hat (l). B_tau is written only when dependsOnTorque(). Real-time safe.
  virtual Status estimate(double t, const VectorCRef& q, const VectorCRef& qd,
                          const VectorCRef& theta_hat, const VectorCRef& x, VectorRef a,
                          MatrixRef B_tau) noexcept = 0;
  // True when B_tau != 0 (the law then solves the loop through eq. 30).
  virtual bool dependsOnTorque() const { return false; }

  // The block's derivative xdot once the torque is known; also records value(). Real-time safe.
  virtual Status derivative(const LawPoint& p, const VectorCRef& x, VectorRef xdot) noexcept = 0;
  // Advances x over a sample of length h with xdot held (sampled mode); default explicit Euler.
  virtual void advance(double h, const VectorCRef& xdot, VectorRef x) noexcept {
    x.noalias() += h * xdot;
  }
  // The source's own estimate at the applied torque (r), after derivative().
  virtual const Vector& value() const = 0;

  // Scheduled discrete changes of x (a new Taylor interval).
  virtual double nextEventTime() const { return std::numeric_limits<double>::infinity(); }
  virtual void applyEvent(VectorRef /*x*/) noexcept {}

  // A force sensor's reading (r); false when the source takes none or the size is wrong.
  virtual bool usesForceMeasurement() const { return false; }
  virtual bool setForceMeasurement(const VectorCRef& /*lambda_meas*/) noexcept { return false; }

  // Extra log columns (after the law's) and their values after derivative().
  virtual std::vector<std::string> signalNames() const { return {}; }
  virtual void signals(VectorRef /*out*/) const noexcept {}
};

// Names lambda_obs_1 .. lambda_obs_r, the observable estimate's log columns.
std::vector<std::string> multiplierSignalNames(const char* prefix, int r);

}  // namespace apfc
