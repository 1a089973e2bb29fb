// Checks of user-given matrices, in one place for every component's validate() and the scenario
// loader. Each returns "" when A passes, else what was expected ("expected a symmetric matrix").
#pragma once

#include <string>

#include "apfc/core/types.hpp"

namespace apfc {

// rows x cols, every entry finite.
std::string checkSize(const Matrix& A, int rows, int cols);
// Square, finite and symmetric (to 1e-12 relative).
std::string checkSymmetric(const Matrix& A);
// Symmetric positive definite.
std::string checkSpd(const Matrix& A);
// Symmetric positive semidefinite.
std::string checkPsd(const Matrix& A);
// Diagonal.
std::string checkDiagonal(const Matrix& A);
// Invertible with a 2-norm condition number sigma_max / sigma_min <= max_condition.
std::string checkWellConditioned(const Matrix& A, double max_condition = 1e12);

// The smallest and largest eigenvalue of a symmetric matrix.
double minEigenvalue(const Matrix& A);
double maxEigenvalue(const Matrix& A);

}  // namespace apfc
