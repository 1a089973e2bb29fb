#include "apfc/control/projected_regressors.hpp"

namespace apfc {

void projectedRegressorsDense(const MatrixCRef& N, const MatrixCRef& Nd, const MatrixCRef& Phi,
                              const MatrixCRef& Xi, MatrixRef NPhi, MatrixRef out) noexcept {
  NPhi.noalias() = N * Phi;
  out.noalias() = N * Xi;
  out.noalias() -= Nd * Phi;
}

void projectedRegressors(const MatrixCRef& J, const MatrixCRef& Jd, const MatrixCRef& Jp,
                         const MatrixCRef& Jpd, const MatrixCRef& N, const MatrixCRef& Nd,
                         const MatrixCRef& Phi, const MatrixCRef& Xi, MatrixRef NPhi,
                         MatrixRef out) noexcept {
  if (J.rows() > 3 || Phi.cols() > kMaxProjectedColumns) {
    projectedRegressorsDense(N, Nd, Phi, Xi, NPhi, out);
    return;
  }
  if (J.rows() == 1) {
    // one constraint: row vectors, so that the products are matrix-vector ones
    using Row = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxProjectedColumns>;
    Row a(Phi.cols()), b(Phi.cols());
    a.noalias() = J.row(0) * Phi;
    b.noalias() = J.row(0) * Xi;
    b.noalias() -= Jd.row(0) * Phi;
    NPhi = Phi;
    NPhi.noalias() -= Jp.col(0) * a;
    out = Xi;
    out.noalias() -= Jp.col(0) * b;
    out.noalias() += Jpd.col(0) * a;
    return;
  }
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, 3,
                             kMaxProjectedColumns>;
  // J Phi and J Xi - Jdot Phi (r x l), on the stack
  Rows JPhi(J.rows(), Phi.cols()), JXi(J.rows(), Phi.cols());
  JPhi.noalias() = J * Phi;
  JXi.noalias() = J * Xi;
  JXi.noalias() -= Jd * Phi;
  // N Phi = Phi - J^+ (J Phi),  N Xi - Ndot Phi = Xi - J^+ (J Xi - Jdot Phi) + Jp_dot (J Phi)
  NPhi = Phi;
  NPhi.noalias() -= Jp * JPhi;
  out = Xi;
  out.noalias() -= Jp * JXi;
  out.noalias() += Jpd * JPhi;
}

}  // namespace apfc
