#include "apfc/sim/log.hpp"

#include <stdexcept>

namespace apfc {

int TrajectoryLog::column(const std::string& name) const {
  for (int i = 0; i < numColumns(); ++i)
    if (cols_[i] == name) return i;
  return -1;
}

std::vector<double> TrajectoryLog::series(const std::string& name) const {
  const int c = column(name);
  if (c < 0) throw std::out_of_range("no column " + name + " in the log");
  std::vector<double> out(static_cast<size_t>(numRows()));
  for (long i = 0; i < numRows(); ++i) out[static_cast<size_t>(i)] = at(i, c);
  return out;
}

std::vector<std::string> indexedNames(const std::string& base, int n) {
  std::vector<std::string> out;
  for (int i = 1; i <= n; ++i) out.push_back(base + "_" + std::to_string(i));
  return out;
}

}  // namespace apfc
