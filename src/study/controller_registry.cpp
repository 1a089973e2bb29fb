#include "apfc/study/controller_registry.hpp"

#include <sstream>
#include <stdexcept>

namespace apfc::study {

const std::vector<ControllerEntry>& controllerRegistry() {
  static const std::vector<ControllerEntry> table = {
      {"paper",
       "the paper's law: Taylor multiplier estimate (eq. 33), gradient adaptation (eq. 31)",
       {"controller.type=paper", "controller.estimator=taylor", "controller.adaptation=gradient"}},
      {"paper_model_multiplier",
       "paper law, multiplier from the model (docs/sensorless.md), composite adaptation",
       {"controller.type=paper", "controller.estimator=model_multiplier",
        "controller.adaptation=composite"}},
      {"paper_momentum_observer",
       "paper law, multiplier from a generalised-momentum observer, composite adaptation",
       {"controller.type=paper", "controller.estimator=momentum_observer",
        "controller.adaptation=composite"}},
      {"reduced_state", "reduced-state position/force control", {"controller.type=reduced_state"}},
      {"adaptive_sensor",
       "adaptive position/force control with a force sensor",
       {"controller.type=adaptive_sensor"}},
      {"impedance", "impedance control with a force sensor", {"controller.type=impedance"}},
  };
  return table;
}

const ControllerEntry* findController(const std::string& name) {
  for (const auto& e : controllerRegistry())
    if (name == e.name) return &e;
  return nullptr;
}

std::string controllerNames() {
  std::string s;
  for (const auto& e : controllerRegistry()) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

std::vector<const ControllerEntry*> parseControllerList(const std::string& list) {
  std::vector<const ControllerEntry*> out;
  if (list.empty() || list == "all") {
    for (const auto& e : controllerRegistry()) out.push_back(&e);
    return out;
  }
  std::stringstream ss(list);
  std::string name;
  while (std::getline(ss, name, ',')) {
    const ControllerEntry* e = findController(name);
    if (e == nullptr)
      throw std::invalid_argument("unknown controller '" + name + "' (known: " + controllerNames() +
                                  ")");
    for (const auto* seen : out)
      if (seen == e) throw std::invalid_argument("controller '" + name + "' given twice");
    out.push_back(e);
  }
  if (out.empty())
    throw std::invalid_argument("no controller given (known: " + controllerNames() + ")");
  return out;
}

}  // namespace apfc::study
