// Every scenario-file key, declared once: its path, type, default, unit and meaning.
// The loader reads values through this table (unknown keys are errors), and `apfc keys`
// prints it as the scenario reference (docs/scenario-reference.md is generated from it).
#pragma once

#include <string>
#include <vector>

namespace apfc {

struct KeySpec {
  const char* path;      // dotted key, e.g. "controller.K_v"
  const char* type;      // number | integer | bool | string | vector | matrix | list
  const char* fallback;  // default as written in YAML; "" when required or context-dependent
  const char* doc;       // meaning, unit and valid range
};

// The whole table, in reference order.
const std::vector<KeySpec>& scenarioKeys();
// The spec of one path, or nullptr.
const KeySpec* findKey(const std::string& path);
// The scenario reference as Markdown.
std::string scenarioReferenceMarkdown();

}  // namespace apfc
