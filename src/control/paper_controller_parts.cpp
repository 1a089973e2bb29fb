// The parts PaperController composes, chosen from its parameters (paper_controller.hpp's
// makeMultiplierSource, makeParameterAdaptation, makeParameterProjectors; configuration time).
#include <stdexcept>
#include <string>

#include "apfc/control/composite_adaptation.hpp"
#include "apfc/control/inertia_floor.hpp"
#include "apfc/control/natural_adaptation_law.hpp"
#include "apfc/control/paper_controller.hpp"
#include "apfc/estimation/blend_source.hpp"
#include "apfc/estimation/filtered_source.hpp"
#include "apfc/estimation/measured_source.hpp"
#include "apfc/estimation/model_multiplier_source.hpp"
#include "apfc/estimation/observer_source.hpp"
#include "apfc/estimation/taylor_source.hpp"

namespace apfc {

namespace {

// the model multiplier of the current or the held torque, filtered when time_constant > 0
std::unique_ptr<MultiplierSource> modelMultiplier(const RobotModel& model,
                                                  const HolonomicConstraint& constraint,
                                                  const ModelMultiplierParams& p) {
  std::unique_ptr<MultiplierSource> raw;
  if (p.torque == MultiplierTorque::Held)
    raw = std::make_unique<HeldTorqueMultiplier>(model, constraint);
  else
    raw = std::make_unique<CurrentTorqueMultiplier>(model, constraint);
  if (p.time_constant <= 0.0) return raw;
  return std::make_unique<FilteredSource>(constraint.dim(), model.nq(), p.time_constant,
                                          std::move(raw));
}

std::unique_ptr<MultiplierSource> source(const RobotModel& model,
                                         const HolonomicConstraint& constraint,
                                         const PaperControllerParams& p, MultiplierEstimator e) {
  const int r = constraint.dim();
  switch (e) {
    case MultiplierEstimator::Taylor:
      return std::make_unique<TaylorSource>(r, p.taylor, p.K_f, p.Gamma3);
    case MultiplierEstimator::ModelMultiplier:
      return modelMultiplier(model, constraint, p.model_multiplier);
    case MultiplierEstimator::MomentumObserver:
      return std::make_unique<ObserverSource>(model, constraint, p.momentum_observer);
    case MultiplierEstimator::Measured:
      return std::make_unique<MeasuredSource>(r);
    case MultiplierEstimator::Blend:
      break;
  }
  throw std::invalid_argument(std::string("blend.source: cannot be ") + toString(e));
}

}  // namespace

std::unique_ptr<MultiplierSource> makeMultiplierSource(const RobotModel& model,
                                                       const HolonomicConstraint& constraint,
                                                       const PaperControllerParams& p) {
  if (p.estimator != MultiplierEstimator::Blend) return source(model, constraint, p, p.estimator);
  // (1 - w) W_lambda psi_hat + w lambda_obs
  return std::make_unique<BlendSource>(constraint.dim(), model.nq(), p.blend.weight,
                                       source(model, constraint, p, MultiplierEstimator::Taylor),
                                       source(model, constraint, p, p.blend.source));
}

std::unique_ptr<ParameterAdaptation> makeParameterAdaptation(const RobotModel& model,
                                                             const HolonomicConstraint& constraint,
                                                             const PaperControllerParams& p) {
  if (p.adaptation == AdaptationLaw::Composite)
    return std::make_unique<CompositeAdaptation>(model, constraint, p.theta_hat0, p.Gamma1,
                                                 p.composite);
  if (p.adaptation == AdaptationLaw::Natural || p.adaptation == AdaptationLaw::NaturalComposite) {
    // the log-det law on the pseudo-inertias; gamma from Gamma1 unless given
    int links = 0, extra = 0;
    naturalLayout(model, links, extra);
    const Vector gamma = p.natural_gamma.size() > 0
                             ? p.natural_gamma
                             : naturalGammaFromGamma1(p.Gamma1, p.theta_hat0, links, extra);
    const bool comp = p.adaptation == AdaptationLaw::NaturalComposite;
    return std::make_unique<NaturalAdaptationLaw>(model, constraint, p.theta_hat0, gamma,
                                                  comp ? &p.composite : nullptr, p.natural);
  }
  return std::make_unique<GradientAdaptation>(p.theta_hat0, p.Gamma1);
}

std::vector<std::unique_ptr<ParameterProjector>> makeParameterProjectors(
    const RobotModel& model, const PaperControllerParams& p) {
  // the inertia floor acts on the law's rate, the box last (it must have the final word)
  std::vector<std::unique_ptr<ParameterProjector>> out;
  if (p.inertia_floor > 0.0)
    out.push_back(std::make_unique<InertiaFloor>(model, p.inertia_floor, p.Gamma1));
  if (p.theta_min.size() == model.numParameters())
    out.push_back(std::make_unique<BoxProjector>(p.theta_min, p.theta_max));
  return out;
}

}  // namespace apfc
