#include "apfc/scenario/arm_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "apfc/model/two_link.hpp"
#include "apfc/scenario/run.hpp"
#ifdef APFC_HAVE_URDF
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/kinematics.hpp"
#endif

namespace apfc {

struct ArmGeometry::Impl {
  std::unique_ptr<ConstraintData> cd;
  Vector p;  // tool point scratch (2 or 3)
#ifdef APFC_HAVE_URDF
  const rbd::ChainRobotModel* chain = nullptr;
  std::unique_ptr<rbd::ChainData> chain_data;
#endif
};

ArmGeometry::ArmGeometry(const Scenario& scenario)
    : sc_(scenario), impl_(std::make_unique<Impl>()) {
  two_link_ = dynamic_cast<const TwoLinkModel*>(sc_.model.get()) != nullptr;
  impl_->cd = sc_.constraint->createData();
  impl_->p = Vector::Zero(two_link_ ? 2 : 3);
#ifdef APFC_HAVE_URDF
  impl_->chain = dynamic_cast<const rbd::ChainRobotModel*>(sc_.model.get());
  if (impl_->chain) impl_->chain_data = std::make_unique<rbd::ChainData>(impl_->chain->chain());
#endif
}

ArmGeometry::~ArmGeometry() = default;

Eigen::Vector3d ArmGeometry::tool(const VectorCRef& q) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  if (sc_.tool_point) {
    sc_.tool_point(q, *impl_->cd, impl_->p);
    out.head(impl_->p.size()) = impl_->p;
  }
  return out;
}

std::vector<Eigen::Vector3d> ArmGeometry::points(const VectorCRef& q) {
  std::vector<Eigen::Vector3d> pts{Eigen::Vector3d::Zero()};
  if (const auto* two = dynamic_cast<const TwoLinkModel*>(sc_.model.get())) {
    const double l1 = two->params().l1;
    pts.emplace_back(l1 * std::cos(q[0]), l1 * std::sin(q[0]), 0.0);
  }
#ifdef APFC_HAVE_URDF
  if (impl_->chain) {
    const auto& chain = impl_->chain->chain();
    rbd::forwardKinematics(chain, *impl_->chain_data, q);
    for (int i = 0; i < chain.nq(); ++i) pts.push_back(impl_->chain_data->oX[i].p);
    pts.push_back(impl_->chain_data->oXtip.p);
  }
#endif
  const Eigen::Vector3d t = tool(q);
  if ((pts.back() - t).norm() > 1e-9) pts.push_back(t);
  return pts;
}

Eigen::Vector3d ArmGeometry::force(const VectorCRef& q, const VectorCRef& lambda) {
  const int n = sc_.model->nq(), r = sc_.constraint->dim();
  Matrix J(r, n), Jp(3, n);
  sc_.constraint->jacobian(q, *impl_->cd, J);
  Vector qq = q;
  for (int i = 0; i < n; ++i) {
    const double h = 1e-6;
    qq[i] = q[i] + h;
    const Eigen::Vector3d a = tool(qq);
    qq[i] = q[i] - h;
    const Eigen::Vector3d b = tool(qq);
    qq[i] = q[i];
    Jp.col(i) = (a - b) / (2 * h);
  }
  // eq. 19: the joint-space constraint force f = J^T lambda, mapped to the tool point
  const Vector f = J.transpose() * lambda;
  return Jp.transpose().completeOrthogonalDecomposition().solve(f);
}

nlohmann::json cartesianMetrics(const Scenario& sc, const std::vector<std::string>& columns,
                                const std::vector<std::vector<double>>& cols, double t_from) {
  auto col = [&](const std::string& name) -> const std::vector<double>* {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? nullptr : &cols[it - columns.begin()];
  };
  const int n = sc.model->nq(), r = sc.constraint->dim();
  const auto* t = col("t");
  if (t == nullptr || t->empty() || !sc.tool_point) return nullptr;
  std::vector<const std::vector<double>*> q(n), qd(n), lam(r), lamd(r);
  for (int i = 0; i < n; ++i) {
    q[i] = col("q_" + std::to_string(i + 1));
    qd[i] = col("qd_" + std::to_string(i + 1));
    if (!q[i] || !qd[i]) return nullptr;
  }
  for (int j = 0; j < r; ++j) {
    lam[j] = col("lambda_" + std::to_string(j + 1));
    lamd[j] = col("lambda_d_" + std::to_string(j + 1));
    if (!lam[j] || !lamd[j]) return nullptr;
  }
  ArmGeometry geo(sc);
  Vector qa(n), qb(n), la(r), ld(r);
  double sum_e = 0, max_e = 0, max_en = 0, sum_en = 0, max_et = 0, sum_fn = 0, max_fe = 0;
  double sum_fe = 0;
  long count = 0;
  for (size_t k = 0; k < t->size(); ++k) {
    if ((*t)[k] < t_from) continue;
    for (int i = 0; i < n; ++i) qa[i] = (*q[i])[k], qb[i] = (*qd[i])[k];
    for (int j = 0; j < r; ++j) la[j] = (*lam[j])[k], ld[j] = (*lamd[j])[k];
    const Eigen::Vector3d e = geo.tool(qa) - geo.tool(qb);
    const Eigen::Vector3d F = geo.force(qa, la), Fd = geo.force(qa, ld);
    // the normal: the direction of the desired force (of lambda = 1 when it is zero)
    Eigen::Vector3d nrm =
        Fd.norm() > 1e-12 ? Fd.normalized() : geo.force(qa, Vector::Ones(r)).normalized();
    const double en = e.dot(nrm), et = (e - en * nrm).norm(), fn = F.dot(nrm);
    const double fe = fn - Fd.dot(nrm);
    sum_e += e.squaredNorm();
    max_e = std::max(max_e, e.norm());
    sum_en += en * en;
    max_en = std::max(max_en, std::abs(en));
    max_et = std::max(max_et, et);
    sum_fn += fn;
    sum_fe += fe * fe;
    max_fe = std::max(max_fe, std::abs(fe));
    ++count;
  }
  if (count == 0) return nullptr;
  const double c = static_cast<double>(count);
  return {{"from_t", t_from},
          {"rms_tool_error_mm", 1e3 * std::sqrt(sum_e / c)},
          {"max_tool_error_mm", 1e3 * max_e},
          {"rms_normal_tool_error_mm", 1e3 * std::sqrt(sum_en / c)},
          {"max_normal_tool_error_mm", 1e3 * max_en},
          {"max_tangential_tool_error_mm", 1e3 * max_et},
          {"mean_normal_force_N", sum_fn / c},
          {"rms_normal_force_error_N", std::sqrt(sum_fe / c)},
          {"max_normal_force_error_N", max_fe}};
}

nlohmann::json cartesianMetrics(const Scenario& sc, const TrajectoryLog& log, double t_from) {
  std::vector<std::vector<double>> cols(log.numColumns(), std::vector<double>(log.numRows()));
  for (long k = 0; k < log.numRows(); ++k)
    for (int c = 0; c < log.numColumns(); ++c) cols[c][k] = log.at(k, c);
  return cartesianMetrics(sc, log.columns(), cols, t_from);
}

void writeToolPathCsv(const Scenario& sc, const TrajectoryLog& log, const std::string& path) {
  if (!sc.tool_point) return;
  const int n = sc.model->nq(), r = sc.constraint->dim();
  std::vector<int> cq(n), cqd(n), cl(r);
  for (int i = 0; i < n; ++i) {
    cq[i] = log.column("q_" + std::to_string(i + 1));
    cqd[i] = log.column("qd_" + std::to_string(i + 1));
  }
  for (int j = 0; j < r; ++j) cl[j] = log.column("lambda_" + std::to_string(j + 1));
  ArmGeometry geo(sc);
  Vector q(n), qd(n), lam(r);
  std::string text = "t,x,y,z,x_d,y_d,z_d,e_n_mm,F_n\n";
  char buf[256];
  for (long k = 0; k < log.numRows(); ++k) {
    for (int i = 0; i < n; ++i) q[i] = log.at(k, cq[i]), qd[i] = log.at(k, cqd[i]);
    for (int j = 0; j < r; ++j) lam[j] = log.at(k, cl[j]);
    const Eigen::Vector3d p = geo.tool(q), pd = geo.tool(qd);
    double en = 0.0, fn = 0.0;
    if (r == 1) {
      const Eigen::Vector3d nrm = geo.force(q, Vector::Ones(1)).normalized();
      en = 1e3 * (p - pd).dot(nrm);
      fn = geo.force(q, lam).dot(nrm);
    }
    std::snprintf(buf, sizeof buf, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.8g,%.8g\n",
                  log.at(k, 0), p.x(), p.y(), p.z(), pd.x(), pd.y(), pd.z(), en, fn);
    text += buf;
  }
  writeFileAtomically(path, text);
}

}  // namespace apfc
