// Shared helpers of the test suite: seeded random states, finite differences, scenario paths.
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>

namespace apfc::test {

// Deterministic random vectors in [-a, a].
class Rng {
 public:
  explicit Rng(unsigned seed) : gen_(seed) {}
  Eigen::VectorXd vec(int n, double a = 1.0) {
    std::uniform_real_distribution<double> u(-a, a);
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = u(gen_);
    return v;
  }
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(gen_);
  }

 private:
  std::mt19937 gen_;
};

inline std::string sourcePath(const std::string& rel) {
  return std::string(APFC_SOURCE_DIR) + "/" + rel;
}

}  // namespace apfc::test
