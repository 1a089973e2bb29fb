#include "apfc/sim/disturbance.hpp"

#include <cmath>

namespace apfc {

Disturbance::Disturbance(DisturbanceParams params) : p_(std::move(params)) {}

void Disturbance::torque(double t, const VectorCRef&, const VectorCRef& qd,
                         VectorRef Td) const noexcept {
  using K = DisturbanceParams::Kind;
  switch (p_.kind) {
    case K::None:
      Td.setZero();
      break;
    case K::Constant:
      Td = p_.amplitude;
      break;
    case K::Sinusoidal:
      Td = p_.amplitude * std::sin(p_.omega * t);
      break;
    case K::Friction:
      for (int i = 0; i < Td.size(); ++i)
        Td[i] = p_.viscous[i] * qd[i] + p_.coulomb[i] * std::tanh(qd[i] / p_.coulomb_velocity);
      break;
  }
}

double Disturbance::bound(double qd_max) const {
  using K = DisturbanceParams::Kind;
  switch (p_.kind) {
    case K::None:
      return 0.0;
    case K::Constant:
    case K::Sinusoidal:
      return p_.amplitude.norm();
    case K::Friction:
      return (p_.viscous * qd_max + p_.coulomb).norm();
  }
  return 0.0;
}

}  // namespace apfc
