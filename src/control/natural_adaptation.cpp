#include "apfc/control/natural_adaptation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "apfc/model/rbd/pseudo_inertia.hpp"

namespace apfc {

namespace {

// positions of the upper triangle of a 4 x 4 matrix, row by row
constexpr int kRow[10] = {0, 0, 0, 0, 1, 1, 1, 2, 2, 3};
constexpr int kCol[10] = {0, 1, 2, 3, 1, 2, 3, 2, 3, 3};
// largest |log| of an eigenvalue of the step's exponential: J changes by at most e^10 per sample
// in any direction of the metric, so its conditioning stays representable at any step size
constexpr double kMaxLog = 10.0;
// smallest ratio of a pseudo-inertia's eigenvalues kept (real links: 1e-4 .. 1e-2)
constexpr double kMinRatio = 1e-10;

}  // namespace

void NaturalAdaptationParams::validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("NaturalAdaptationParams: " + what);
  };
  if (links < 0 || extra < 0) fail("links and extra must be >= 0");
  if (gamma.size() != links + extra) {
    fail("gamma: expected " + std::to_string(links + extra) + " entries, got " +
         std::to_string(gamma.size()));
  }
  for (Eigen::Index i = 0; i < gamma.size(); ++i) {
    if (!(gamma(i) > 0.0) || !std::isfinite(gamma(i))) {
      fail("gamma[" + std::to_string(i) + "]: expected finite > 0");
    }
  }
  if (!(composite_gain >= 0.0) || !std::isfinite(composite_gain)) {
    fail("composite_gain: expected finite >= 0");
  }
}

NaturalAdaptation::NaturalAdaptation(NaturalAdaptationParams params, int n)
    : prm_(std::move(params)), l_(10 * prm_.links + prm_.extra) {
  prm_.validate();
  if (n < 1) throw std::invalid_argument("NaturalAdaptation: n must be >= 1");
  theta_ = Vector::Zero(l_);
  e_ = Vector::Zero(n);
}

Eigen::Matrix4d NaturalAdaptation::linkMatrix(const VectorCRef& z, int i) const noexcept {
  Eigen::Matrix4d J;
  for (int k = 0; k < 10; ++k) J(kRow[k], kCol[k]) = J(kCol[k], kRow[k]) = z(10 * i + k);
  return J;
}

void NaturalAdaptation::storeLink(const Eigen::Matrix4d& J, int i, VectorRef z) const noexcept {
  // symmetrised, so that round-off cannot accumulate an asymmetry
  for (int k = 0; k < 10; ++k) z(10 * i + k) = 0.5 * (J(kRow[k], kCol[k]) + J(kCol[k], kRow[k]));
}

void NaturalAdaptation::initialState(const VectorCRef& theta0, VectorRef z) const {
  if (theta0.size() != l_ || z.size() != l_) {
    throw std::invalid_argument("NaturalAdaptation: theta0 and z need " + std::to_string(l_) +
                                " entries");
  }
  for (int i = 0; i < prm_.links; ++i) {
    const rbd::Vector10 pi = theta0.segment<10>(10 * i);
    if (!rbd::isPhysicallyConsistent(pi)) {
      throw std::invalid_argument(
          "NaturalAdaptation: link " + std::to_string(i + 1) +
          ": initial parameters not physically consistent (pseudo-inertia not positive "
          "definite, smallest eigenvalue " +
          std::to_string(rbd::pseudoInertiaMinEigenvalue(pi)) + ")");
    }
    storeLink(rbd::pseudoInertia(pi), i, z);
  }
  for (int j = 0; j < prm_.extra; ++j) {
    const double x = theta0(10 * prm_.links + j);
    if (!(x > 0.0) || !std::isfinite(x)) {
      throw std::invalid_argument("NaturalAdaptation: parameter " +
                                  std::to_string(10 * prm_.links + j) +
                                  ": initial value must be finite and > 0");
    }
    z(10 * prm_.links + j) = x;
  }
}

void NaturalAdaptation::theta(const VectorCRef& z, VectorRef theta) const noexcept {
  for (int i = 0; i < prm_.links; ++i) {
    theta.segment<10>(10 * i) = rbd::parametersFromPseudoInertia(linkMatrix(z, i));
  }
  theta.tail(prm_.extra) = z.tail(prm_.extra);
}

Status NaturalAdaptation::gradient(const VectorCRef& z, const MatrixCRef& Y, const VectorCRef& xb2,
                                   VectorRef g) noexcept {
  (void)z;
  g.noalias() = Y.transpose() * xb2;
  return g.allFinite() ? Status::Ok : Status::NonFinite;
}

Status NaturalAdaptation::gradient(const VectorCRef& z, const MatrixCRef& Y, const VectorCRef& xb2,
                                   const MatrixCRef& Yf, const VectorCRef& tau_f,
                                   VectorRef g) noexcept {
  // g = Y^T xb2 + k_e Y_f^T (Y_f theta_hat - tau_f)
  theta(z, theta_);
  e_.noalias() = Yf * theta_;
  e_ -= tau_f;
  g.noalias() = Y.transpose() * xb2;
  g.noalias() += prm_.composite_gain * (Yf.transpose() * e_);
  return g.allFinite() ? Status::Ok : Status::NonFinite;
}

Status NaturalAdaptation::rate(const VectorCRef& z, const VectorCRef& g,
                               VectorRef zdot) const noexcept {
  if (!g.allFinite() || !z.allFinite()) return Status::NonFinite;
  for (int i = 0; i < prm_.links; ++i) {
    // J_dot = -gamma^-1 J G J
    const Eigen::Matrix4d J = linkMatrix(z, i);
    const Eigen::Matrix4d G = rbd::pseudoInertiaDual(g.segment<10>(10 * i));
    storeLink(-(J * G * J) / prm_.gamma(i), i, zdot);
  }
  for (int j = 0; j < prm_.extra; ++j) {
    const int k = 10 * prm_.links + j;
    zdot(k) = -z(k) * z(k) * g(k) / prm_.gamma(prm_.links + j);
  }
  return Status::Ok;
}

Status NaturalAdaptation::advance(double h, VectorRef z, const VectorCRef& g) noexcept {
  if (!g.allFinite() || !z.allFinite() || !(h >= 0.0)) return Status::NonFinite;
  // check every factor first, so that a failure leaves z unchanged
  for (int i = 0; i < prm_.links; ++i) {
    llt_.compute(linkMatrix(z, i));
    if (llt_.info() != Eigen::Success) return Status::NonFinite;
  }
  for (int i = 0; i < prm_.links; ++i) {
    // J+ = L exp(-h / gamma L^T G L) L^T (exponential map of the log-det metric)
    llt_.compute(linkMatrix(z, i));
    const Eigen::Matrix4d L = llt_.matrixL();
    const Eigen::Matrix4d G = rbd::pseudoInertiaDual(g.segment<10>(10 * i));
    const Eigen::Matrix4d B = L.transpose() * G * L;
    const Eigen::Matrix4d A = (-0.5 * h / prm_.gamma(i)) * (B + B.transpose());
    eig_.compute(A);
    const Eigen::Vector4d ex = eig_.eigenvalues().array().max(-kMaxLog).min(kMaxLog).exp();
    const Eigen::Matrix4d V = eig_.eigenvectors();
    const Eigen::Matrix4d LV = L * V;
    Eigen::Matrix4d Jp = LV * ex.asDiagonal() * LV.transpose();
    if (!Jp.allFinite()) return Status::NonFinite;
    // keep the condition number below 1 / kMinRatio, so that round-off cannot make J indefinite
    eig_.compute(0.5 * (Jp + Jp.transpose()));
    const double floor = kMinRatio * eig_.eigenvalues()(3);
    if (eig_.eigenvalues()(0) < floor) {
      const Eigen::Matrix4d W = eig_.eigenvectors();
      Jp = W * eig_.eigenvalues().cwiseMax(floor).asDiagonal() * W.transpose();
    }
    storeLink(Jp, i, z);
  }
  for (int j = 0; j < prm_.extra; ++j) {
    const int k = 10 * prm_.links + j;
    const double mu = -h * z(k) * g(k) / prm_.gamma(prm_.links + j);
    const double x = z(k) * std::exp(std::max(-kMaxLog, std::min(kMaxLog, mu)));
    if (!std::isfinite(x)) return Status::NonFinite;
    z(k) = x;
  }
  return Status::Ok;
}

double NaturalAdaptation::minEigenvalue(const VectorCRef& z) const noexcept {
  double out = std::numeric_limits<double>::infinity();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig;
  for (int i = 0; i < prm_.links; ++i) {
    eig.compute(linkMatrix(z, i), Eigen::EigenvaluesOnly);
    out = std::min(out, eig.eigenvalues()(0));
  }
  for (int j = 0; j < prm_.extra; ++j) out = std::min(out, z(10 * prm_.links + j));
  return out;
}

double NaturalAdaptation::divergence(const VectorCRef& theta, const VectorCRef& theta_hat) const {
  double d = 0.0;
  for (int i = 0; i < prm_.links; ++i) {
    const Eigen::Matrix4d J = rbd::pseudoInertia(theta.segment<10>(10 * i));
    const Eigen::Matrix4d Jh = rbd::pseudoInertia(theta_hat.segment<10>(10 * i));
    const Eigen::LLT<Eigen::Matrix4d> fJ(J), fJh(Jh);
    const double logdet_J = 2.0 * fJ.matrixL().toDenseMatrix().diagonal().array().log().sum();
    const double logdet_Jh = 2.0 * fJh.matrixL().toDenseMatrix().diagonal().array().log().sum();
    d += logdet_Jh - logdet_J + fJh.solve(J).trace() - 4.0;
  }
  for (int j = 0; j < prm_.extra; ++j) {
    const int k = 10 * prm_.links + j;
    d += std::log(theta_hat(k) / theta(k)) + theta(k) / theta_hat(k) - 1.0;
  }
  return d;
}

}  // namespace apfc
