// Gain-matrix checks shared by the controllers' validate() (private to src/control): each throws
// std::invalid_argument naming the parameter.
#pragma once

#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

#include "apfc/core/types.hpp"

namespace apfc::detail {

// A finite, symmetric rows x cols matrix.
inline void requireSymmetric(const Matrix& A, int rows, int cols, const std::string& name) {
  if (A.rows() != rows || A.cols() != cols)
    throw std::invalid_argument(name + ": expected a " + std::to_string(rows) + "x" +
                                std::to_string(cols) + " matrix, got " + std::to_string(A.rows()) +
                                "x" + std::to_string(A.cols()));
  if (!A.allFinite()) throw std::invalid_argument(name + ": non-finite entry");
  if ((A - A.transpose()).norm() > 1e-12 * (1.0 + A.norm()))
    throw std::invalid_argument(name + ": expected a symmetric matrix");
}

// The smallest eigenvalue of a symmetric matrix.
inline double minEigenvalue(const Matrix& A) {
  Eigen::SelfAdjointEigenSolver<Matrix> es(A, Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

// A symmetric positive definite n x n matrix.
inline void requireSpd(const Matrix& A, int n, const std::string& name) {
  requireSymmetric(A, n, n, name);
  if (!(minEigenvalue(A) > 0.0))
    throw std::invalid_argument(name + ": expected a positive definite matrix");
}

}  // namespace apfc::detail
