#include "apfc/core/matrix_checks.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <sstream>

namespace apfc {

std::string checkSize(const Matrix& A, int rows, int cols) {
  if (A.rows() != rows || A.cols() != cols)
    return "expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix, got " +
           std::to_string(A.rows()) + "x" + std::to_string(A.cols());
  if (!A.allFinite()) return "non-finite entry";
  return "";
}

std::string checkSymmetric(const Matrix& A) {
  if (A.rows() != A.cols()) return "expected a square matrix";
  if (!A.allFinite()) return "non-finite entry";
  if ((A - A.transpose()).norm() > 1e-12 * (1.0 + A.norm())) return "expected a symmetric matrix";
  return "";
}

double minEigenvalue(const Matrix& A) {
  Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (A + A.transpose()), Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

double maxEigenvalue(const Matrix& A) {
  Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (A + A.transpose()), Eigen::EigenvaluesOnly);
  return es.eigenvalues().maxCoeff();
}

std::string checkSpd(const Matrix& A) {
  std::string s = checkSymmetric(A);
  if (s.empty() && !(minEigenvalue(A) > 0.0)) s = "expected a positive definite matrix";
  return s;
}

std::string checkPsd(const Matrix& A) {
  std::string s = checkSymmetric(A);
  if (s.empty() && !(minEigenvalue(A) >= 0.0)) s = "expected a positive semidefinite matrix";
  return s;
}

std::string checkDiagonal(const Matrix& A) {
  return A.isDiagonal(0.0) ? "" : "expected a diagonal matrix";
}

std::string checkWellConditioned(const Matrix& A, double max_condition) {
  if (A.rows() != A.cols()) return "expected a square matrix";
  if (!A.allFinite()) return "non-finite entry";
  if (A.size() == 0) return "";
  // the condition number, not the determinant: 0.01 I on 7 joints has det 1e-14 and cond 1
  Eigen::JacobiSVD<Matrix> svd(A);
  const auto& s = svd.singularValues();
  const double smin = s[s.size() - 1], smax = s[0];
  if (!(smin > 0.0) || !(smax / smin <= max_condition)) {
    std::ostringstream os;
    os << "expected a nonsingular matrix (condition number " << (smin > 0.0 ? smax / smin : 0.0)
       << " > " << max_condition << ")";
    if (!(smin > 0.0)) return "expected a nonsingular matrix (singular)";
    return os.str();
  }
  return "";
}

}  // namespace apfc
