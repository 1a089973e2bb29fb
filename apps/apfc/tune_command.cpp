#include "tune_command.hpp"

#include <iostream>
#include <sstream>
#include <stdexcept>

#include "apfc/scenario/tuning_problem.hpp"

namespace apfc::cli {

TuningProblem tuningProblem(const Scenario& s) { return scenarioTuningProblem(s); }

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
  os << "K_v: [";  // rows of the symmetric matrix omega_v M_hat(q0)
  for (Eigen::Index i = 0; i < t.K_v.rows(); ++i) {
    os << (i ? ",\n      " : "");
    list(t.K_v.row(i).transpose());
  }
  os << "]";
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
