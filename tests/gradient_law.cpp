// The paper's gradient law (eq. 31, parameter_adaptation.hpp): a diagonal Gamma1^-1 applied entry
// by entry gives the dense product's bits on random inputs, signed zeros included, and a
// non-diagonal Gamma1 keeps the dense product.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cstring>
#include <random>

#include "apfc/control/parameter_adaptation.hpp"

using namespace apfc;

namespace {

bool sameBits(const Vector& a, const Vector& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

// a random vector with a few exact zeros of either sign (the entries a zero column of Y or a zero
// error gives) and a few tiny and huge entries
Vector randomWithZeros(int size, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 9);
  Vector v(size);
  for (int i = 0; i < size; ++i) {
    switch (kind(rng)) {
      case 0:
        v[i] = 0.0;
        break;
      case 1:
        v[i] = -0.0;
        break;
      case 2:
        v[i] = 1e-300 * u(rng);
        break;
      case 3:
        v[i] = 1e100 * u(rng);
        break;  // products stay finite
      default:
        v[i] = u(rng);
    }
  }
  return v;
}

// the dense route of eq. 31, gradientRate with the full Gamma1^-1, as GradientAdaptation ran it
// before its diagonal route
Vector denseRate(const Matrix& Gamma1, const Matrix& Y, const Vector& xb2) {
  const Matrix Gamma1_inv = Gamma1.inverse();
  Vector ytx(Y.cols()), xdot(Y.cols());
  gradientRate(Gamma1_inv, Y, xb2, ytx, xdot);
  return xdot;
}

Vector lawRate(GradientAdaptation& law, const Matrix& Y, const Vector& xb2) {
  const Vector q = Vector::Zero(Y.rows());
  const VectorCRef qr(q);
  const AdaptationPoint p{0.0, qr, qr, Y, xb2, qr};
  Vector xdot(Y.cols());
  const Vector x = Vector::Zero(Y.cols());
  EXPECT_EQ(law.rate(p, x, xdot), Status::Ok);
  return xdot;
}

}  // namespace

TEST(GradientLaw, DiagonalProductHasTheDenseBitsOnSignedZerosAndRandomEntries) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> g(0.01, 100.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int l = 1 + trial % 50;
    Vector d(l);
    for (int i = 0; i < l; ++i) d[i] = 1.0 / g(rng);
    const Matrix Gamma1_inv = d.asDiagonal();
    const Vector ytx = randomWithZeros(l, rng);
    Vector dense(l), diag(l);
    dense.noalias() = -Gamma1_inv * ytx;
    gradientRateDiagonal(d, ytx, diag);
    ASSERT_TRUE(sameBits(dense, diag)) << "l = " << l << ", trial " << trial;
  }
}

TEST(GradientLaw, DiagonalGamma1TakesTheDiagonalRouteWithTheDenseBits) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> g(0.1, 50.0);
  int zeros = 0;
  for (int trial = 0; trial < 100; ++trial) {
    // the iiwa's sizes (n = 7, l = 43: the unrolled Y^T xb2) and others (the dynamic product)
    const int n = trial % 2 == 0 ? 7 : 1 + trial % 6;
    const int l = trial % 2 == 0 ? 43 : 1 + trial % 30;
    Matrix Y(n, l);
    for (int c = 0; c < l; ++c) Y.col(c) = randomWithZeros(n, rng);
    for (int c = 0; c < l; c += 5) Y.col(c).setZero();  // Y^T xb2 exactly zero there
    const Vector xb2 = randomWithZeros(n, rng);
    const Matrix Gamma1 = trial % 3 == 0
                              ? Matrix(10.0 * Matrix::Identity(l, l))
                              : Matrix(Vector::NullaryExpr(l, [&] { return g(rng); }).asDiagonal());
    GradientAdaptation law(Vector::Zero(l), Gamma1);
    ASSERT_TRUE(law.diagonalGain());
    const Vector rate = lawRate(law, Y, xb2);
    ASSERT_TRUE(sameBits(rate, denseRate(Gamma1, Y, xb2))) << "n = " << n << ", l = " << l;
    zeros += static_cast<int>((rate.array() == 0.0).count());
  }
  EXPECT_GT(zeros, 0);  // the zero entries, where the sign of a zero could differ, were exercised
}

TEST(GradientLaw, NonDiagonalGamma1KeepsTheDenseProduct) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 7, l = 43;
  Matrix A(l, l);
  for (int i = 0; i < l * l; ++i) A.data()[i] = u(rng);
  Matrix Gamma1 = A * A.transpose() + Matrix::Identity(l, l);
  GradientAdaptation law(Vector::Zero(l), Gamma1);
  EXPECT_FALSE(law.diagonalGain());
  // one off-diagonal entry is enough to keep the dense route
  Matrix Gamma1b = 10.0 * Matrix::Identity(l, l);
  Gamma1b(3, 5) = Gamma1b(5, 3) = 0.5;
  GradientAdaptation law_b(Vector::Zero(l), Gamma1b);
  EXPECT_FALSE(law_b.diagonalGain());
  Matrix Y(n, l);
  for (int i = 0; i < n * l; ++i) Y.data()[i] = u(rng);
  Vector xb2(n);
  for (int i = 0; i < n; ++i) xb2[i] = u(rng);
  EXPECT_TRUE(sameBits(lawRate(law, Y, xb2), denseRate(Gamma1, Y, xb2)));
  EXPECT_TRUE(sameBits(lawRate(law_b, Y, xb2), denseRate(Gamma1b, Y, xb2)));
}
