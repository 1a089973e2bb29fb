#include "apfc/scenario/controller_names.hpp"

namespace apfc {

const std::vector<ControllerName>& controllerNameTable() {
  static const std::vector<ControllerName> table = {
      {"paper", "paper", "taylor", "gradient",
       "the paper's law: Taylor multiplier estimate (eq. 33), gradient adaptation (eq. 31)"},
      {"paper_model_multiplier", "paper", "model_multiplier", "composite",
       "paper law, multiplier from the model (docs/sensorless.md), composite adaptation"},
      {"paper_momentum_observer", "paper", "momentum_observer", "composite",
       "paper law, multiplier from a generalised-momentum observer, composite adaptation"},
      {"reduced_state", "reduced_state", "taylor", "gradient",
       "reduced-state position/force control"},
      {"adaptive_sensor", "adaptive_sensor", "measured", "gradient",
       "adaptive position/force control with a force sensor"},
      {"impedance", "impedance", "taylor", "gradient", "impedance control with a force sensor"},
  };
  return table;
}

const ControllerName* findControllerName(const std::string& name) {
  for (const auto& e : controllerNameTable())
    if (name == e.name) return &e;
  return nullptr;
}

}  // namespace apfc
