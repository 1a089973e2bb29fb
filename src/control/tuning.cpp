#include "apfc/control/tuning.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "apfc/control/adaptation.hpp"

namespace apfc {

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("tuning: " + what); }

// M_hat, the regressor at the reference and the tangent projector at every path sample
struct PathData {
  std::vector<Matrix> M, Y, N;
  std::vector<Matrix> Yg;  // the state-only (gravity) part Y(q, 0, 0, 0)
  Matrix M0;
};

PathData evaluatePath(const TuningProblem& p) {
  if (p.model == nullptr || p.constraint == nullptr) fail("model and constraint are required");
  const int n = p.model->nq(), l = p.model->numParameters(), r = p.constraint->dim();
  if (p.theta_hat0.size() != l) fail("theta_hat0: expected " + std::to_string(l) + " entries");
  if (p.q0.size() != n) fail("q0: expected " + std::to_string(n) + " entries");
  if (p.path.empty()) fail("path: at least one sample");
  if (!(p.Ts > 0.0) || !(p.rho > 0.0) || !(p.param_error >= 0.0)) {
    fail("Ts > 0, rho > 0 and param_error >= 0 expected");
  }
  auto rd = p.model->createData();
  auto cd = p.constraint->createData();
  PathData d;
  d.M0 = Matrix(n, n);
  p.model->mass(p.theta_hat0, p.q0, *rd, d.M0);
  Matrix J(r, n);
  for (std::size_t k = 0; k < p.path.size(); ++k) {
    const PathSample& s = p.path[k];
    Matrix M(n, n), Y(n, l);
    p.model->mass(p.theta_hat0, s.q, *rd, M);
    if (Eigen::LLT<Matrix>(M).info() != Eigen::Success) {
      fail("M_hat(theta_hat0) is not positive definite at path sample " + std::to_string(k));
    }
    p.model->regressor(s.q, s.qd, s.qd, s.qdd, *rd, Y);
    Matrix Yg(n, l);
    const Vector zero = Vector::Zero(n);
    p.model->regressor(s.q, zero, zero, zero, *rd, Yg);
    p.constraint->jacobian(s.q, *cd, J);
    // N = I - J^T (J J^T)^-1 J
    const Matrix N = Matrix::Identity(n, n) - J.transpose() * (J * J.transpose()).ldlt().solve(J);
    d.M.push_back(M);
    d.Y.push_back(Y);
    d.Yg.push_back(Yg);
    d.N.push_back(N);
  }
  return d;
}

// largest lambda of A x = lambda M x (A symmetric, M SPD) and its eigenvector
double largestGeneralised(const Matrix& A, const Matrix& M, Vector* vec = nullptr) {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> eig(A, M);
  const Eigen::Index last = A.rows() - 1;
  if (vec != nullptr) *vec = eig.eigenvectors().col(last);
  return eig.eigenvalues()(last);
}

double largestEigenvalue(const Matrix& A) {
  return Eigen::SelfAdjointEigenSolver<Matrix>(A, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

// spectral radius of the zero-order-hold error model of one joint (tuning.hpp)
double jointRadius(double Ts, double m, double k, double p) {
  const double c = k / m;
  Eigen::Matrix2d A;
  A << 1.0 - 0.5 * Ts * Ts * c * p, Ts - 0.5 * Ts * Ts * (p + c), -Ts * c * p, 1.0 - Ts * (p + c);
  return Eigen::EigenSolver<Eigen::Matrix2d>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

// kind and link of a parameter name, e.g. "mcy3R" -> ("mc", "3"), "Izz1" -> ("I", "1")
std::string groupOf(const std::string& name) {
  std::string letters, digits;
  for (char ch : name) {
    if (std::isdigit(static_cast<unsigned char>(ch))) {
      digits += ch;
    } else if (digits.empty()) {
      letters += ch;
    }
  }
  std::string kind = letters;
  if (letters.rfind("mc", 0) == 0) kind = "mc";
  if (!letters.empty() && letters[0] == 'I') kind = "I";
  return kind + "/" + digits;
}

// 0-based joint of a friction or armature parameter "fv3", "fc3", "ia3"; -1 for any other name
int frictionJoint(const std::string& name, int n) {
  if (name.size() < 3 ||
      !(name.rfind("fv", 0) == 0 || name.rfind("fc", 0) == 0 || name.rfind("ia", 0) == 0))
    return -1;
  for (std::size_t i = 2; i < name.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) return -1;
  const int k = std::stoi(name.substr(2)) - 1;
  return k >= 0 && k < n ? k : -1;
}

// The scale of a joint term (joint_friction_model.hpp: fv, fc, ia of joint k) from its start
// value and the physical rule r (a tenth of the joint's torque, that torque over the joint's
// speed, or a tenth of the inertia the joint moves; see designGains). A nominal value (datasheet
// friction, armature) is known to within a few times its size, unlike a link's mass: s =
// kJointNominal |theta_hat0|, so the joint terms adapt kJointNominal^2 times faster relative to
// their size than the links. The rule is for a zero start only (the gradient law's unknown
// friction). As a floor under a nonzero start it let the Coulomb terms of the iiwa's
// weight-bearing joints (s = 4.8 N m against 0.1 N m) take up the links' weight error within
// 0.1 s, and under a placeholder start (1e-6) the natural law, whose rate grows with x^2 /
// theta_hat0^2, diverged (docs/mujoco-plant.md, "Joint terms in the design").
constexpr double kJointNominal = 6.0;

double jointTermScale(double theta0, double rule) {
  return theta0 != 0.0 ? kJointNominal * std::abs(theta0) : rule;
}

}  // namespace

std::string TuningMargins::violation() const {
  std::ostringstream os;
  if (!(bound < 2.0)) {
    os << "sampled loop: (1 + delta) T_s lambda_max(M_hat^-1 (K_v + rho^2/eps^2 I)) = " << bound
       << " >= 2 at path sample " << sample << ", joint " << joint + 1;
  } else if (!(condition46 > 0.0)) {
    os << "condition (46): lambda_min(K_v - P^-1/4) = " << condition46 << " <= 0";
  } else if (!(composite_bound < 2.0)) {
    os << "composite step: T_s k_e lambda_max(Gamma1^-1 Y_t^T Y_t) = " << composite_bound
       << " >= 2";
  }
  return os.str();
}

namespace {

TuningMargins margins(const TuningProblem& p, const PathData& d, const MatrixCRef& K_v,
                      const MatrixCRef& P, double eps_min, const MatrixCRef& Gamma1, double k_e) {
  const int n = p.model->nq();
  const double kappa = eps_min > 0.0 ? p.rho * p.rho / (eps_min * eps_min) : 0.0;
  const Matrix Keff = K_v + kappa * Matrix::Identity(n, n);
  const Matrix Ks = 0.5 * (Keff + Keff.transpose());
  TuningMargins m;
  // the coupled bound along the path
  for (std::size_t k = 0; k < d.M.size(); ++k) {
    Vector v;
    const double b = (1.0 + p.param_error) * p.Ts * largestGeneralised(Ks, d.M[k], &v);
    if (b > m.bound || m.sample < 0) {
      m.bound = b;
      m.sample = static_cast<int>(k);
      v.cwiseAbs().maxCoeff(&m.joint);
    }
  }
  // per joint at q0
  m.joint_radius.resize(n);
  for (int i = 0; i < n; ++i)
    m.joint_radius(i) = jointRadius(p.Ts, d.M0(i, i), Keff(i, i), P(i, i));
  // (46): K_v - P^-1 / 4 positive definite
  const Matrix c46 = 0.5 * (K_v + K_v.transpose()) - 0.25 * P.inverse();
  m.condition46 =
      Eigen::SelfAdjointEigenSolver<Matrix>(0.5 * (c46 + c46.transpose()), Eigen::EigenvaluesOnly)
          .eigenvalues()(0);
  // composite: T_s k_e lambda_max(Gamma1^-1 Y_t^T Y_t), Y_t = N Y (the filtered regressor's
  // low-frequency value)
  const Eigen::LLT<Matrix> G(Gamma1);
  if (G.info() != Eigen::Success) fail("Gamma1 must be symmetric positive definite");
  for (std::size_t k = 0; k < d.M.size(); ++k) {
    const Matrix Yt = d.N[k] * d.Y[k];
    m.composite_bound =
        std::max(m.composite_bound, p.Ts * k_e * largestGeneralised(Yt.transpose() * Yt, Gamma1));
  }
  return m;
}

// The reference's period: the first return of q_d towards its start, i.e. the first local minimum
// of |q_d(t) - q_d(0)| after its first local maximum; the path's length when it never returns.
double pathPeriod(const TuningProblem& p) {
  const std::size_t m = p.path.size();
  auto dist = [&p](std::size_t k) { return (p.path[k].q - p.path[0].q).norm(); };
  std::size_t k = 1;
  while (k + 1 < m && !(dist(k) > dist(k - 1) && dist(k) >= dist(k + 1))) ++k;  // the maximum
  while (k + 1 < m && !(dist(k) < dist(k - 1) && dist(k) <= dist(k + 1))) ++k;  // the return
  return static_cast<double>(k + 1 < m ? k : m) * p.path_dt;
}

}  // namespace

TuningMargins checkGains(const TuningProblem& problem, const MatrixCRef& K_v, const MatrixCRef& P,
                         double eps_min, const MatrixCRef& Gamma1, double composite_gain) {
  const PathData d = evaluatePath(problem);
  const int n = problem.model->nq(), l = problem.model->numParameters();
  if (K_v.rows() != n || K_v.cols() != n || P.rows() != n || P.cols() != n) {
    fail("K_v and P must be " + std::to_string(n) + " x " + std::to_string(n));
  }
  if (Gamma1.rows() != l || Gamma1.cols() != l) fail("Gamma1 must be l x l");
  return margins(problem, d, K_v, P, eps_min, Gamma1, composite_gain);
}

TuningResult designGains(const TuningProblem& p, const TuningOptions& o) {
  const PathData d = evaluatePath(p);
  const int n = p.model->nq(), l = p.model->numParameters();
  const double grow = 1.0 + p.param_error;
  TuningResult t;

  // K_v = omega_v M_s, half the budget to K_v along the path. The shape M_s: M_hat(q0) (the
  // velocity loop's poles at omega_v on every joint at the start), or the path's harmonic mean
  // H = (mean_path M_hat^-1)^-1 when M_hat(q0) is below the cap and H allows more: an inertia with
  // a small eigenvalue whose direction turns along the path (a thin wrist) makes
  // lambda_max(M_hat^-1 M0) large (random arm 15: omega_v 0.84 rad/s), while H is small along
  // every such direction
  double c_path = 0.0, c_harm = 0.0, minv_path = 0.0;
  Matrix Minv_mean = Matrix::Zero(n, n);
  for (const Matrix& M : d.M) {
    c_path = std::max(c_path, largestGeneralised(d.M0, M));
    minv_path = std::max(minv_path, largestGeneralised(Matrix::Identity(n, n), M));
    Minv_mean += M.llt().solve(Matrix::Identity(n, n));
  }
  Matrix H = (Minv_mean / static_cast<double>(d.M.size())).llt().solve(Matrix::Identity(n, n));
  H = 0.5 * (H + H.transpose()).eval();
  for (const Matrix& M : d.M) c_harm = std::max(c_harm, largestGeneralised(H, M));
  const bool harmonic =
      c_harm < c_path && 0.5 * o.loop_budget / (grow * p.Ts * c_path) < o.bandwidth_max;
  const double c_shape = harmonic ? c_harm : c_path;
  t.omega_v = std::min(o.bandwidth_max, 0.5 * o.loop_budget / (grow * p.Ts * c_shape));
  t.K_v = t.omega_v * (harmonic ? H : Matrix(0.5 * (d.M0 + d.M0.transpose())));

  // P = p I, raised if needed to satisfy (46) with a factor 2: p lambda_min(K_v) >= 1/2
  const double kv_min =
      Eigen::SelfAdjointEigenSolver<Matrix>(t.K_v, Eigen::EigenvaluesOnly).eigenvalues()(0);
  double pgain = o.p_ratio * t.omega_v;
  pgain = std::max(pgain, 0.5 / kv_min);
  t.P = Vector::Constant(n, pgain);

  // eps_min: the rest of the budget to rho^2/eps^2 by Weyl's inequality
  double kv_path = 0.0;
  for (const Matrix& M : d.M) kv_path = std::max(kv_path, largestGeneralised(t.K_v, M));
  const double kappa = (o.loop_budget / (grow * p.Ts) - kv_path) / minv_path;
  if (!(kappa > 0.0)) fail("no room for the robust term's damping: lower bandwidth_max");
  t.eps_min = p.rho / std::sqrt(kappa);

  // parameter scales: |theta_j|, floored within its kind and link and by the torque resolution
  const std::vector<std::string> names = p.model->parameterNames();
  std::map<std::string, double> group_max;
  for (int j = 0; j < l; ++j) {
    double& g = group_max[groupOf(names[static_cast<std::size_t>(j)])];
    g = std::max(g, std::abs(p.theta_hat0(j)));
  }
  double tau_max = 0.0;
  Vector ycol = Vector::Zero(l);
  for (const Matrix& Y : d.Y) {
    tau_max = std::max(tau_max, (Y * p.theta_hat0).cwiseAbs().maxCoeff());
    ycol += Y.colwise().squaredNorm().transpose();
  }
  ycol = (ycol / static_cast<double>(d.Y.size())).cwiseSqrt();
  // the joint friction and armature (zero nominal values, joint_friction_model.hpp) from a
  // physical rule instead: ia_k from the inertia its joint moves, M_hat_kk(q0); fc_k from the
  // joint's torque along the path (its weight with gravity), tau_k = max_path max(|G_k|, |tau_k|);
  // fv_k = that torque over the joint's speed, at least 1 rad/s; each times floor_fraction
  Vector tau_joint = Vector::Zero(n), speed = Vector::Constant(n, 1.0);
  for (std::size_t k = 0; k < d.Y.size(); ++k) {
    tau_joint = tau_joint.cwiseMax((d.Y[k] * p.theta_hat0).cwiseAbs())
                    .cwiseMax((d.Yg[k] * p.theta_hat0).cwiseAbs());
    speed = speed.cwiseMax(p.path[k].qd.cwiseAbs());
  }
  t.scale.resize(l);
  for (int j = 0; j < l; ++j) {
    const std::string& name = names[static_cast<std::size_t>(j)];
    const int joint = frictionJoint(name, n);
    if (joint >= 0) {
      const char kind = name[1];  // fv, fc, ia
      const double rule = o.floor_fraction * (kind == 'a'   ? d.M0(joint, joint)
                                              : kind == 'c' ? tau_joint(joint)
                                                            : tau_joint(joint) / speed(joint));
      t.scale(j) = std::max(jointTermScale(p.theta_hat0(j), rule), 1e-12);
      continue;
    }
    const double floor_kind = o.floor_fraction * group_max[groupOf(name)];
    const double floor_torque = ycol(j) > 0.0 ? o.torque_floor * tau_max / ycol(j) : 0.0;
    t.scale(j) = std::max({std::abs(p.theta_hat0(j)), floor_kind, floor_torque, 1e-12});
  }

  // Gamma1_j = Lambda / (omega_a^2 s_j^2), Lambda = max_path lambda_max(M^-1 Y S^2 Y^T): the
  // adaptation's coupling with xb2 oscillates at omega_a. Its pace: the gravity share g of Lambda
  // (the state-only part Y(q, 0, 0, 0), which the tracking transient does not change) sets
  // omega_a = (r0 + (r1 - r0) g) omega_v, from r1 = 1/2 (the coupled pair critically damped,
  // its slow pole at omega_v / 4) when the weight dominates to r0 = 1/10 when the velocity terms
  // do (they grow with the transient's velocities, which the design at the reference cannot bound)
  double Lambda = 0.0, Lambda_t = 0.0, Lambda_g = 0.0;
  for (std::size_t k = 0; k < d.M.size(); ++k) {
    const Matrix YS = d.Y[k] * t.scale.asDiagonal();
    Lambda = std::max(Lambda, largestGeneralised(YS * YS.transpose(), d.M[k]));
    const Matrix YgS = d.Yg[k] * t.scale.asDiagonal();
    Lambda_g = std::max(Lambda_g, largestGeneralised(YgS * YgS.transpose(), d.M[k]));
    const Matrix YtS = d.N[k] * YS;
    Lambda_t = std::max(Lambda_t, largestEigenvalue(YtS.transpose() * YtS));
  }
  const double share = Lambda > 0.0 ? std::min(1.0, Lambda_g / Lambda) : 0.0;
  t.omega_a =
      (o.adaptation_ratio + (o.adaptation_ratio_gravity - o.adaptation_ratio) * share) * t.omega_v;
  if (!(Lambda > 0.0)) fail("the regressor vanishes along the path");
  t.Gamma1 = (Lambda / (t.omega_a * t.omega_a)) * t.scale.cwiseAbs2().cwiseInverse();

  // composite: k_e lambda_max(Gamma1^-1 Y_t^T Y_t) = omega_a, filter lambda_f = omega_a
  t.filter_bandwidth = t.omega_a;
  t.composite_gain = Lambda_t > 0.0 ? Lambda / (t.omega_a * Lambda_t) : 0.0;

  // the metric's cutoff as the observability floor's (observability_floor.hpp): a direction is
  // not identified within the run T when sigma_i < sigma_c = sigma_tau sqrt(T_s) / delta, with
  // sigma_tau = lambda_f max_path lambda_max(M_hat) sqrt(2) sigma_q / T_s, sigma_i^2 its energy
  // over the run in relative units. The metric's G_bar is that energy over T and D_e is
  // Lambda_t S^-2, so the same cutoff in the metric's units is sigma_c^2 / (T Lambda_t).
  double m_max = 0.0;
  for (const Matrix& M : d.M) m_max = std::max(m_max, largestEigenvalue(M));
  const double sigma_tau = t.filter_bandwidth * m_max * std::sqrt(2.0) * p.encoder_noise / p.Ts;
  const double T_run = static_cast<double>(d.M.size()) * p.path_dt;
  // the cutoff's start-up schedule (docs/tuning-history.md, "The cutoff's schedule"): the start's
  // tracking transient meets the cutoff rho_0, the slow weak directions the final rho_f once the
  // record has seen a quarter of the motion (the reference's tangent turned through 90 degrees);
  // constant (T = 0) when rho_0 = rho_f, the default
  t.composite_cutoff = o.cutoff_final;
  t.composite_cutoff_start = o.cutoff_start;
  t.composite_cutoff_time =
      o.cutoff_start != o.cutoff_final ? o.cutoff_period_fraction * pathPeriod(p) : 0.0;
  t.composite_forgetting = CompositeAdaptationParams{}.forgetting;
  if (p.param_error > 0.0 && Lambda_t > 0.0) {
    const double sigma_c = sigma_tau * std::sqrt(p.Ts) / p.param_error;
    t.cutoff_noise = sigma_c * sigma_c / (T_run * Lambda_t);
  }

  t.margins = margins(p, d, t.K_v, Matrix(t.P.asDiagonal()), t.eps_min,
                      Matrix(t.Gamma1.asDiagonal()), t.composite_gain);
  return t;
}

}  // namespace apfc
