#include "apfc/core/default_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <string>

namespace apfc {

namespace {

// Interned texts: a deque never moves its elements, so the c_str() pointers stay valid.
const char* intern(std::string text) {
  static std::mutex mutex;
  static std::deque<std::string> texts;
  const std::lock_guard<std::mutex> lock(mutex);
  texts.push_back(std::move(text));
  return texts.back().c_str();
}

}  // namespace

const char* defaultText(double v) {
  char buf[40];
  if (v == std::floor(v) && std::abs(v) < 1e7) {
    std::snprintf(buf, sizeof buf, "%.0f", v);  // 20, 1000: as a person writes them
    return intern(buf);
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  // the exponent without '+' and leading zeros: 1e-9, 1e10
  std::string text = buf;
  const auto e = text.find('e');
  if (e != std::string::npos) {
    std::string mant = text.substr(0, e), exp = text.substr(e + 1);
    const bool neg = exp[0] == '-';
    if (exp[0] == '-' || exp[0] == '+') exp.erase(0, 1);
    exp.erase(0, std::min(exp.find_first_not_of('0'), exp.size() - 1));
    text = mant + "e" + (neg ? "-" : "") + exp;
  }
  return intern(text);
}

const char* defaultText(long v) { return intern(std::to_string(v)); }

}  // namespace apfc
