// Where a scenario's arm is in Cartesian space: the joint-frame positions, the tool point and the
// contact force at the tool, from a joint state. For the report's animation and the Cartesian
// metrics of summary.json (not for the control loop: calls allocate).
//
// The Cartesian force F at the tool is the one whose joint torques J_p^T F equal the constraint
// force J^T lambda (eq. 19), solved in the least-squares sense (J_p the tool point's 3 x n
// Jacobian, by central differences of the tool point). For a constraint on the tool point alone
// it is exact: F = lambda dPhi/dp, the push of the tool on the surface for lambda > 0.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "apfc/scenario/scenario.hpp"
#include "apfc/sim/log_sink.hpp"

namespace apfc {

class ArmGeometry {
 public:
  // The scenario must outlive this object.
  explicit ArmGeometry(const Scenario& scenario);
  ~ArmGeometry();

  // The base, each joint frame's origin and the tool point (last), in the base frame [m].
  std::vector<Eigen::Vector3d> points(const VectorCRef& q);
  // The tool point (z = 0 for the planar two-link arm) [m].
  Eigen::Vector3d tool(const VectorCRef& q);
  // The Cartesian force at the tool for multipliers lambda (r) [N].
  Eigen::Vector3d force(const VectorCRef& q, const VectorCRef& lambda);
  // The arm moves in the x-y plane (the two-link arm, or every point at z = 0 for q).
  bool planarModel() const { return two_link_; }

 private:
  struct Impl;
  // the two-link on its worktable: J and J_p at q into the map's workspace
  void tableJacobians(const VectorCRef& q);
  const Scenario& sc_;
  bool two_link_ = false;
  std::unique_ptr<Impl> impl_;
};

// Cartesian metrics of a run after t_from [s], accumulated as the rows stream in (a LogSink, so a
// streamed run needs no rows in memory): the tool point against the desired one (q_d), split into
// the component along the constraint normal (the force direction) and the rest, in mm, and the
// normal force. With a path it also streams tool_path.csv: per row t, the tool point x, y, z and
// its desired x_d, y_d, z_d [m], the error along the constraint normal e_n [mm] and the normal
// force F_n [N] (r = 1; else 0). A scenario without a tool point gives no metrics and no file.
class CartesianSink : public LogSink {
 public:
  // The scenario must outlive the sink. Throws std::runtime_error when the file cannot be opened.
  CartesianSink(const Scenario& scenario, double t_from, const std::string& tool_path_csv = "");
  ~CartesianSink() override;
  void begin(const std::vector<std::string>& columns) override;
  void row(const double* values) override;
  // The metrics of the rows so far (JSON null without a tool point or rows after t_from).
  nlohmann::json metrics() const;
  // Flushes and closes tool_path.csv; throws std::runtime_error on a write error.
  void finish();

 private:
  struct State;
  std::unique_ptr<State> st_;
};

// The metrics from columns given whole (columns as in the log: t, q_i, qd_i, lambda_j,
// lambda_d_j). JSON object, or null.
nlohmann::json cartesianMetrics(const Scenario& scenario, const std::vector<std::string>& columns,
                                const std::vector<std::vector<double>>& rows_by_column,
                                double t_from);

}  // namespace apfc
