// An unknown payload for the MuJoCo plant: adds a rigid body welded to the tool to the tool geom's
// body of a loaded mjModel (model/payload.hpp has the same payload for the analytic model).
//
// The payload (mass m_p, centre of mass c_p and inertia I_p about it, in the tool geom's frame) is
// moved into the body frame (geom_pos, geom_quat) and combined with the body's own inertia
// (body_mass m_b, body_ipos c_b, principal moments body_inertia in the frame body_iquat):
//   m = m_b + m_p,   c = (m_b c_b + m_p c_p) / m,
//   I_c = sum_i [R_i I_i R_i^T + m_i (|c_i - c|^2 1 - (c_i - c)(c_i - c)^T)]     (parallel axes)
// then I_c = Q diag(I) Q^T gives the new body_inertia and body_iquat (Q a rotation), and
// mj_setConst recomputes the derived constants (subtree masses, invweight0, ...).
#pragma once

#include <string>

#include "apfc/model/payload.hpp"

struct mjModel_;
struct mjData_;

namespace apfc {

class MujocoPlant;

// Adds payload to the body of geom `tool_geom` of m (d: data of m, for mj_setConst). Throws
// std::invalid_argument naming an unknown geom or an invalid payload.
void addPayload(mjModel_* m, mjData_* d, const std::string& tool_geom, const Payload& payload);

// The same on a plant's model (its options().tool_geom), before its first reset(). Changes the
// plant's physics only; the controller is not told.
void addPayload(MujocoPlant& plant, const Payload& payload);

}  // namespace apfc
