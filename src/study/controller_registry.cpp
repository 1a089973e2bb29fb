#include "apfc/study/controller_registry.hpp"

#include <sstream>
#include <stdexcept>

#include "apfc/scenario/controller_names.hpp"

namespace apfc::study {

const std::vector<ControllerEntry>& controllerRegistry() {
  // the scenario loader's names (apfc/scenario/controller_names.hpp): a comparison sets the name
  // and, for the paper's law, its estimator and adaptation law explicitly, so that a scenario's own
  // controller.estimator / controller.adaptation keys do not change what the name means
  static const std::vector<ControllerEntry> table = [] {
    std::vector<ControllerEntry> t;
    for (const auto& c : apfc::controllerNameTable()) {
      ControllerEntry e{c.name, c.doc, {std::string("controller.type=") + c.name}};
      if (std::string(c.law) == "paper") {
        e.overrides.push_back(std::string("controller.estimator=") + c.estimator);
        e.overrides.push_back(std::string("controller.adaptation=") + c.adaptation);
      }
      t.push_back(std::move(e));
    }
    return t;
  }();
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
