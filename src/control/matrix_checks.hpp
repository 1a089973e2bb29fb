// Gain-matrix checks of the controllers' validate() (private to src/control): throwing wrappers
// around the one set of checks in apfc/core/matrix_checks.hpp, naming the parameter.
#pragma once

#include <Eigen/Eigenvalues>  // (the controllers including this rely on Eigen/LU through it)
#include <stdexcept>
#include <string>

#include "apfc/core/matrix_checks.hpp"

namespace apfc::detail {

inline void require(const std::string& what, const std::string& name) {
  if (!what.empty()) throw std::invalid_argument(name + ": " + what);
}

// A finite, symmetric rows x cols matrix.
inline void requireSymmetric(const Matrix& A, int rows, int cols, const std::string& name) {
  require(checkSize(A, rows, cols), name);
  require(checkSymmetric(A), name);
}

using apfc::minEigenvalue;

// A symmetric positive definite n x n matrix.
inline void requireSpd(const Matrix& A, int n, const std::string& name) {
  require(checkSize(A, n, n), name);
  require(checkSpd(A), name);
}

}  // namespace apfc::detail
