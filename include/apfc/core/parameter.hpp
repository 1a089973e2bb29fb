// Parameters declared once: each component lists its parameters in a table of ParamSpec (name,
// type, unit, default, valid range, one doc line). The component's validate() checks its fields
// against the table's ranges, the scenario loader reads the keys through it, and `apfc keys`
// prints it as docs/scenario-reference.md (ros2_controllers' generate_parameter_library idea).
#pragma once

#include <string>
#include <vector>

namespace apfc {

struct ParamSpec {
  std::string path;      // key, e.g. "K_v" in its component, "controller.K_v" in a scenario file
  const char* type;      // number | integer | bool | string | vector | matrix | list
  const char* fallback;  // default as written in YAML; "" when required, "(...)": from context
  const char* unit;      // SI unit, "" when dimensionless or not a number
  const char* range;     // "> 0", ">= 0", "[0, 1]", "(0, 1]", "1..16", or "" (any finite value)
  const char* doc;       // one line: meaning, and when the key applies
};

// A range parsed from ParamSpec::range.
struct ParamRange {
  bool has_lo = false, lo_open = false, has_hi = false, hi_open = false;
  double lo = 0.0, hi = 0.0;
};
ParamRange parseRange(const char* text);

// "" when v lies in spec's range (and is finite), else "expected a number > 0, got -1".
std::string checkRange(const ParamSpec& spec, double v);

// The spec of path in table, or nullptr.
const ParamSpec* findSpec(const std::vector<ParamSpec>& table, const std::string& path);

// The table with every path prefixed ("controller." + path).
std::vector<ParamSpec> prefixed(const std::vector<ParamSpec>& table, const std::string& prefix);

}  // namespace apfc
