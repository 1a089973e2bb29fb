// Which multiplier estimate lambda_hat the paper's control law (eq. 30) uses, and the names of the
// choices as the scenario files spell them. See docs/sensorless.md for the design of each.
//
//   taylor             W_lambda psi_hat, psi_hat adapted by eq. 33 (the paper; the default)
//   model_multiplier   (J M_hat^-1 J^T)^-1 (J M_hat^-1 (tau - C_hat qd - G_hat) + Jdot qd)
//   momentum_observer  -(J J^T)^-1 J r_obs, r_obs the generalized-momentum residual
//   blend              (1 - w) taylor + w observable (observable: model_multiplier or observer)
//   measured           a force sensor's reading of lambda (Controller::setForceMeasurement); the
//                      adaptive controller with a force sensor (controller.type adaptive_sensor,
//                      docs/baselines.md)
#pragma once

#include <string>

namespace apfc {

enum class MultiplierEstimator { Taylor, ModelMultiplier, MomentumObserver, Blend, Measured };

// The torque the model multiplier is computed from (see ModelMultiplierEstimator):
//   current  the torque of the current law evaluation; the algebraic loop through -K_f J^T
//            lambda_hat is solved in closed form (continuous and sampled modes)
//   held     the torque computed at the previous sample and held since (sampled mode only; in
//            continuous mode, or before the first sample, it falls back to current)
enum class MultiplierTorque { Current, Held };

// "taylor", "model_multiplier", "momentum_observer", "blend", "measured".
const char* toString(MultiplierEstimator e) noexcept;
// "current", "held".
const char* toString(MultiplierTorque m) noexcept;
// Inverse of toString; throws std::invalid_argument listing the valid names.
MultiplierEstimator parseMultiplierEstimator(const std::string& name);
MultiplierTorque parseMultiplierTorque(const std::string& name);

}  // namespace apfc
