// Produces the desired motion q_d, qd_d, qdd_d (on the constraint manifold) at each instant.
#pragma once

#include "apfc/core/types.hpp"
#include "apfc/trajectory/reference.hpp"

namespace apfc {

class ReferenceGenerator {
 public:
  virtual ~ReferenceGenerator() = default;
  // Fills ref.q, ref.qd, ref.qdd at time t (the force fields are left as they are).
  // Real-time safe.
  virtual Status evaluate(double t, Reference& ref) noexcept = 0;
};

}  // namespace apfc
