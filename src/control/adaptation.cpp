#include "apfc/control/adaptation.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace apfc {

const char* toString(AdaptationLaw a) noexcept {
  switch (a) {
    case AdaptationLaw::Gradient:
      return "gradient";
    case AdaptationLaw::Composite:
      return "composite";
    case AdaptationLaw::Natural:
      return "natural";
    case AdaptationLaw::NaturalComposite:
      return "natural_composite";
  }
  return "unknown";
}

AdaptationLaw parseAdaptationLaw(const std::string& name) {
  if (name == "gradient") return AdaptationLaw::Gradient;
  if (name == "composite") return AdaptationLaw::Composite;
  if (name == "natural") return AdaptationLaw::Natural;
  if (name == "natural_composite") return AdaptationLaw::NaturalComposite;
  throw std::invalid_argument("adaptation: unknown value '" + name +
                              "' (gradient, composite, natural, natural_composite)");
}

Identifiability identifiability(const MatrixCRef& gram) {
  Identifiability id;
  if (gram.rows() == 0) return id;
  const Matrix sym = 0.5 * (gram + gram.transpose());
  Eigen::SelfAdjointEigenSolver<Matrix> es(sym, Eigen::EigenvaluesOnly);
  const Vector sigma = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  id.sigma_min = sigma.minCoeff();
  id.sigma_max = sigma.maxCoeff();
  for (int i = 0; i < sigma.size(); ++i)
    if (sigma[i] > 1e-8 * id.sigma_max && sigma[i] > 1e-12) ++id.rank;
  id.condition =
      id.sigma_min > 0.0 ? id.sigma_max / id.sigma_min : std::numeric_limits<double>::infinity();
  return id;
}

void projectRate(const VectorCRef& theta, const VectorCRef& theta_min, const VectorCRef& theta_max,
                 VectorRef theta_dot) noexcept {
  for (int i = 0; i < theta.size(); ++i) {
    if (theta[i] <= theta_min[i] && theta_dot[i] < 0.0) theta_dot[i] = 0.0;
    if (theta[i] >= theta_max[i] && theta_dot[i] > 0.0) theta_dot[i] = 0.0;
  }
}

}  // namespace apfc
