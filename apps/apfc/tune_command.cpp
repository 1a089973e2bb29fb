#include "tune_command.hpp"

#include <iostream>
#include <sstream>
#include <stdexcept>

namespace apfc::cli {

TuningProblem tuningProblem(const Scenario& s) {
  TuningProblem p;
  p.model = s.model.get();
  p.constraint = s.constraint.get();
  p.theta_hat0 = s.paper.theta_hat0;
  p.q0 = s.q0;
  p.Ts = s.sim.control_period;
  p.rho = s.paper.rho_f;
  const Vector& theta = s.model->parameters();
  p.param_error = theta.norm() > 0.0 ? (s.paper.theta_hat0 - theta).norm() / theta.norm() : 0.0;
  auto ref = s.makeMotionReference();
  Reference r(s.model->nq(), s.constraint->dim(), 0);
  for (double t = 0.0; t < s.sim.duration; t += 0.01) {
    if (ref->evaluate(t, r) != Status::Ok) {
      throw std::invalid_argument("the reference failed at t = " + std::to_string(t) + " s");
    }
    p.path.push_back({r.q, r.qd, r.qdd});
  }
  return p;
}

std::string tuningYaml(const TuningResult& t) {
  std::ostringstream os;
  os.precision(4);
  auto list = [&os](const Vector& v) {
    os << "[";
    for (Eigen::Index k = 0; k < v.size(); ++k) os << (k ? ", " : "") << v(k);
    os << "]";
  };
  os << "# gains designed from the model (docs/tuning.md): omega_v = " << t.omega_v
     << " rad/s, omega_a = " << t.omega_a << " rad/s\n";
  os << "# margins: sampled loop bound " << t.margins.bound << " (< 2; joint "
     << t.margins.joint + 1 << "), joint radii up to " << t.margins.joint_radius.maxCoeff()
     << " (< 1), condition (46) " << t.margins.condition46 << " (> 0), composite step "
     << t.margins.composite_bound << " (< 2)\n";
  os << "K_v: ";
  list(t.K_v);
  os << "\nP: ";
  list(t.P);
  os << "\neps_min: " << t.eps_min << "\nGamma1: ";
  list(t.Gamma1);
  os << "\ncomposite: {gain: " << t.composite_gain << ", filter_bandwidth: " << t.filter_bandwidth
     << "}\n";
  return os.str();
}

int tuneCommand(const Scenario& s, std::ostream& out) {
  try {
    out << tuningYaml(designGains(tuningProblem(s)));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << s.file << ": controller: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace apfc::cli
