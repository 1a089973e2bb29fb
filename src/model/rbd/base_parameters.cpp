#include "apfc/model/rbd/base_parameters.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include "apfc/model/rbd/regressor.hpp"

namespace apfc::rbd {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

BaseParameters computeBaseParameters(const Chain& model, const Eigen::Vector3d& gravity,
                                     const BaseParameterOptions& options) {
  if (options.samples < 0) throw std::invalid_argument("BaseParameterOptions: samples < 0");
  if (!(options.tolerance > 0.0 && options.tolerance < 1.0)) {
    throw std::invalid_argument("BaseParameterOptions: tolerance must be in (0, 1)");
  }
  const int n = model.nq();
  const int p = (options.friction ? 12 : 10) * n;
  const int N = options.samples > 0 ? options.samples : 4 * p / n + 10;

  // stack regressor samples at random states
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ChainData data(model);
  Matrix W(static_cast<Eigen::Index>(N) * n, p);
  Vector q(n), qd(n), qr_d(n), qr_dd(n);
  for (int s = 0; s < N; ++s) {
    for (int i = 0; i < n; ++i) {
      const Joint& j = model.joint(i);
      const double fallback = j.type == JointType::Revolute ? kPi : 1.0;
      const double lo = std::isfinite(j.lower) ? j.lower : -fallback;
      const double hi = std::isfinite(j.upper) ? j.upper : fallback;
      q(i) = lo + 0.5 * (unit(rng) + 1.0) * (hi - lo);
      qd(i) = options.velocity_scale * unit(rng);
      qr_d(i) = options.velocity_scale * unit(rng);
      qr_dd(i) = options.acceleration_scale * unit(rng);
    }
    auto rows = W.middleRows(static_cast<Eigen::Index>(s) * n, n);
    jointTorqueRegressor(model, data, q, qd, qr_d, qr_dd, gravity, rows.leftCols(10 * n));
    if (options.friction) frictionRegressor(qd, qr_d, rows.rightCols(2 * n));
  }

  // unit-norm columns (structurally zero ones stay zero), then QR with column pivoting
  Vector scale(p);
  for (int c = 0; c < p; ++c) {
    const double norm = W.col(c).norm();
    scale(c) = norm > 1e-12 * std::sqrt(static_cast<double>(W.rows())) ? norm : 1.0;
    W.col(c) /= scale(c);
  }
  // the rank from a QR with column pivoting
  Eigen::ColPivHouseholderQR<Matrix> pivoted(W);
  pivoted.setThreshold(options.tolerance);
  const int r = static_cast<int>(pivoted.rank());

  // the independent set in natural order (Gautier 1991): a column is dependent when it lies in the
  // span of the columns before it, so later links' parameters regroup into earlier ones (Khalil's
  // convention, e.g. Izz1R = Izz1 + Iyy2 + ...); Gram-Schmidt with one re-orthogonalisation pass
  std::vector<int> independent;
  std::vector<int> dependent;
  Matrix basis(W.rows(), r);
  for (int c = 0; c < p; ++c) {
    Vector residual = W.col(c);
    const int k = static_cast<int>(independent.size());
    for (int pass = 0; pass < 2 && k > 0; ++pass) {
      residual -= basis.leftCols(k) * (basis.leftCols(k).transpose() * residual);
    }
    const double norm = residual.norm();
    if (k < r && norm > options.tolerance * std::max(1.0, W.col(c).norm())) {
      basis.col(k) = residual / norm;
      independent.push_back(c);
    } else {
      dependent.push_back(c);
    }
  }
  if (static_cast<int>(independent.size()) != r) {
    // the natural-order sweep disagreed with the rank decision: keep the pivoted choice
    const auto& perm = pivoted.colsPermutation().indices();
    independent.assign(perm.data(), perm.data() + r);
    dependent.assign(perm.data() + r, perm.data() + p);
    std::sort(independent.begin(), independent.end());
    std::sort(dependent.begin(), dependent.end());
  }

  // beta from W_d = W_b beta_s in the scaled columns, then un-scaled: beta = D_b^-1 beta_s D_d
  Matrix Wb(W.rows(), r), Wd(W.rows(), p - r);
  for (int a = 0; a < r; ++a) Wb.col(a) = W.col(independent[static_cast<std::size_t>(a)]);
  for (int b = 0; b < p - r; ++b) Wd.col(b) = W.col(dependent[static_cast<std::size_t>(b)]);
  BaseParameters map;
  map.num_full = p;
  map.beta = Eigen::ColPivHouseholderQR<Matrix>(Wb).solve(Wd);
  for (int b = 0; b < p - r; ++b) {
    for (int a = 0; a < r; ++a) {
      map.beta(a, b) *= scale(dependent[static_cast<std::size_t>(b)]) /
                        scale(independent[static_cast<std::size_t>(a)]);
    }
    // entries at round-off level relative to their column are structurally zero
    const double column_max = r > 0 ? map.beta.col(b).cwiseAbs().maxCoeff() : 0.0;
    for (int a = 0; a < r; ++a) {
      if (std::abs(map.beta(a, b)) <= 1e-10 * column_max) map.beta(a, b) = 0.0;
    }
  }
  map.independent = std::move(independent);
  map.dependent = std::move(dependent);

  const std::vector<std::string> full_names = regressorParameterNames(n, options.friction);
  for (int a = 0; a < r; ++a) {
    const bool regrouped = (map.beta.row(a).array() != 0.0).any();
    map.names.push_back(full_names[static_cast<std::size_t>(map.independent[a])] +
                        (regrouped ? "R" : ""));
  }
  return map;
}

void fullToBase(const BaseParameters& map, const VectorCRef& theta_full, VectorRef theta_base) {
  assert(theta_full.size() == map.num_full && theta_base.size() == map.rank());
  for (int a = 0; a < map.rank(); ++a) {
    double value = theta_full(map.independent[static_cast<std::size_t>(a)]);
    for (std::size_t b = 0; b < map.dependent.size(); ++b) {
      value += map.beta(a, static_cast<Eigen::Index>(b)) * theta_full(map.dependent[b]);
    }
    theta_base(a) = value;
  }
}

void baseToFull(const BaseParameters& map, const VectorCRef& theta_base, VectorRef theta_full) {
  assert(theta_full.size() == map.num_full && theta_base.size() == map.rank());
  theta_full.setZero();
  for (int a = 0; a < map.rank(); ++a) {
    theta_full(map.independent[static_cast<std::size_t>(a)]) = theta_base(a);
  }
}

void baseRegressor(const BaseParameters& map, const MatrixCRef& Y_full, MatrixRef Y_base) {
  assert(Y_full.cols() == map.num_full && Y_base.cols() == map.rank());
  assert(Y_base.rows() == Y_full.rows());
  // each run of consecutive independent columns (the list is ascending) copied in one loop over
  // its entries when both matrices' columns are contiguous (a copy: the same bits); Eigen's
  // column-by-column assignment spends more on its alignment dispatch than on the iiwa's seven
  // rows a column
  const Eigen::Index rows = Y_full.rows();
  if (Y_full.outerStride() != rows || Y_base.outerStride() != rows) {
    for (int a = 0; a < map.rank(); ++a) {
      Y_base.col(a) = Y_full.col(map.independent[static_cast<std::size_t>(a)]);
    }
    return;
  }
  const int r = map.rank();
  const int* b = map.independent.data();
  double* dst = Y_base.data();
  if (rows == 7) {
    // the iiwa's seven rows: one fixed-size column copy each (packets, no loop)
    using Column = Eigen::Matrix<double, 7, 1>;
    for (int a = 0; a < r; ++a)
      Eigen::Map<Column>(dst + 7 * a) = Eigen::Map<const Column>(Y_full.data() + 7 * b[a]);
    return;
  }
  for (int a = 0; a < r;) {
    int run = 1;
    while (a + run < r && b[a + run] == b[a] + run) ++run;
    const double* src = Y_full.data() + b[a] * rows;
    const Eigen::Index count = run * rows;
    for (Eigen::Index k = 0; k < count; ++k) dst[k] = src[k];
    dst += count;
    a += run;
  }
}

}  // namespace apfc::rbd
