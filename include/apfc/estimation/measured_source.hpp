// A force sensor's reading of the multipliers as the source: lambda_hat = lambda_meas, the last
// reading passed in by setForceMeasurement() (not sensorless: the adaptive controller with a force
// sensor, controller.type adaptive_sensor, docs/baselines.md). No state.
#pragma once

#include "apfc/estimation/multiplier_source.hpp"

namespace apfc {

class MeasuredSource final : public MultiplierSource {
 public:
  explicit MeasuredSource(int r) : meas_(Vector::Zero(r)) {}

  int stateSize() const override { return 0; }
  // The reading is kept across initialState(): the loop passes the first one before the start.
  void initialState(double, const JointStart&, VectorRef) override {}
  Status estimate(double, const VectorCRef&, const VectorCRef&, const VectorCRef&,
                  const VectorCRef&, VectorRef a, MatrixRef) noexcept override {
    a = meas_;
    return Status::Ok;
  }
  Status derivative(const LawPoint&, const VectorCRef&, VectorRef) noexcept override {
    return Status::Ok;
  }
  const Vector& value() const override { return meas_; }
  bool usesForceMeasurement() const override { return true; }
  // False (reading dropped) when lambda_meas does not have r entries.
  bool setForceMeasurement(const VectorCRef& lambda_meas) noexcept override {
    if (lambda_meas.size() != meas_.size()) return false;
    meas_ = lambda_meas;
    return true;
  }
  std::vector<std::string> signalNames() const override {
    return multiplierSignalNames("lambda_obs_", static_cast<int>(meas_.size()));
  }
  void signals(VectorRef out) const noexcept override { out = meas_; }

 private:
  Vector meas_;  // the last reading (r)
};

}  // namespace apfc
