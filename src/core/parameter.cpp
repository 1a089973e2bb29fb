#include "apfc/core/parameter.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace apfc {

namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

ParamRange parseRange(const char* text) {
  ParamRange r;
  const std::string s(text);
  if (s.empty()) return r;
  char* end = nullptr;
  if (s.rfind(">=", 0) == 0 || s.rfind("> ", 0) == 0) {
    r.has_lo = true;
    r.lo_open = s[1] != '=';
    r.lo = std::strtod(s.c_str() + (r.lo_open ? 1 : 2), &end);
  } else if (s.rfind("<=", 0) == 0 || s.rfind("< ", 0) == 0) {
    r.has_hi = true;
    r.hi_open = s[1] != '=';
    r.hi = std::strtod(s.c_str() + (r.hi_open ? 1 : 2), &end);
  } else if (s[0] == '[' || s[0] == '(') {
    // [lo, hi], (lo, hi], ...
    r.has_lo = r.has_hi = true;
    r.lo_open = s[0] == '(';
    r.hi_open = s.back() == ')';
    r.lo = std::strtod(s.c_str() + 1, &end);
    r.hi = std::strtod(s.c_str() + s.find(',') + 1, &end);
  } else if (s.find("..") != std::string::npos) {
    // integer range lo..hi
    r.has_lo = r.has_hi = true;
    r.lo = std::strtod(s.c_str(), &end);
    r.hi = std::strtod(s.c_str() + s.find("..") + 2, &end);
  } else {
    throw std::logic_error("parameter range '" + s + "' not understood");
  }
  return r;
}

std::string checkRange(const ParamSpec& spec, double v) {
  const bool integer = std::strcmp(spec.type, "integer") == 0;
  const char* what = integer ? "an integer" : "a number";
  if (!std::isfinite(v)) return std::string("expected a finite number, got ") + fmt(v);
  const ParamRange r = parseRange(spec.range);
  const bool ok = (!r.has_lo || (r.lo_open ? v > r.lo : v >= r.lo)) &&
                  (!r.has_hi || (r.hi_open ? v < r.hi : v <= r.hi));
  if (ok) return "";
  std::string range = spec.range;
  if (range.find("..") != std::string::npos || range[0] == '[' || range[0] == '(')
    range = "in " + range;
  return std::string("expected ") + what + " " + range + ", got " + fmt(v);
}

const ParamSpec* findSpec(const std::vector<ParamSpec>& table, const std::string& path) {
  for (const auto& k : table)
    if (k.path == path) return &k;
  return nullptr;
}

std::vector<ParamSpec> prefixed(const std::vector<ParamSpec>& table, const std::string& prefix) {
  std::vector<ParamSpec> out = table;
  for (auto& k : out) k.path = prefix + k.path;
  return out;
}

}  // namespace apfc
