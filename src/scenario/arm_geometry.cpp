#include "apfc/scenario/arm_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "apfc/constraint/worktable.hpp"
#include "apfc/model/two_link.hpp"
#include "apfc/scenario/run.hpp"
#ifdef APFC_HAVE_URDF
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/kinematics.hpp"
#endif

namespace apfc {

namespace {

// A sine and cosine kept for the last angle (NaN: none).
struct AngleTrig {
  double th = std::numeric_limits<double>::quiet_NaN(), c = 0.0, s = 0.0;
  void at(double x) {
    if (x == th) return;  // the angles below are never -0 (0 + x, a sum), so equal means same bits
    c = std::cos(x), s = std::sin(x);
    th = x;
  }
};

}  // namespace

struct ArmGeometry::Impl {
  std::unique_ptr<ConstraintData> cd;
  // the two-link on its worktable, whose tool point is the table's tip (read_constraint.cpp): the
  // tip and the map from one sine and cosine per angle, PlanarWorktable::tip's and ::jacobian's
  // operations in their order (the same bits), the last q's angles kept
  const PlanarWorktable* table = nullptr;
  AngleTrig th1, th2;
  Vector p;  // tool point scratch (2 or 3)
  // force(): the map lambda -> F of the last q, kept while q does not change (a log row asks for
  // the force of several multipliers at one state): F = pinv(J_p^T) J^T lambda, eq. 19
  bool have_map = false;
  Vector map_q, qq;     // (n): the map's q, the differences' scratch
  Matrix J, Jp, JpTJt;  // (r x n), (3 x n), the map (3 x r)
  Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix<double, -1, -1, Eigen::RowMajor>>
      JpT;  // of (n x 3)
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
  const auto* table = dynamic_cast<const PlanarWorktable*>(sc_.constraint.get());
  if (two_link_ && table != nullptr && table->nq() == 2 && sc_.model->nq() == 2)
    impl_->table = table;
#ifdef APFC_HAVE_URDF
  impl_->chain = dynamic_cast<const rbd::ChainRobotModel*>(sc_.model.get());
  if (impl_->chain) impl_->chain_data = std::make_unique<rbd::ChainData>(impl_->chain->chain());
#endif
}

ArmGeometry::~ArmGeometry() = default;

namespace {

// PlanarWorktable::tip from the sines and cosines of theta_1, theta_2
Eigen::Vector3d tableTip(const std::vector<double>& l, const AngleTrig& a, const AngleTrig& b) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  p[0] += l[0] * a.c;
  p[1] += l[0] * a.s;
  p[0] += l[1] * b.c;
  p[1] += l[1] * b.s;
  return p;
}

// the angles theta_1 = 0 + q1, theta_2 = theta_1 + q2 of PlanarWorktable
void tableAngles(double q0, double q1, AngleTrig& a, AngleTrig& b) {
  double th = 0.0;
  th += q0;
  a.at(th);
  th += q1;
  b.at(th);
}

}  // namespace

Eigen::Vector3d ArmGeometry::tool(const VectorCRef& q) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  if (impl_->table != nullptr) {
    tableAngles(q[0], q[1], impl_->th1, impl_->th2);
    return tableTip(impl_->table->lengths(), impl_->th1, impl_->th2);
  }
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

namespace {

// The map pinv(J_p^T) J^T through the Gram matrix of J_p^T's smaller side (n <= 3: J_p^T J_p, the
// minimum-norm solution J_p (J_p^T J_p)^-1 f; n > 3: J_p J_p^T, the least-squares one
// (J_p J_p^T)^-1 J_p f): the same map as the orthogonal decomposition's to rounding when J_p^T has
// full rank and is well conditioned (its Cholesky factor's diagonal within 1e-3 of its largest,
// so cond(J_p^T) below ~1e3 and the Gram's rounding below 1e-10 relative); false otherwise (a
// planar arm of three joints, whose J_p has a zero row: the decomposition then).
template <typename Impl>
bool gramMap(Impl& m) {
  if (m.Jp.cols() == 2 && m.J.rows() == 1) {
    // n = 2, r = 1 in scalars (no temporaries): G = J_p^T J_p = L L^T, z = G^-1 J^T, F = J_p z
    const auto a = m.Jp.col(0), b = m.Jp.col(1);
    const double g00 = a.dot(a), g10 = b.dot(a), g11 = b.dot(b);
    if (!(g00 > 0.0)) return false;
    const double L00 = std::sqrt(g00), L10 = g10 / L00, x = g11 - L10 * L10;
    if (!(x > 0.0)) return false;
    const double L11 = std::sqrt(x);
    if (!(std::min(L00, L11) > 1e-3 * std::max(L00, L11))) return false;
    double z0 = m.J(0, 0) / L00, z1 = (m.J(0, 1) - L10 * z0) / L11;
    z1 /= L11;
    z0 = (z0 - L10 * z1) / L00;
    m.JpTJt.resize(3, 1);
    m.JpTJt.col(0) = a * z0 + b * z1;
    return true;
  }
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
  const Eigen::Index n = m.Jp.cols();
  const bool wide = n <= 3;
  const Small G = wide ? Small(m.Jp.transpose() * m.Jp) : Small(m.Jp * m.Jp.transpose());
  const Eigen::LLT<Small> llt(G);
  if (llt.info() != Eigen::Success) return false;
  const auto d = llt.matrixLLT().diagonal();
  if (!(d.minCoeff() > 1e-3 * d.maxCoeff())) return false;
  if (wide)
    m.JpTJt.noalias() = m.Jp * llt.solve(m.J.transpose());
  else
    m.JpTJt = llt.solve(m.Jp * m.J.transpose());
  return true;
}

}  // namespace

Eigen::Vector3d ArmGeometry::force(const VectorCRef& q, const VectorCRef& lambda) {
  const int n = sc_.model->nq(), r = sc_.constraint->dim();
  Impl& m = *impl_;
  if (!m.have_map || m.map_q.size() != n || m.map_q != q) {
    m.J.resize(r, n);
    m.Jp.resize(3, n);
    if (m.table != nullptr)
      tableJacobians(q);
    else
      sc_.constraint->jacobian(q, *m.cd, m.J);
    m.qq = q;
    for (int i = 0; m.table == nullptr && i < n; ++i) {
      const double h = 1e-6;
      m.qq[i] = q[i] + h;
      const Eigen::Vector3d a = tool(m.qq);
      m.qq[i] = q[i] - h;
      const Eigen::Vector3d b = tool(m.qq);
      m.qq[i] = q[i];
      m.Jp.col(i) = (a - b) / (2 * h);
    }
    // the force of each unit multiplier: F is linear in lambda, one solve serves every lambda
    if (!gramMap(m)) {
      m.JpT.compute(m.Jp.transpose());
      m.JpTJt = m.JpT.solve(m.J.transpose());
    }
    m.map_q = q;
    m.have_map = true;
  }
  // eq. 19: the joint-space constraint force f = J^T lambda, mapped to the tool point
  return m.JpTJt * lambda;
}

void ArmGeometry::tableJacobians(const VectorCRef& q) {
  Impl& m = *impl_;
  const std::vector<double>& l = m.table->lengths();
  // J (PlanarWorktable::jacobian) at q's angles, kept for tool(q)
  tableAngles(q[0], q[1], m.th1, m.th2);
  m.J(0, 1) = l[1] * m.th2.c;
  m.J(0, 0) = l[0] * m.th1.c;
  m.J(0, 0) += m.J(0, 1);
  // J_p by the central differences of force() (q1 +- h moves both angles, q2 +- h theta_2
  // alone: theta_1 is q's)
  const double h = 1e-6;
  AngleTrig a, b;
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector3d plus, minus;
    for (int k = 0; k < 2; ++k) {
      const double qi = k == 0 ? q[i] + h : q[i] - h;
      if (i == 0) {
        tableAngles(qi, q[1], a, b);
        (k == 0 ? plus : minus) = tableTip(l, a, b);
      } else {
        double th = 0.0;
        th += q[0];
        th += qi;
        b.at(th);
        (k == 0 ? plus : minus) = tableTip(l, m.th1, b);
      }
    }
    m.Jp.col(i) = (plus - minus) / (2 * h);
  }
}

struct CartesianSink::State {
  const Scenario& sc;
  double t_from;
  ArmGeometry geo;
  bool active;
  int n, r;
  std::vector<int> cq, cqd, cl, cld;
  Vector q, qd, lam, lamd, ones;
  std::FILE* file = nullptr;
  std::string path;
  double sum_e = 0, max_e = 0, max_en = 0, sum_en = 0, max_et = 0, sum_fn = 0, max_fe = 0;
  double sum_fe = 0;
  long count = 0;
  State(const Scenario& s, double t)
      : sc(s),
        t_from(t),
        geo(s),
        active(bool(s.tool_point)),
        n(s.model->nq()),
        r(s.constraint->dim()),
        q(n),
        qd(n),
        lam(r),
        lamd(r),
        ones(Vector::Ones(r)) {}
};

CartesianSink::CartesianSink(const Scenario& scenario, double t_from, const std::string& path)
    : st_(std::make_unique<State>(scenario, t_from)) {
  if (!st_->active || path.empty()) return;
  st_->path = path;
  st_->file = std::fopen(path.c_str(), "w");
  if (st_->file == nullptr) throw std::runtime_error(path + ": cannot open for writing");
  std::fputs("t,x,y,z,x_d,y_d,z_d,e_n_mm,F_n\n", st_->file);
}

CartesianSink::~CartesianSink() {
  if (st_->file != nullptr) std::fclose(st_->file);
}

void CartesianSink::begin(const std::vector<std::string>& columns) {
  State& s = *st_;
  auto col = [&](const std::string& name) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
  };
  auto cols = [&](const std::string& base, int k, std::vector<int>& out) {
    out.resize(k);
    for (int i = 0; i < k; ++i)
      if ((out[i] = col(base + std::to_string(i + 1))) < 0) s.active = false;
  };
  if (col("t") != 0) s.active = false;
  cols("q_", s.n, s.cq);
  cols("qd_", s.n, s.cqd);
  cols("lambda_", s.r, s.cl);
  cols("lambda_d_", s.r, s.cld);
}

void CartesianSink::row(const double* v) {
  State& s = *st_;
  if (!s.active) return;
  // without a file, a row before t_from is not needed
  if (s.file == nullptr && v[0] < s.t_from) return;
  for (int i = 0; i < s.n; ++i) s.q[i] = v[s.cq[i]], s.qd[i] = v[s.cqd[i]];
  for (int j = 0; j < s.r; ++j) s.lam[j] = v[s.cl[j]], s.lamd[j] = v[s.cld[j]];
  // the force first: its map at q leaves q's angles for the tool point (two-link on its table)
  const Eigen::Vector3d F = s.geo.force(s.q, s.lam);
  const Eigen::Vector3d p = s.geo.tool(s.q), pd = s.geo.tool(s.qd), e = p - pd;
  // the normal: the direction of the force of lambda = 1 (the desired force's, when it is set)
  const Eigen::Vector3d Fd = s.geo.force(s.q, s.lamd);
  const Eigen::Vector3d nrm =
      Fd.norm() > 1e-12 ? Fd.normalized() : s.geo.force(s.q, s.ones).normalized();
  const double en = e.dot(nrm), fn = F.dot(nrm);
  if (s.file != nullptr) {
    const Eigen::Vector3d n1 = s.geo.force(s.q, s.ones).normalized();
    const double en1 = s.r == 1 ? 1e3 * e.dot(n1) : 0.0, fn1 = s.r == 1 ? F.dot(n1) : 0.0;
    std::fprintf(s.file, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.8g,%.8g\n", v[0], p.x(),
                 p.y(), p.z(), pd.x(), pd.y(), pd.z(), en1, fn1);
  }
  if (v[0] < s.t_from) return;
  const double et = (e - en * nrm).norm(), fe = fn - Fd.dot(nrm);
  s.sum_e += e.squaredNorm();
  s.max_e = std::max(s.max_e, e.norm());
  s.sum_en += en * en;
  s.max_en = std::max(s.max_en, std::abs(en));
  s.max_et = std::max(s.max_et, et);
  s.sum_fn += fn;
  s.sum_fe += fe * fe;
  s.max_fe = std::max(s.max_fe, std::abs(fe));
  ++s.count;
}

nlohmann::json CartesianSink::metrics() const {
  const State& s = *st_;
  if (!s.active || s.count == 0) return nullptr;
  const double c = static_cast<double>(s.count);
  return {{"from_t", s.t_from},
          {"rms_tool_error_mm", 1e3 * std::sqrt(s.sum_e / c)},
          {"max_tool_error_mm", 1e3 * s.max_e},
          {"rms_normal_tool_error_mm", 1e3 * std::sqrt(s.sum_en / c)},
          {"max_normal_tool_error_mm", 1e3 * s.max_en},
          {"max_tangential_tool_error_mm", 1e3 * s.max_et},
          {"mean_normal_force_N", s.sum_fn / c},
          {"rms_normal_force_error_N", std::sqrt(s.sum_fe / c)},
          {"max_normal_force_error_N", s.max_fe}};
}

void CartesianSink::finish() {
  State& s = *st_;
  if (s.file == nullptr) return;
  const bool bad = std::ferror(s.file) != 0;
  const bool closed = std::fclose(s.file) == 0;
  s.file = nullptr;
  if (bad || !closed) throw std::runtime_error(s.path + ": write error");
}

nlohmann::json cartesianMetrics(const Scenario& sc, const std::vector<std::string>& columns,
                                const std::vector<std::vector<double>>& cols, double t_from) {
  if (cols.empty()) return nullptr;
  CartesianSink sink(sc, t_from);
  sink.begin(columns);
  std::vector<double> row(columns.size());
  for (size_t k = 0; k < cols[0].size(); ++k) {
    for (size_t c = 0; c < columns.size(); ++c) row[c] = cols[c][k];
    sink.row(row.data());
  }
  return sink.metrics();
}

}  // namespace apfc
