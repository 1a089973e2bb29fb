#include "apfc/control/prediction_normalisation.hpp"

namespace apfc {

PredictionNormalisation::PredictionNormalisation(int n, int l, double gain, bool normalise_record)
    : gamma_(gain), record_(normalise_record), work_(Matrix::Zero(l, n)) {}

double PredictionNormalisation::update(const CompositeMetric& metric,
                                       const MatrixCRef& Yf) noexcept {
  // tr(Y_f P Y_f^T) = |L^-1 Y_f^T|_F^2 with P^-1 = L L^T (composite_metric.hpp)
  m2_ = 1.0 + gamma_ * metric.weightedSquare(Yf, work_);
  return m2_;
}

}  // namespace apfc
