#include "apfc/control/paper_params.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

namespace apfc {

namespace {

void requireSize(const Matrix& A, int rows, int cols, const char* name) {
  if (A.rows() != rows || A.cols() != cols)
    throw std::invalid_argument(std::string(name) + ": expected a " + std::to_string(rows) + "x" +
                                std::to_string(cols) + " matrix, got " + std::to_string(A.rows()) +
                                "x" + std::to_string(A.cols()));
}

void requireSpd(const Matrix& A, const char* name) {
  if (!A.allFinite()) throw std::invalid_argument(std::string(name) + ": non-finite entry");
  if ((A - A.transpose()).norm() > 1e-12 * (1.0 + A.norm()))
    throw std::invalid_argument(std::string(name) + ": expected a symmetric matrix");
  Eigen::SelfAdjointEigenSolver<Matrix> es(A, Eigen::EigenvaluesOnly);
  if (!(es.eigenvalues().minCoeff() > 0.0))
    throw std::invalid_argument(std::string(name) + ": expected a positive definite matrix");
}

}  // namespace

void PaperControllerParams::validate(int n, int r, int l) const {
  requireSize(K_v, n, n, "K_v");
  requireSpd(K_v, "K_v");
  requireSize(P, n, n, "P");
  requireSpd(P, "P");
  requireSize(K_f, n, n, "K_f");
  requireSpd(K_f, "K_f");
  if (!K_f.isDiagonal(0.0)) throw std::invalid_argument("K_f: expected a diagonal matrix (eq. 20)");
  requireSize(Gamma1, l, l, "Gamma1");
  requireSpd(Gamma1, "Gamma1");
  if (taylor.p < 1) throw std::invalid_argument("taylor.p: expected an integer >= 1");
  if (!(taylor.T > 0.0) || !std::isfinite(taylor.T))
    throw std::invalid_argument("taylor.T: expected a finite interval length > 0");
  requireSize(Gamma3, r * taylor.p, r * taylor.p, "Gamma3");
  requireSpd(Gamma3, "Gamma3");
  requireSize(B, n, n, "B");
  if (!B.allFinite() || std::abs(B.determinant()) < 1e-12)
    throw std::invalid_argument("B: expected a nonsingular matrix");
  auto nonneg = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(name) + ": expected a finite number >= 0");
  };
  nonneg(rho_lambda, "rho_lambda");
  nonneg(rho_f, "rho_f");
  nonneg(eta, "eta");
  nonneg(eps_min, "eps_min");
  if (!(k_eps > 0.0) || !std::isfinite(k_eps))
    throw std::invalid_argument("k_eps: expected a finite number > 0");
  if (!(eps0 > 0.0) || !std::isfinite(eps0))
    throw std::invalid_argument("eps0: expected a finite number > 0");
  if (theta_hat0.size() != l)
    throw std::invalid_argument("theta_hat0: expected " + std::to_string(l) + " entries");
  if (!theta_hat0.allFinite()) throw std::invalid_argument("theta_hat0: non-finite entry");

  // sensorless extensions
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(name) + ": expected a finite number > 0");
  };
  if (estimator == MultiplierEstimator::Blend) {
    if (!(blend.weight >= 0.0 && blend.weight <= 1.0))
      throw std::invalid_argument("blend.weight: expected a number in [0, 1]");
    if (blend.source != MultiplierEstimator::ModelMultiplier &&
        blend.source != MultiplierEstimator::MomentumObserver)
      throw std::invalid_argument("blend.source: expected model_multiplier or momentum_observer");
  }
  nonneg(model_multiplier.time_constant, "model_multiplier.time_constant");
  const bool mm_used = estimator == MultiplierEstimator::ModelMultiplier ||
                       (estimator == MultiplierEstimator::Blend &&
                        blend.source == MultiplierEstimator::ModelMultiplier);
  if (mm_used && model_multiplier.torque == MultiplierTorque::Held &&
      model_multiplier.time_constant == 0.0) {
    // one-sample loop lambda_k = lambda0 - w K_f lambda_{k-1}: needs w max(K_f) < 1
    const double w = estimator == MultiplierEstimator::Blend ? blend.weight : 1.0;
    if (w * K_f.diagonal().maxCoeff() >= 1.0)
      throw std::invalid_argument(
          "model_multiplier.torque: held without a filter closes the one-sample loop "
          "lambda_k = lambda0 - w K_f lambda_(k-1), unstable for w max(K_f) >= 1; set "
          "model_multiplier.time_constant > 0");
  }
  positive(momentum_observer.gain, "momentum_observer.gain");
  nonneg(composite.gain, "composite.gain");
  positive(composite.filter_bandwidth, "composite.filter_bandwidth");
  nonneg(inertia_floor, "inertia_floor");
  if (theta_min.size() != 0 || theta_max.size() != 0) {
    if (theta_min.size() != l)
      throw std::invalid_argument("theta_min: expected " + std::to_string(l) + " entries");
    if (theta_max.size() != l)
      throw std::invalid_argument("theta_max: expected " + std::to_string(l) + " entries");
    if (!theta_min.allFinite() || !theta_max.allFinite())
      throw std::invalid_argument("theta_min, theta_max: non-finite entry");
    if ((theta_min.array() > theta_max.array()).any())
      throw std::invalid_argument("theta_min: expected theta_min <= theta_max");
    if ((theta_hat0.array() < theta_min.array()).any() ||
        (theta_hat0.array() > theta_max.array()).any())
      throw std::invalid_argument("theta_hat0: expected inside [theta_min, theta_max]");
    if (!Gamma1.isDiagonal(0.0))
      throw std::invalid_argument("Gamma1: parameter bounds need a diagonal matrix");
  }
}

double rhoLambdaFromBound(const Vector& bound, double T, int p) {
  double fact = 1.0;
  for (int k = 2; k <= p - 1; ++k) fact *= k;
  return bound.sum() * std::pow(T, p - 1) / fact;
}

}  // namespace apfc
