// Projections of the parameter rate theta_hat_dot onto a convex set that holds the true theta
// (Ioannou and Sun 1996, sec. 8.5). They stack: the controller applies each in turn to the rate a
// ParameterAdaptation produced, then clamps theta_hat after each step with clamp().
//
// Lifecycle: construct (may allocate and throw), reset() at initialState(), project() in the
// loop: real-time safe (no allocation, no exceptions, no I/O).
#pragma once

#include <string>
#include <vector>

#include "apfc/core/types.hpp"

namespace apfc {

class ParameterProjector {
 public:
  virtual ~ParameterProjector() = default;

  // Clears any warm start kept between calls.
  virtual void reset() noexcept {}
  // Modifies theta_hat_dot (l) at theta_hat (l), configuration q (n). Real-time safe.
  virtual void project(const VectorCRef& theta_hat, const VectorCRef& q,
                       VectorRef theta_hat_dot) noexcept = 0;
  // Keeps theta_hat in the set after an integration step.
  virtual void clamp(VectorRef /*theta_hat*/) const noexcept {}

  virtual std::vector<std::string> signalNames() const { return {}; }
  virtual void signals(VectorRef /*out*/) const noexcept {}
};

// The box theta_min <= theta_hat <= theta_max (projectRate, adaptation.hpp; needs a diagonal
// Gamma1 to keep theta_tilde^T Gamma1 theta_tilde non-increasing).
class BoxProjector final : public ParameterProjector {
 public:
  BoxProjector(const Vector& theta_min, const Vector& theta_max) : lo_(theta_min), hi_(theta_max) {}

  void project(const VectorCRef& theta_hat, const VectorCRef& q,
               VectorRef theta_hat_dot) noexcept override;
  void clamp(VectorRef theta_hat) const noexcept override {
    theta_hat = theta_hat.cwiseMax(lo_).cwiseMin(hi_);
  }

 private:
  Vector lo_, hi_;  // bounds (l each)
};

}  // namespace apfc
