// Task-space paths for the tool point on a surface, with their first two time derivatives.
//
// All paths lie in the plane through `center` spanned by the orthonormal directions u, v (3-D, or
// 2-D for planar arms with v unused by `line`):
//   circle:       p = c + R (cos(w t) u + sin(w t) v)                 w = 2 pi / period
//   figure_eight: p = c + R (sin(w t) u + sin(2 w t) / 2 v)
//   line:         p = c + (1 - cos(w t)) / 2 (end - c)               back and forth, at rest at c
#pragma once

#include "apfc/core/types.hpp"

namespace apfc {

struct TaskPathParams {
  enum class Shape { Circle, FigureEight, Line } shape = Shape::Circle;
  Vector center;        // path centre (circle, figure eight) or start (line) [m] (m = 2 or 3)
  Vector u, v;          // orthonormal in-plane directions (m)
  Vector end;           // line: the far end [m] (m)
  double radius = 0.1;  // circle, figure eight [m], > 0
  double period = 4.0;  // one lap / one back-and-forth [s], > 0
};

class TaskPath {
 public:
  explicit TaskPath(TaskPathParams params);
  int dim() const { return static_cast<int>(p_.center.size()); }
  // p(t), pd(t), pdd(t), each of dim().
  void evaluate(double t, VectorRef p, VectorRef pd, VectorRef pdd) const noexcept;

 private:
  TaskPathParams p_;
};

}  // namespace apfc
