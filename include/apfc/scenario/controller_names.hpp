// The controller names, declared once: what `controller.type` in a scenario file and
// `apfc compare --controllers` both accept. A name selects a law and, for the paper's law, the
// multiplier source and the adaptation law; explicit controller.estimator / controller.adaptation
// keys override the latter two.
#pragma once

#include <string>
#include <vector>

namespace apfc {

struct ControllerName {
  const char* name;        // e.g. "paper_model_multiplier"
  const char* law;         // paper | reduced_state | adaptive_sensor | impedance
  const char* estimator;   // controller.estimator it sets
  const char* adaptation;  // controller.adaptation it sets
  const char* doc;         // one line: what the law is
};

// Every name, in table order.
const std::vector<ControllerName>& controllerNameTable();
// The entry of a name, or nullptr.
const ControllerName* findControllerName(const std::string& name);

}  // namespace apfc
