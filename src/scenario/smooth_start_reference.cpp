#include "apfc/scenario/smooth_start_reference.hpp"

#include <algorithm>
#include <cmath>

namespace apfc {

Status SmoothStartReference::evaluate(double t, Reference& ref) noexcept {
  if (!(T_ > 0.0) || t >= T_) return inner_.evaluate(T_ > 0.0 ? t - 0.5 * T_ : t, ref);
  const double x = M_PI * std::max(t, 0.0) / T_;
  const double s = 0.5 * std::max(t, 0.0) - T_ / (2.0 * M_PI) * std::sin(x);
  const double sd = 0.5 * (1.0 - std::cos(x)), sdd = M_PI / (2.0 * T_) * std::sin(x);
  const Status st = inner_.evaluate(s, ref);
  // chain rule: dq/dt = q' s', d2q/dt2 = q'' s'^2 + q' s''
  ref.qdd = ref.qdd * (sd * sd) + ref.qd * sdd;
  ref.qd *= sd;
  return st;
}

}  // namespace apfc
