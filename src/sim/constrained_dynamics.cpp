#include "apfc/sim/constrained_dynamics.hpp"

#include <cmath>

#include "apfc/constraint/worktable.hpp"
#include "apfc/model/two_link.hpp"

namespace apfc {

// The solve's interface; one implementation, SizedKernel, for two workspace types.
struct ConstrainedDynamics::Kernel {
  virtual ~Kernel() = default;
  virtual Status solve(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau,
                       VectorRef qdd, VectorRef lambda) noexcept = 0;
  virtual Status solveGeneral(double t, const VectorCRef& q, const VectorCRef& qd,
                              const VectorCRef& tau, VectorRef qdd, VectorRef lambda) noexcept = 0;
};

// The workspace with matrices of at most MaxN x MaxN (M), MaxR x MaxN (J) (Eigen::Dynamic: any).
template <int MaxN, int MaxR>
struct ConstrainedDynamics::SizedKernel final : ConstrainedDynamics::Kernel {
  using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN, MaxN>;
  using MatRN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxR, MaxN>;
  using MatNR = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN, MaxR>;
  using MatR = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxR, MaxR>;
  using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxN, 1>;
  using VecR = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxR, 1>;

  const ConstrainedDynamics& d;
  const TwoLinkModel* two_link;  // the two-link's M and C qd + G in one call (else null)
  std::unique_ptr<RobotData> rdata;
  std::unique_ptr<ConstraintData> cdata;
  MatN M;                   // mass matrix (n x n)
  MatRN J;                  // constraint Jacobian (r x n)
  MatNR MinvJt;             // M^-1 J^T (n x r)
  MatR S;                   // Schur complement J M^-1 J^T (r x r)
  VecN h, Td, rhs, a_free;  // C qd + G, disturbance, tau - h - T_d, M^-1 rhs (n)
  VecR b, phi, jdqd;        // constraint right-hand side, Phi(q), Jdot qd (r)
  Eigen::LLT<MatN> Mllt;
  Eigen::LLT<MatR> Sllt;
  // the last solve(): its inputs and outputs
  bool memo = false;
  double memo_t = 0.0;
  VecN memo_q, memo_qd, memo_tau, memo_qdd;
  VecR memo_lambda;
  Status memo_status = Status::Ok;

  explicit SizedKernel(const ConstrainedDynamics& dyn)
      : d(dyn),
        two_link(dynamic_cast<const TwoLinkModel*>(&dyn.model_)),
        rdata(dyn.model_.createData()),
        cdata(dyn.constraint_.createData()),
        Td(VecN::Zero(dyn.n_)),
        Mllt(dyn.n_),
        Sllt(dyn.r_) {
    const int n = dyn.n_, r = dyn.r_;
    M.resize(n, n), J.resize(r, n), MinvJt.resize(n, r), S.resize(r, r);
    for (VecN* v : {&h, &rhs, &a_free, &memo_q, &memo_qd, &memo_tau, &memo_qdd}) v->resize(n);
    for (VecR* v : {&b, &phi, &jdqd, &memo_lambda}) v->resize(r);
  }

  Status solve(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau,
               VectorRef qdd, VectorRef lambda) noexcept override {
    // the same inputs as the last call: its outputs
    if (memo && t == memo_t && q == memo_q && qd == memo_qd && tau == memo_tau) {
      qdd = memo_qdd;
      lambda = memo_lambda;
      return memo_status;
    }
    memo_status =
        d.r_ == 1 ? solveOne(t, q, qd, tau, qdd, lambda) : solveGeneral(t, q, qd, tau, qdd, lambda);
    memo = true, memo_t = t;
    memo_q = q, memo_qd = qd, memo_tau = tau;
    memo_qdd = qdd, memo_lambda = lambda;
    return memo_status;
  }

  Status solveOne(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau,
                  VectorRef qdd, VectorRef lambda) noexcept {
    Status s = unconstrained(t, q, qd, tau);
    if (s != Status::Ok) return s;

    // r = 1: S = J M^-1 J^T is a scalar, its Cholesky factor sqrt(S) and its only pivot S; the
    // pivot-ratio test of the general path reduces to S > min_rcond S
    const double Ss = J.row(0).dot(MinvJt.col(0));
    if (!(Ss > 0.0) || !(Ss > d.opt_.min_rcond * Ss)) return Status::SingularConstraint;
    if (!(Ss * M.trace() > d.opt_.min_sigma * d.opt_.min_sigma)) return Status::SingularConstraint;

    // lambda = (J a_free + Jdot qd + Baumgarte terms) / S, qdd = a_free - M^-1 J^T lambda,
    // divided by sqrt(S) twice, as the general path's factor does, so that both paths agree to
    // the last bit (the paper's run, chattering after 10 s, would otherwise drift by 1e-7 rad)
    const double bb = constraintRhs(q, qd);
    const double L = std::sqrt(Ss);
    lambda(0) = (bb / L) / L;
    qdd = a_free;
    qdd.noalias() -= lambda(0) * MinvJt.col(0);
    if (!qdd.allFinite() || !lambda.allFinite()) return Status::NonFinite;
    return Status::Ok;
  }

  Status solveGeneral(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau,
                      VectorRef qdd, VectorRef lambda) noexcept override {
    Status s = unconstrained(t, q, qd, tau);
    if (s != Status::Ok) return s;

    // Schur complement S = J M^-1 J^T
    S.noalias() = J * MinvJt;
    Sllt.compute(S);
    if (Sllt.info() != Eigen::Success) return Status::SingularConstraint;
    // conditioning from the factor's pivots (LLT::rcond() allocates for r >= 2)
    const auto piv = Sllt.matrixLLT().diagonal().cwiseAbs2();
    const double pivot = piv.minCoeff();
    if (!(pivot > d.opt_.min_rcond * piv.maxCoeff())) return Status::SingularConstraint;
    if (!(pivot * M.trace() > d.opt_.min_sigma * d.opt_.min_sigma))
      return Status::SingularConstraint;

    // lambda = S^-1 (J a_free + Jdot qd + Baumgarte terms)
    constraintRhs(q, qd);
    lambda = b;
    Sllt.solveInPlace(lambda);

    // qdd = a_free - M^-1 J^T lambda
    qdd = a_free;
    qdd.noalias() -= MinvJt * lambda;
    if (!qdd.allFinite() || !lambda.allFinite()) return Status::NonFinite;
    return Status::Ok;
  }

  // M, its factor, a_free = M^-1 (tau - h - T_d), J and M^-1 J^T at (t, q, qd)
  Status unconstrained(double t, const VectorCRef& q, const VectorCRef& qd,
                       const VectorCRef& tau) noexcept {
    // M a_free = tau - C qd - G - T_d
    if (two_link != nullptr) {
      two_link->massAndBias(d.theta_, q, qd, M, h);
    } else {
      d.model_.mass(d.theta_, q, *rdata, M);
      d.model_.bias(d.theta_, q, qd, *rdata, h);
    }
    rhs = tau - h;
    if (d.dist_ != nullptr && d.dist_->active()) {
      d.dist_->torque(t, q, qd, Td);
      rhs -= Td;
    }
    if (d.n_ == 2) return factorTwo(q);
    Mllt.compute(M);
    if (Mllt.info() != Eigen::Success) return Status::NonFinite;
    a_free = rhs;
    Mllt.solveInPlace(a_free);

    // J and M^-1 J^T
    d.constraint_.jacobian(q, *cdata, J);
    MinvJt = J.transpose();
    Mllt.solveInPlace(MinvJt);
    return Status::Ok;
  }

  // n = 2: M = L L^T, a_free and M^-1 J^T written out, with the operations of Eigen's LLT in the
  // same order (its unblocked factor, its vector substitution dividing by the pivots and its
  // matrix substitution multiplying by their reciprocals), so the results are the same bits
  Status factorTwo(const VectorCRef& q) noexcept {
    const double x0 = M(0, 0);
    if (x0 <= 0.0) return Status::NonFinite;
    const double L00 = std::sqrt(x0), L10 = M(1, 0) / L00;
    const double x1 = M(1, 1) - L10 * L10;
    if (x1 <= 0.0) return Status::NonFinite;
    const double L11 = std::sqrt(x1);
    // a_free: L y = rhs (forward), then L^T a_free = y (backward, from the last row)
    double y0 = rhs(0), y1 = rhs(1);
    if (y0 != 0.0) {
      y0 /= L00;
      y1 -= y0 * L10;
    }
    if (y1 != 0.0) y1 /= L11;  // forward, row 1
    if (y1 != 0.0) y1 /= L11;  // backward, row 1
    y0 -= L10 * y1;
    if (y0 != 0.0) y0 /= L00;
    a_free(0) = y0;
    a_free(1) = y1;
    // M^-1 J^T, column by column: forward, then backward
    d.constraint_.jacobian(q, *cdata, J);
    MinvJt = J.transpose();
    const double i00 = 1.0 / L00, i11 = 1.0 / L11;
    for (int j = 0; j < d.r_; ++j) {
      double u0 = MinvJt(0, j) * i00;
      double u1 = (MinvJt(1, j) - u0 * L10) * i11;
      u1 *= i11;
      u0 = (u0 - L10 * u1) * i00;
      MinvJt(0, j) = u0;
      MinvJt(1, j) = u1;
    }
    return Status::Ok;
  }

  // b = J a_free + Jdot qd + 2 alpha J qd + beta^2 Phi (r); returns b(0)
  double constraintRhs(const VectorCRef& q, const VectorCRef& qd) noexcept {
    d.constraint_.jdotQd(q, qd, *cdata, jdqd);
    b.noalias() = J * a_free;
    b += jdqd;
    const DynamicsOptions& o = d.opt_;
    if (o.baumgarte_alpha > 0.0) b.noalias() += (2.0 * o.baumgarte_alpha) * (J * qd);
    if (o.baumgarte_beta > 0.0) {
      d.constraint_.phi(q, *cdata, phi);
      b += (o.baumgarte_beta * o.baumgarte_beta) * phi;
    }
    return b(0);
  }
};

// The paper's arm on its worktable (TwoLinkModel, PlanarWorktable of two links, r = 1): M, C qd + G
// (eq. 60), J, Jdot qd and Phi (eq. 61, 63) from one sine and cosine of q2, q1 and q1 + q2, in
// scalars, by the operations of SizedKernel's r = 1 path and of the model's and the constraint's
// functions in the same order, so the results are the same bits (test
// ConstrainedDynamics.TwoLinkTableKernelGivesTheSizedKernelBits); solveGeneral() is SizedKernel's.
struct ConstrainedDynamics::TwoLinkTableKernel final : ConstrainedDynamics::Kernel {
  const ConstrainedDynamics& d;
  SizedKernel<7, 3> general;
  Eigen::Matrix<double, 5, 1> pi;  // the true base parameters (constant)
  double g, l0, l1, y0;
  Eigen::Vector2d Td = Eigen::Vector2d::Zero();
  bool memo = false;
  double memo_t = 0.0, mq0 = 0, mq1 = 0, mqd0 = 0, mqd1 = 0, mtau0 = 0, mtau1 = 0;
  double mqdd0 = 0, mqdd1 = 0, mlambda = 0;
  Status memo_status = Status::Ok;

  TwoLinkTableKernel(const ConstrainedDynamics& dyn, const TwoLinkModel& model,
                     const PlanarWorktable& table)
      : d(dyn),
        general(dyn),
        pi(model.baseParameters(dyn.theta_)),
        g(model.params().g),
        l0(table.lengths()[0]),
        l1(table.lengths()[1]),
        y0(table.height()) {}

  Status solveGeneral(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau,
                      VectorRef qdd, VectorRef lambda) noexcept override {
    return general.solveGeneral(t, q, qd, tau, qdd, lambda);
  }

  Status solve(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau,
               VectorRef qdd, VectorRef lambda) noexcept override {
    return solveAt(t, q, qd, tau, qdd, lambda, nullptr);
  }

  // trig: cos, sin of theta_1 and theta_2 at q (null: computed here)
  Status solveAt(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau,
                 VectorRef qdd, VectorRef lambda, const double* trig) noexcept {
    // the same inputs as the last call: its outputs
    if (memo && t == memo_t && q[0] == mq0 && q[1] == mq1 && qd[0] == mqd0 && qd[1] == mqd1 &&
        tau[0] == mtau0 && tau[1] == mtau1) {
      qdd[0] = mqdd0, qdd[1] = mqdd1, lambda[0] = mlambda;
      return memo_status;
    }
    memo_status = solveOne(t, q, qd, tau, qdd, lambda, trig);
    memo = true, memo_t = t;
    mq0 = q[0], mq1 = q[1], mqd0 = qd[0], mqd1 = qd[1], mtau0 = tau[0], mtau1 = tau[1];
    mqdd0 = qdd[0], mqdd1 = qdd[1], mlambda = lambda[0];
    return memo_status;
  }

  Status solveOne(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& tau,
                  VectorRef qdd, VectorRef lambda, const double* trig) noexcept {
    // the angles of the constraint's loops: theta_1 = 0 + q1, theta_2 = theta_1 + q2
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    double tr[4];
    if (trig == nullptr) {
      double th = 0.0;
      th += q[0];
      tr[0] = std::cos(th), tr[1] = std::sin(th);
      th += q[1];
      tr[2] = std::cos(th), tr[3] = std::sin(th);
      trig = tr;
    }
    const double c1 = trig[0], s1 = trig[1], c12 = trig[2], s12 = trig[3];
    // M and C qd + G (eq. 60), TwoLinkModel::massAndBias
    const double M00 = pi[0] + pi[2] + 2.0 * pi[1] * c2, M01 = pi[2] + pi[1] * c2, M11 = pi[2];
    const double hh = pi[1] * s2;
    double h0 = -hh * (2.0 * qd[0] + qd[1]) * qd[1];
    double h1 = hh * qd[0] * qd[0];
    if (g != 0.0) {
      h0 += g * (pi[3] * c1 + pi[4] * c12);
      h1 += g * pi[4] * c12;
    }
    double rhs0 = tau[0] - h0, rhs1 = tau[1] - h1;
    if (d.dist_ != nullptr && d.dist_->active()) {
      d.dist_->torque(t, q, qd, Td);
      rhs0 -= Td[0];
      rhs1 -= Td[1];
    }
    // M = L L^T and a_free = M^-1 rhs: SizedKernel::factorTwo
    const double x0 = M00;
    if (x0 <= 0.0) return Status::NonFinite;
    const double L00 = std::sqrt(x0), L10 = M01 / L00;
    const double x1 = M11 - L10 * L10;
    if (x1 <= 0.0) return Status::NonFinite;
    const double L11 = std::sqrt(x1);
    double y0f = rhs0, y1f = rhs1;
    if (y0f != 0.0) {
      y0f /= L00;
      y1f -= y0f * L10;
    }
    if (y1f != 0.0) y1f /= L11;
    if (y1f != 0.0) y1f /= L11;
    y0f -= L10 * y1f;
    if (y0f != 0.0) y0f /= L00;
    const double a0 = y0f, a1 = y1f;
    // J (PlanarWorktable::jacobian) and M^-1 J^T
    double J0 = l0 * c1;
    const double J1 = l1 * c12;
    J0 += J1;
    const double i00 = 1.0 / L00, i11 = 1.0 / L11;
    double u0 = J0 * i00;
    double u1 = (J1 - u0 * L10) * i11;
    u1 *= i11;
    u0 = (u0 - L10 * u1) * i00;
    // S = J M^-1 J^T and its tests (SizedKernel::solveOne)
    const double Ss = J0 * u0 + J1 * u1;
    if (!(Ss > 0.0) || !(Ss > d.opt_.min_rcond * Ss)) return Status::SingularConstraint;
    if (!(Ss * (M00 + M11) > d.opt_.min_sigma * d.opt_.min_sigma))
      return Status::SingularConstraint;
    // b = J a_free + Jdot qd + 2 alpha J qd + beta^2 Phi (PlanarWorktable::jdotQd, phi)
    double thd = 0.0, acc = 0.0;
    thd += qd[0];
    acc -= l0 * s1 * thd * thd;
    thd += qd[1];
    acc -= l1 * s12 * thd * thd;
    double b = J0 * a0 + J1 * a1;
    b += acc;
    const DynamicsOptions& o = d.opt_;
    if (o.baumgarte_alpha > 0.0) {
      // Eigen's (2 alpha) * (J * qd): the factor folded into J's entries
      const double a2 = 2.0 * o.baumgarte_alpha;
      b += (a2 * J0) * qd[0] + (a2 * J1) * qd[1];
    }
    if (o.baumgarte_beta > 0.0) {
      double y = 0.0;
      y += l0 * s1;
      y += l1 * s12;
      b += (o.baumgarte_beta * o.baumgarte_beta) * (y - y0);
    }
    const double L = std::sqrt(Ss);
    const double lam = (b / L) / L;
    lambda[0] = lam;
    qdd[0] = a0 - lam * u0;
    qdd[1] = a1 - lam * u1;
    if (!std::isfinite(qdd[0]) || !std::isfinite(qdd[1]) || !std::isfinite(lam))
      return Status::NonFinite;
    return Status::Ok;
  }
};

ConstrainedDynamics::ConstrainedDynamics(const RobotModel& model, const Vector& theta,
                                         const HolonomicConstraint& constraint,
                                         const Disturbance* disturbance,
                                         const DynamicsOptions& options)
    : model_(model),
      theta_(theta),
      constraint_(constraint),
      dist_(disturbance),
      opt_(options),
      n_(model.nq()),
      r_(constraint.dim()),
      fixed_(options.fixed_size && n_ <= 7 && r_ <= 3) {
  const auto* two_link = dynamic_cast<const TwoLinkModel*>(&model);
  const auto* table = dynamic_cast<const PlanarWorktable*>(&constraint);
  if (fixed_ && options.closed_form_two_link && two_link != nullptr && table != nullptr &&
      n_ == 2 && table->nq() == 2) {
    kernel_ = std::make_unique<TwoLinkTableKernel>(*this, *two_link, *table);
    two_link_table_ = true;
  } else if (fixed_) {
    kernel_ = std::make_unique<SizedKernel<7, 3>>(*this);
  } else {
    kernel_ = std::make_unique<SizedKernel<Eigen::Dynamic, Eigen::Dynamic>>(*this);
  }
}

ConstrainedDynamics::~ConstrainedDynamics() = default;

Status ConstrainedDynamics::solve(double t, const VectorCRef& q, const VectorCRef& qd,
                                  const VectorCRef& tau, VectorRef qdd, VectorRef lambda) noexcept {
  return kernel_->solve(t, q, qd, tau, qdd, lambda);
}

Status ConstrainedDynamics::solveAtAngles(double t, const VectorCRef& q, const VectorCRef& qd,
                                          const VectorCRef& tau, VectorRef qdd, VectorRef lambda,
                                          const double* trig) noexcept {
  if (!two_link_table_) return kernel_->solve(t, q, qd, tau, qdd, lambda);
  return static_cast<TwoLinkTableKernel&>(*kernel_).solveAt(t, q, qd, tau, qdd, lambda, trig);
}

Status ConstrainedDynamics::solveGeneral(double t, const VectorCRef& q, const VectorCRef& qd,
                                         const VectorCRef& tau, VectorRef qdd,
                                         VectorRef lambda) noexcept {
  return kernel_->solveGeneral(t, q, qd, tau, qdd, lambda);
}

}  // namespace apfc
