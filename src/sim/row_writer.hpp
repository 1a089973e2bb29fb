// The log rows of the closed-loop runs (simulation.hpp): their columns and the writer that fills
// one row per output instant from the state, the reference and the controller (internal to
// src/sim).
#pragma once

#include <string>
#include <vector>

#include "apfc/control/controller.hpp"
#include "apfc/sim/log.hpp"
#include "apfc/trajectory/reference.hpp"

namespace apfc::sim_detail {

inline std::vector<std::string> logColumns(int n, int r, int l, const Controller& c) {
  std::vector<std::string> cols{"t"};
  auto add = [&](const std::string& base, int k) {
    for (auto& s : indexedNames(base, k)) cols.push_back(s);
  };
  add("q", n);
  add("dq", n);
  add("qd", n);
  add("dqd", n);
  add("lambda", r);
  add("lambda_hat", r);
  add("lambda_d", r);
  add("theta_hat", l);
  add("tau", n);
  add("Gamma", n);
  cols.push_back("phi");
  for (auto& s : c.signalNames()) cols.push_back(s);
  return cols;
}

// Builds and appends log rows; owns the row buffer.
class RowWriter {
 public:
  RowWriter(TrajectoryLog& log, const Controller& c)
      : log_(log),
        c_(c),
        row_(static_cast<size_t>(log.numColumns())),
        theta_(Vector::Zero(c.numParameters())),
        sig_(Vector::Zero(static_cast<int>(c.signalNames().size()))) {}

  void write(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
             const VectorCRef& lambda, const VectorCRef& z, const VectorCRef& tau, double phi) {
    size_t k = 0;
    auto put = [&](const auto& v) {
      for (int i = 0; i < v.size(); ++i) row_[k++] = v[i];
    };
    row_[k++] = t;
    put(q);
    put(qd);
    put(ref.q);
    put(ref.qd);
    put(lambda);
    put(c_.lambdaHat());
    put(c_.lambdaDesired());
    c_.thetaHat(z, theta_);
    put(theta_);
    put(tau);
    put(c_.actuatorTorque());
    row_[k++] = phi;
    c_.signals(sig_);
    put(sig_);
    log_.append(row_.data());
  }

 private:
  TrajectoryLog& log_;
  const Controller& c_;
  std::vector<double> row_;
  Vector theta_, sig_;
};

}  // namespace apfc::sim_detail
