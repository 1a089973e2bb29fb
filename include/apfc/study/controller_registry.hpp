// The controllers a comparison or a study can name, declared once: each name is a set of scenario
// overrides (KEY=VALUE, as `apfc run --set` takes them) applied on top of any scenario file.
#pragma once

#include <string>
#include <vector>

namespace apfc::study {

struct ControllerEntry {
  const char* name;                    // comparison name, e.g. "paper_model_multiplier"
  const char* doc;                     // one line: what the law is
  std::vector<std::string> overrides;  // scenario overrides selecting it
};

// The registry, in table order (the default set of `apfc compare`).
const std::vector<ControllerEntry>& controllerRegistry();
// The entry of a name, or nullptr.
const ControllerEntry* findController(const std::string& name);
// "a, b, c": every registered name, for messages.
std::string controllerNames();
// The entries of a comma-separated list ("" or "all": the whole registry). Throws
// std::invalid_argument "unknown controller 'x' (known: ...)" on a name not in the registry or a
// repeated name.
std::vector<const ControllerEntry*> parseControllerList(const std::string& list);

}  // namespace apfc::study
