#include "apfc/trajectory/fourier_excitation.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace apfc {

FourierExcitation::FourierExcitation(Vector q0, Matrix a, Matrix b, double period, int cycles,
                                     double t0)
    : q0_(std::move(q0)),
      a_(std::move(a)),
      b_(std::move(b)),
      period_(period),
      w_(2.0 * M_PI / period),
      cycles_(cycles),
      t0_(t0) {
  if (!(period > 0.0) || cycles < 1 || a_.rows() != q0_.size() || b_.rows() != q0_.size() ||
      a_.cols() != b_.cols() || a_.cols() < 1)
    throw std::invalid_argument(
        "FourierExcitation: expected period > 0, cycles >= 1, a and b of n x K");
}

Status FourierExcitation::evaluate(double t, Reference& ref) noexcept {
  // real-time safe: the series and its two derivatives (file comment)
  ref.q = q0_;
  ref.qd.setZero();
  ref.qdd.setZero();
  const double tau = t - t0_;
  if (tau <= 0.0 || tau >= duration()) return Status::Ok;
  const int K = static_cast<int>(a_.cols());
  const double s1 = std::sin(w_ * tau), c1 = std::cos(w_ * tau);
  for (int k = 1; k <= K; ++k) {
    const double wk = k * w_, sk = std::sin(wk * tau), ck = std::cos(wk * tau);
    // a: 1 - cos(k w t)
    ref.q += a_.col(k - 1) * (1.0 - ck);
    ref.qd += a_.col(k - 1) * (wk * sk);
    ref.qdd += a_.col(k - 1) * (wk * wk * ck);
    if (k < 2) continue;
    // b: sin(k w t) - k sin(w t)
    ref.q += b_.col(k - 1) * (sk - k * s1);
    ref.qd += b_.col(k - 1) * (wk * ck - k * w_ * c1);
    ref.qdd += b_.col(k - 1) * (-wk * wk * sk + k * w_ * w_ * s1);
  }
  return Status::Ok;
}

FourierExcitationDesign regressorCondition(const RobotModel& model, ReferenceGenerator& reference,
                                           double t0, double duration, int grid) {
  const int n = model.nq(), l = model.numParameters();
  auto data = model.createData();
  Reference ref(n, 0, 0);
  Matrix W(static_cast<Eigen::Index>(n) * grid, l), Y(n, l);
  for (int j = 0; j < grid; ++j) {
    reference.evaluate(t0 + duration * (j + 0.5) / grid, ref);
    model.regressor(ref.q, ref.qd, ref.qd, ref.qdd, *data, Y);
    W.middleRows(static_cast<Eigen::Index>(n) * j, n) = Y;
  }
  FourierExcitationDesign d;
  const double cmax = W.colwise().norm().maxCoeff();
  for (int c = 0; c < l; ++c)
    if (W.col(c).norm() > 1e-9 * cmax) d.identifiable.push_back(c);
  Matrix Wi(W.rows(), static_cast<Eigen::Index>(d.identifiable.size()));
  for (size_t c = 0; c < d.identifiable.size(); ++c) Wi.col(c) = W.col(d.identifiable[c]);
  Eigen::JacobiSVD<Matrix> svd(Wi);
  const Vector& sv = svd.singularValues();
  const double tol = sv.size() > 0 ? sv[0] * 1e-10 * static_cast<double>(W.rows()) : 0.0;
  d.rank = 0;
  for (int i = 0; i < sv.size(); ++i) d.rank += sv[i] > tol ? 1 : 0;
  d.condition = sv.size() > 0 && sv[sv.size() - 1] > 0.0 ? sv[0] / sv[sv.size() - 1]
                                                         : std::numeric_limits<double>::infinity();
  return d;
}

FourierExcitationDesign designFourierExcitation(const RobotModel& model,
                                                const FourierExcitationParams& p,
                                                const std::function<bool(const Vector&)>& ok) {
  const int n = model.nq(), K = p.harmonics;
  if (p.q0.size() != n || p.amplitude.size() != n || (p.amplitude.array() < 0.0).any() ||
      !(p.period > 0.0) || K < 1 || p.cycles < 1 || p.candidates < 1 || p.grid < 2)
    throw std::invalid_argument(
        "designFourierExcitation: expected q0 and amplitude of n (amplitude >= 0), period > 0, "
        "harmonics, cycles, candidates >= 1, grid >= 2");
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  FourierExcitationDesign best;
  best.condition = std::numeric_limits<double>::infinity();
  int admissible = 0;
  double worst = 0.0;
  Reference ref(n, 0, 0);
  for (int c = 0; c < p.candidates; ++c) {
    Matrix a(n, K), b(n, K);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < K; ++k) {
        a(i, k) = u(rng);
        b(i, k) = k == 0 ? 0.0 : u(rng);
      }
    // scale each joint to its amplitude (max over a fine grid of one period)
    FourierExcitation trial(p.q0, a, b, p.period, 1);
    Vector peak = Vector::Zero(n);
    for (int j = 0; j <= 4 * p.grid; ++j) {
      trial.evaluate(p.period * j / (4.0 * p.grid), ref);
      peak = peak.cwiseMax((ref.q - p.q0).cwiseAbs());
    }
    for (int i = 0; i < n; ++i) {
      const double s = peak[i] > 0.0 ? p.amplitude[i] / peak[i] : 0.0;
      a.row(i) *= s;
      b.row(i) *= s;
    }
    FourierExcitation scaled(p.q0, a, b, p.period, 1);
    bool pass = true;
    if (ok)
      for (int j = 0; j <= 4 * p.grid && pass; ++j) {
        scaled.evaluate(p.period * j / (4.0 * p.grid), ref);
        pass = ok(ref.q);
      }
    if (!pass) continue;
    ++admissible;
    FourierExcitationDesign d = regressorCondition(model, scaled, 0.0, p.period, p.grid);
    worst = std::max(worst, d.condition);
    if (d.condition < best.condition) {
      best = d;
      best.a = a;
      best.b = b;
    }
  }
  if (admissible == 0)
    throw std::runtime_error("designFourierExcitation: no admissible candidate among " +
                             std::to_string(p.candidates));
  best.admissible = admissible;
  best.worst_condition = worst;
  return best;
}

}  // namespace apfc
