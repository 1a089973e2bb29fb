// The composite metric's Cholesky kernels (control/lower_cholesky.hpp): L L^T = A and the solve
// against Eigen's LLT on random SPD matrices of every size 1..13 and the iiwa's 70 (the vector
// passes' tails included); the factor and the solve bit for bit those of one column at a time in
// scalar code (so the vector width cannot change them); a matrix that is not positive definite
// or has a NaN is refused.
#include "apfc/control/lower_cholesky.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <random>

#include "apfc/core/types.hpp"

namespace apfc {
namespace {

Matrix randomSpd(int n, std::mt19937& gen) {
  std::normal_distribution<double> nd;
  const Matrix B = Matrix::NullaryExpr(n, n, [&] { return nd(gen); });
  return B * B.transpose() / n + 1e-2 * Matrix::Identity(n, n);
}

// the same maths one entry at a time, in the kernels' order
void scalarFactor(const Matrix& A, Matrix& L, Vector& d) {
  const int n = static_cast<int>(A.rows());
  L.setZero(n, n);
  d.resize(n);
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) {
      double s = A(i, j);
      for (int k = 0; k < j; ++k) s -= L(j, k) * L(i, k);
      L(i, j) = s;
    }
    const double ljj = std::sqrt(L(j, j));
    d(j) = 1.0 / ljj;
    L(j, j) = ljj;
    for (int i = j + 1; i < n; ++i) L(i, j) *= d(j);
  }
}

void scalarSolve(const Matrix& L, const Vector& d, Vector& y) {
  const int n = static_cast<int>(y.size());
  for (int j = 0; j < n; ++j) {
    y(j) *= d(j);
    for (int i = j + 1; i < n; ++i) y(i) -= y(j) * L(i, j);
  }
  for (int j = n - 1; j >= 0; --j) {
    y(j) *= d(j);
    for (int i = 0; i < j; ++i) y(i) -= y(j) * L(j, i);
  }
}

TEST(LowerCholesky, FactorAndSolveMatchEigenAndTheScalarOrder) {
  std::mt19937 gen(11);
  std::normal_distribution<double> nd;
  for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 70}) {
    const Matrix A = randomSpd(n, gen);
    Matrix L = Matrix::Constant(n, n, 7.0), Lt = Matrix::Constant(n, n, 7.0);
    Vector d(n);
    ASSERT_TRUE(lowerCholesky(A.data(), n, n, L.data(), Lt.data(), d.data())) << n;
    const Matrix Lo = L.triangularView<Eigen::Lower>();
    const Eigen::LLT<Matrix> ref(A);
    EXPECT_LE((Lo - Matrix(ref.matrixL())).norm(), 1e-12 * Lo.norm()) << n;
    EXPECT_LE((Lo * Lo.transpose() - A).norm(), 1e-12 * A.norm()) << n;
    EXPECT_EQ(Matrix(Lt.triangularView<Eigen::Upper>()), Matrix(Lo.transpose())) << n;
    EXPECT_EQ(d, Lo.diagonal().cwiseInverse()) << n;
    Matrix Ls;
    Vector ds;
    scalarFactor(A, Ls, ds);
    EXPECT_EQ(Lo, Ls) << n;

    const Vector y = Vector::NullaryExpr(n, [&] { return nd(gen); });
    Vector x = y, xs = y;
    lowerCholeskySolve(L.data(), Lt.data(), d.data(), n, x.data());
    scalarSolve(Ls, ds, xs);
    EXPECT_EQ(x, xs) << n;
    const Vector xe = ref.solve(y);
    EXPECT_LE((x - xe).norm(), 1e-9 * xe.norm()) << n;
    EXPECT_LE((A * x - y).norm(), 1e-10 * y.norm()) << n;
  }
}

TEST(LowerCholesky, RefusesAMatrixThatIsNotPositiveDefinite) {
  std::mt19937 gen(5);
  const int n = 12;
  Matrix A = randomSpd(n, gen), L(n, n), Lt(n, n);
  Vector d(n);
  Matrix B = A;
  B(9, 9) = -1.0;  // a negative pivot at column 9
  EXPECT_FALSE(lowerCholesky(B.data(), n, n, L.data(), Lt.data(), d.data()));
  B = A;
  B(10, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(lowerCholesky(B.data(), n, n, L.data(), Lt.data(), d.data()));
  B = A;
  B(4, 4) = 0.0;
  B.col(4).tail(n - 4).setZero();  // a zero pivot
  EXPECT_FALSE(lowerCholesky(B.data(), n, n, L.data(), Lt.data(), d.data()));
  EXPECT_TRUE(lowerCholesky(A.data(), n, n, L.data(), Lt.data(), d.data()));
}

}  // namespace
}  // namespace apfc
