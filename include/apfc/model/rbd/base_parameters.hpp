// Base (identifiable) inertial parameters of a serial Chain by a rank-revealing QR of stacked
// regressor samples (Gautier and Khalil 1990; Gautier 1991, "Numerical calculation of the base
// inertial parameters of robots"; Khalil and Dombre 2002, sec. 12.4).
//
// Many columns of the full regressor Y (n x p, p = 10 n or 12 n with friction) are zero or linear
// combinations of others for every state. Stacking Y at N random states into W (N n x p, columns
// scaled to unit norm so that thresholds are relative):
//  1. the rank r comes from a QR with column pivoting, W P = Q R (Eigen::ColPivHouseholderQR),
//     |R_kk| > tolerance |R_00|;
//  2. the r independent columns b are chosen in natural order, a column being dependent when it
//     lies in the span of the columns before it (Gautier 1991), so later links' parameters regroup
//     into earlier ones as in Khalil's rules (e.g. Izz1R = Izz1 + Iyy2 + ...); should that sweep
//     not find r columns, the pivoted order's first r are taken;
//  3. the dependent rest d satisfies W_d = W_b beta (least squares, exact to round-off), hence
//       Y theta = Y_b theta_b + Y_d theta_d = Y_b (theta_b + beta theta_d)   for every state,
//       theta_base = theta_b + beta theta_d   (r).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "apfc/model/rbd/chain.hpp"

namespace apfc::rbd {

// How the regressor is sampled. Positions are uniform within the joint limits (within +-pi rad or
// +-1 m where a limit is infinite); velocities and accelerations uniform in +-velocity_scale and
// +-acceleration_scale. The same seed gives the same map.
struct BaseParameterOptions {
  bool friction = false;            // include the 2 n friction columns of frictionRegressor()
  int samples = 0;                  // number of random states N; 0 picks 4 p / n + 10
  std::uint64_t seed = 20240517;    // seed of the state generator (std::mt19937_64)
  double velocity_scale = 2.0;      // rad/s or m/s
  double acceleration_scale = 5.0;  // rad/s^2 or m/s^2
  double tolerance = 1e-9;          // relative pivot threshold of the rank decision, in (0, 1)
};

// The base-parameter map. All index lists are ascending.
struct BaseParameters {
  int num_full = 0;                // p
  std::vector<int> independent;    // b: indices of the r base columns in the full vector
  std::vector<int> dependent;      // d: the other p - r indices
  Matrix beta;                     // r x (p - r): theta_base = theta_full[b] + beta theta_full[d]
  std::vector<std::string> names;  // per base parameter: the full name, "R" appended if regrouped

  // Number of base parameters r.
  int rank() const { return static_cast<int>(independent.size()); }
};

// Computes the base parameters of model under gravity (3, base frame). Allocates; call once.
// Throws std::invalid_argument on bad options.
BaseParameters computeBaseParameters(const Chain& model, const Eigen::Vector3d& gravity,
                                     const BaseParameterOptions& options = {});

// theta_base (r) = theta_full[b] + beta theta_full[d] from theta_full (p). No allocation.
void fullToBase(const BaseParameters& map, const VectorCRef& theta_full, VectorRef theta_base);

// A full vector (p) whose dependent entries are zero and independent entries theta_base (r). Since
// Y theta = Y_b theta_base, it reproduces every dynamic quantity of theta_base. No allocation.
void baseToFull(const BaseParameters& map, const VectorCRef& theta_base, VectorRef theta_full);

// Base regressor Y_b (n x r): the independent columns of the full regressor Y (n x p).
void baseRegressor(const BaseParameters& map, const MatrixCRef& Y_full, MatrixRef Y_base);

}  // namespace apfc::rbd
