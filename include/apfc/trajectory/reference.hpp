// What the controller is asked to do at one instant: the desired joint motion and contact force.
#pragma once

#include "apfc/core/types.hpp"

namespace apfc {

struct Reference {
  Vector q;         // desired joint position q_d (n)
  Vector qd;        // desired joint velocity (n)
  Vector qdd;       // desired joint acceleration (n)
  Vector lambda_d;  // desired multipliers lambda_d (r); f_d = J^T(q) lambda_d (eq. 37)
  Vector F_sd;      // desired Cartesian sensor force (sensorDim); used when cartesian_force
  bool cartesian_force = false;  // true: f_d = J_s^T(q) F_sd (eq. 37, Remark 1)

  Reference() = default;
  Reference(int n, int r, int sensor_dim)
      : q(Vector::Zero(n)),
        qd(Vector::Zero(n)),
        qdd(Vector::Zero(n)),
        lambda_d(Vector::Zero(r)),
        F_sd(Vector::Zero(sensor_dim)) {}
};

}  // namespace apfc
