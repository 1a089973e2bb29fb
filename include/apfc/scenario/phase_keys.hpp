// The scenario keys of the contact task (issue 12, docs/contact-tasks.md): phases (with the keys
// of its entries, phases[].*), task.* and payload.*, in reference order; part of scenarioKeys()
// (keys.hpp).
#pragma once

#include <vector>

#include "apfc/core/parameter.hpp"

namespace apfc {

const std::vector<ParamSpec>& phaseTaskKeys();

}  // namespace apfc
