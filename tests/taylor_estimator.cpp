// The piecewise Taylor representation of section II: exactness for polynomials (eq. 6 with
// h = 0), the remainder bound (eq. 12), interval handling and the continuity option.
#include "apfc/estimation/taylor_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace apfc;

TEST(TaylorEstimator, PolynomialOfDegreePMinusOneIsExact) {
  // a polynomial of degree p - 1 equals its p-term Taylor expansion: remainder h_i = 0
  for (int p = 1; p <= 5; ++p) {
    TaylorParams tp;
    tp.p = p;
    tp.T = 0.4;
    TaylorSeriesEstimator est(2, tp);
    Eigen::VectorXd psi(2 * p);
    est.reset(0.0, psi);
    est.startNextInterval(psi);  // interval 1: t_j = 0.4
    const double tj = est.intervalStart();
    ASSERT_DOUBLE_EQ(tj, 0.4);
    // lambda_1(t) = sum_k c_k (t - tj)^k / k!, lambda_2 = 2 lambda_1: psi holds the derivatives
    for (int k = 0; k < p; ++k) {
      psi[k] = 1.0 + k;
      psi[p + k] = 2.0 * (1.0 + k);
    }
    Eigen::VectorXd lam(2);
    for (double t : {0.4, 0.55, 0.79}) {
      est.estimate(t, psi, lam);
      double ref = 0, w = 1;
      for (int k = 0; k < p; ++k) {
        ref += (1.0 + k) * w;
        w *= (t - tj) / (k + 1);
      }
      EXPECT_NEAR(lam[0], ref, 1e-14 * (1 + std::abs(ref)));
      EXPECT_NEAR(lam[1], 2 * ref, 1e-14 * (1 + std::abs(ref)));
      // W_lambda psi equals the estimate, and W^T s is the transpose product
      Eigen::MatrixXd W(2, 2 * p);
      est.regressor(t, W);
      EXPECT_LT((W * psi - lam).norm(), 1e-13);
      Eigen::VectorXd s(2), wts(2 * p);
      s << 0.7, -1.3;
      est.regressorTransposeTimes(t, s, wts);
      EXPECT_LT((W.transpose() * s - wts).norm(), 1e-14);
    }
  }
}

TEST(TaylorEstimator, RemainderObeysEquation12) {
  // lambda(t) = sin(w t): |lambda^(p)| <= w^p =: G. On each interval the remainder of the
  // p-term expansion at t_j is at most G (t - t_j)^p / p! <= G T^p / p!, within eq. 12's
  // m G T^(p-1) / (p-1)! (taken with m = 1, the active interval's term alone).
  const double w = 3.0;
  for (int p = 1; p <= 4; ++p) {
    for (double T : {0.05, 0.2, 0.4}) {
      TaylorParams tp;
      tp.p = p;
      tp.T = T;
      TaylorSeriesEstimator est(1, tp);
      Eigen::VectorXd psi(p), lam(1);
      est.reset(0.0, psi);
      const double G = std::pow(w, p);
      double fact = 1;
      for (int k = 2; k <= p; ++k) fact *= k;
      const double tight = G * std::pow(T, p) / fact;
      const double paper = G * std::pow(T, p - 1) / (fact / p);
      double worst = 0;
      for (int j = 0; j < 10; ++j) {
        if (j > 0) est.startNextInterval(psi);
        const double tj = est.intervalStart();
        for (int k = 0; k < p; ++k) psi[k] = std::pow(w, k) * std::sin(w * tj + k * M_PI / 2);
        for (int s = 0; s <= 20; ++s) {
          const double t = tj + T * s / 20.0;
          est.estimate(t, psi, lam);
          worst = std::max(worst, std::abs(std::sin(w * t) - lam[0]));
        }
      }
      EXPECT_LE(worst, tight * (1 + 1e-9)) << "p=" << p << " T=" << T;
      EXPECT_LE(tight, paper * (1 + 1e-12));
      // the bound is not vacuous: the error reaches a good part of it
      EXPECT_GT(worst, 0.05 * tight) << "p=" << p << " T=" << T;
    }
  }
}

TEST(TaylorEstimator, NewIntervalStartsAtZeroOrContinues) {
  TaylorParams tp;
  tp.p = 3;
  tp.T = 0.5;
  TaylorSeriesEstimator reset_est(1, tp);
  tp.continuity = true;
  TaylorSeriesEstimator cont_est(1, tp);
  Eigen::VectorXd a(3), b(3), lam(1), lam2(1);
  reset_est.reset(0.0, a);
  cont_est.reset(0.0, b);
  a << 1.0, 2.0, -4.0;
  b = a;
  cont_est.estimate(0.5, b, lam);  // the old polynomial at the boundary
  reset_est.startNextInterval(a);
  cont_est.startNextInterval(b);
  EXPECT_EQ(a.norm(), 0.0);  // paper-literal: coefficients start at zero
  cont_est.estimate(0.5, b, lam2);
  EXPECT_NEAR(lam2[0], lam[0], 1e-14);  // continuity: value carried across t_j
  // and the whole polynomial is the same function (re-expansion, not just the value)
  Eigen::VectorXd old(3);
  old << 1.0, 2.0, -4.0;
  const double t = 0.8, s_old = t, s_new = t - 0.5;
  const double f_old = old[0] + old[1] * s_old + old[2] * s_old * s_old / 2;
  const double f_new = b[0] + b[1] * s_new + b[2] * s_new * s_new / 2;
  EXPECT_NEAR(f_new, f_old, 1e-13);
  EXPECT_EQ(cont_est.interval(), 1);
  EXPECT_DOUBLE_EQ(cont_est.nextBoundary(), 1.0);
}
