// The pressing path of a contact task started from rest (task.path_start_time,
// docs/contact-tasks.md section 6).
#pragma once

#include "apfc/trajectory/reference_generator.hpp"

namespace apfc {

// The smooth start of a path: evaluates `inner` at s(t), s' = (1 - cos(pi t / T)) / 2 for t < T,
// s' = 1 after (s, s', s'' continuous), so the reference starts at rest. Real-time safe.
class SmoothStartReference final : public ReferenceGenerator {
 public:
  SmoothStartReference(ReferenceGenerator& inner, double start_time)
      : inner_(inner), T_(start_time) {}
  Status evaluate(double t, Reference& ref) noexcept override;

 private:
  ReferenceGenerator& inner_;
  double T_;
};

}  // namespace apfc
