// Every scenario-file key, declared once per component (apfc/core/parameter.hpp): path, type,
// default, unit, range and meaning. The loader reads values through this table (unknown keys are
// errors, defaults and ranges come from it), and `apfc keys` prints it as the scenario reference
// (docs/scenario-reference.md; a test keeps the two equal). The controller's keys are
// paperControllerParamSpecs() (apfc/control/paper_params.hpp) under "controller.".
#pragma once

#include <string>
#include <vector>

#include "apfc/core/parameter.hpp"

namespace apfc {

using KeySpec = ParamSpec;

// The whole table, in reference order.
const std::vector<KeySpec>& scenarioKeys();
// The spec of one path, or nullptr.
const KeySpec* findKey(const std::string& path);
// The scenario reference as Markdown.
std::string scenarioReferenceMarkdown();

}  // namespace apfc
