// Bounded joint disturbances T_d of eq. 15-16 (|T_d| <= eta), pluggable into the plant.
#pragma once

#include "apfc/core/types.hpp"

namespace apfc {

struct DisturbanceParams {
  enum class Kind { None, Constant, Sinusoidal, Friction } kind = Kind::None;
  Vector amplitude;                // Constant: T_d; Sinusoidal: amplitude per joint [N m]
  double omega = 1.0;              // Sinusoidal: angular frequency [rad/s]
  Vector viscous;                  // Friction: viscous coefficient per joint [N m s/rad]
  Vector coulomb;                  // Friction: Coulomb level per joint [N m]
  double coulomb_velocity = 1e-3;  // Friction: tanh smoothing velocity [rad/s], > 0
};

class Disturbance {
 public:
  explicit Disturbance(DisturbanceParams params);
  // T_d(t, q, qd) (n); real-time safe.
  void torque(double t, const VectorCRef& q, const VectorCRef& qd, VectorRef Td) const noexcept;
  bool active() const { return p_.kind != DisturbanceParams::Kind::None; }
  // A bound on |T_d| for the scenario's velocity range (Friction: at |qd| = qd_max).
  double bound(double qd_max) const;

 private:
  DisturbanceParams p_;
};

}  // namespace apfc
