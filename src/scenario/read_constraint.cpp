// constraint.*: the paper's worktable (eq. 61, 63), or a URDF arm's tool point on a plane, a
// sphere or a line.
#include "apfc/constraint/worktable.hpp"
#include "component_readers.hpp"
#ifdef APFC_HAVE_URDF
#include "apfc/constraint/task_line.hpp"
#include "apfc/constraint/task_plane.hpp"
#include "apfc/constraint/task_sphere.hpp"
#endif
#include "apfc/model/two_link.hpp"

namespace apfc::scenario {

void readConstraint(const Reader& rd, Scenario& sc, LoadState& ls) {
  const std::string ctype = rd.choice("constraint.type", {"worktable", "plane", "sphere", "line"});
  if (ctype == "worktable") {
    const auto* two = dynamic_cast<const TwoLinkModel*>(sc.model.get());
    if (two == nullptr) rd.fail("constraint.type", "worktable needs robot.type: two_link");
    auto table = std::make_unique<PlanarWorktable>(
        std::vector<double>{two->params().l1, two->params().l2}, rd.number("constraint.y0"));
    const PlanarWorktable* tp = table.get();
    sc.tool_point = [tp](const VectorCRef& q, ConstraintData&, VectorRef p) { p = tp->tip(q); };
    sc.constraint = std::move(table);
  } else {
#ifdef APFC_HAVE_URDF
    if (!ls.chain) rd.fail("constraint.type", ctype + " needs robot.type: urdf");
    auto unit3 = [&](const char* key) {
      const Eigen::Vector3d v(rd.vector(key, 3));
      if (!(v.norm() > 0.0)) rd.fail(key, "expected a nonzero direction");
      return v;
    };
    try {
      if (ctype == "plane") {
        sc.constraint = std::make_unique<TaskPlaneConstraint>(ls.chain, unit3("constraint.normal"),
                                                              rd.number("constraint.offset"));
      } else if (ctype == "sphere") {
        sc.constraint = std::make_unique<TaskSphereConstraint>(
            ls.chain, Eigen::Vector3d(rd.vector("constraint.center", 3)),
            rd.number("constraint.radius"));
      } else {
        sc.constraint = std::make_unique<TaskLineConstraint>(
            ls.chain, Eigen::Vector3d(rd.vector("constraint.point", 3)),
            unit3("constraint.direction"));
      }
    } catch (const std::invalid_argument& e) {
      rd.fail("constraint", e.what());
    }
    const auto* tpc = dynamic_cast<const TaskPointConstraint*>(sc.constraint.get());
    sc.tool_point = [tpc](const VectorCRef& q, ConstraintData& d, VectorRef p) {
      p = tpc->point(q, d);
    };
#else
    rd.fail("constraint.type", ctype + " needs robot.type: urdf (this build has no URDF support)");
#endif
  }
  ls.r = sc.constraint->dim();
  if (ls.n - ls.r < 1)
    rd.fail("constraint.type", "leaves the arm no freedom of motion (n - r < 1)");
}

}  // namespace apfc::scenario
