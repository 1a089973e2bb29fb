// The composite filter's projected regressors (projected_regressors.hpp): the route through J
// equals the dense n x n products to rounding for consistent N, Ndot of a random J, Jdot, for
// r = 1 to 3, and takes the dense route itself beyond its stack scratch (r = 4, l > 512).
#include "apfc/control/projected_regressors.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

namespace apfc {
namespace {

struct Projector {
  Projector(int n, int r, unsigned seed) {
    std::srand(seed);
    J = Matrix::Random(r, n);
    Jd = Matrix::Random(r, n);
    const Matrix A = (J * J.transpose()).llt().solve(Matrix::Identity(r, r));
    const Matrix Ad = -A * (Jd * J.transpose() + J * Jd.transpose()) * A;
    Jp = J.transpose() * A;
    Jpd = Jd.transpose() * A + J.transpose() * Ad;
    N = Matrix::Identity(n, n) - Jp * J;
    Nd = -(Jpd * J + Jp * Jd);
  }
  Matrix J, Jd, Jp, Jpd, N, Nd;
};

TEST(ProjectedRegressors, ThroughJEqualsTheDenseProducts) {
  for (int r = 1; r <= 4; ++r) {
    for (int l : {10, 70, 600}) {
      const int n = 7;
      const Projector p(n, r, static_cast<unsigned>(10 * r + l));
      const Matrix Phi = Matrix::Random(n, l), Xi = Matrix::Random(n, l);
      Matrix a(n, l), b(n, l), da(n, l), db(n, l);
      projectedRegressors(p.J, p.Jd, p.Jp, p.Jpd, p.N, p.Nd, Phi, Xi, a, b);
      projectedRegressorsDense(p.N, p.Nd, Phi, Xi, da, db);
      EXPECT_LT((a - da).norm(), 1e-13 * da.norm()) << "r " << r << " l " << l;
      EXPECT_LT((b - db).norm(), 1e-13 * db.norm()) << "r " << r << " l " << l;
      // N J^T = 0: N Phi has no component along J's rows
      EXPECT_LT((p.J * a).norm(), 1e-12 * Phi.norm()) << "r " << r << " l " << l;
      if (r > 3 || l > kMaxProjectedColumns) EXPECT_TRUE(a == da && b == db);
    }
  }
}

}  // namespace
}  // namespace apfc
