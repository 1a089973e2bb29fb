#include "tune_command.hpp"

#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "apfc/scenario/tuning_problem.hpp"

namespace apfc::cli {

TuningProblem tuningProblem(const Scenario& s) { return scenarioTuningProblem(s); }

std::string tuningYaml(const TuningResult& t, bool composite) {
  std::ostringstream os;
  os.precision(std::numeric_limits<double>::max_digits10);  // pasted back, the same doubles
  auto list = [&os](const Vector& v) {
    os << "[";
    for (Eigen::Index k = 0; k < v.size(); ++k) os << (k ? ", " : "") << v(k);
    os << "]";
  };
  {
    std::ostringstream c;
    c.precision(4);
    c << "# gains designed from the model (docs/tuning.md): omega_v = " << t.omega_v
      << " rad/s, omega_a = " << t.omega_a << " rad/s\n";
    c << "# margins: sampled loop bound " << t.margins.bound << " (< 2; joint "
      << t.margins.joint + 1 << "), joint radii up to " << t.margins.joint_radius.maxCoeff()
      << " (< 1), condition (46) " << t.margins.condition46 << " (> 0), composite step "
      << t.margins.composite_bound << " (< 2)\n";
    c << "# the metric's cutoff derived as the force-error floor's: " << t.cutoff_noise
      << " (not used, docs/tuning.md)\n";
    c << "# paste into the controller block:\n";
    os << c.str();
  }
  os << "  K_v: [";  // rows of the symmetric matrix omega_v M_hat(q0)
  for (Eigen::Index i = 0; i < t.K_v.rows(); ++i) {
    os << (i ? ",\n        " : "");
    list(t.K_v.row(i).transpose());
  }
  os << "]";
  os << "\n  P: ";
  list(t.P);
  os << "\n  eps_min: " << t.eps_min << "\n  Gamma1: ";
  list(t.Gamma1);
  os << "\n";
  // a composite law's keys; a named gain alone would select the plain metric, so the metric in
  // effect is named with its forgetting and cutoff
  if (composite) {
    os << "  composite: {gain: " << t.composite_gain << ", filter_bandwidth: " << t.filter_bandwidth
       << ", metric: " << (t.composite_least_squares ? "least_squares" : "plain")
       << ", forgetting: " << t.composite_forgetting << ", cutoff: " << t.composite_cutoff
       << ", cutoff_start: " << t.composite_cutoff_start
       << ", cutoff_time: " << t.composite_cutoff_time
       << ", cutoff_excitation: " << t.composite_cutoff_excitation << "}\n";
  }
  return os.str();
}

int tuneCommand(const Scenario& s, std::ostream& out) {
  try {
    TuningResult t = designGains(tuningProblem(s));
    // the metric in effect with its forgetting and cutoff: the file's, else the designed
    t.composite_cutoff = s.paper.composite.cutoff;
    t.composite_cutoff_start = s.paper.composite.cutoff_start;
    t.composite_cutoff_time = s.paper.composite.cutoff_time;
    t.composite_cutoff_excitation = s.paper.composite.cutoff_excitation;
    t.composite_forgetting = s.paper.composite.forgetting;
    t.composite_least_squares = s.paper.composite.least_squares;
    const bool composite = s.paper.adaptation == AdaptationLaw::Composite ||
                           s.paper.adaptation == AdaptationLaw::NaturalComposite;
    out << tuningYaml(t, composite);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << s.file << ": controller: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace apfc::cli
