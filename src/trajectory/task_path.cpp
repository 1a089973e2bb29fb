#include "apfc/trajectory/task_path.hpp"

#include <cmath>

namespace apfc {

TaskPath::TaskPath(TaskPathParams params) : p_(std::move(params)) {}

void TaskPath::evaluate(double t, VectorRef p, VectorRef pd, VectorRef pdd) const noexcept {
  const double w = 2.0 * M_PI / p_.period, R = p_.radius;
  const double s = std::sin(w * t), c = std::cos(w * t);
  switch (p_.shape) {
    case TaskPathParams::Shape::Circle:
      p = p_.center + R * (c * p_.u + s * p_.v);
      pd = R * w * (-s * p_.u + c * p_.v);
      pdd = -R * w * w * (c * p_.u + s * p_.v);
      break;
    case TaskPathParams::Shape::FigureEight: {
      const double s2 = std::sin(2 * w * t), c2 = std::cos(2 * w * t);
      p = p_.center + R * (s * p_.u + 0.5 * s2 * p_.v);
      pd = R * w * (c * p_.u + c2 * p_.v);
      pdd = -R * w * w * (s * p_.u + 2.0 * s2 * p_.v);
      break;
    }
    case TaskPathParams::Shape::Line:
      p = p_.center + 0.5 * (1.0 - c) * (p_.end - p_.center);
      pd = 0.5 * w * s * (p_.end - p_.center);
      pdd = 0.5 * w * w * c * (p_.end - p_.center);
      break;
  }
}

}  // namespace apfc
