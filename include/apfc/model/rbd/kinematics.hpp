// Forward kinematics of a serial Chain: joint placements, body and tip poses, the tip Jacobian and
// the tip's velocity-product acceleration Jdot qd (Featherstone 2008, ch. 2-4).
//
// All results are in the base frame ("world"). The tip Jacobian stacks the LINEAR velocity of the
// tip point on top of the angular velocity:
//   [pdot_tip; omega_tip] = J(q) qd,   J (6 x n).
// Spatial 6-vectors inside the algorithms are (angular, linear); only the tip quantities here are
// (linear, angular), as a task-space controller wants them.
#pragma once

#include "apfc/model/rbd/chain.hpp"

namespace apfc::rbd {

// Joint transforms at q: data.X[i] = pose of body i in body i-1 (base for i = 0), see chain.hpp.
// q (n). O(n): one sin/cos pair per revolute joint, none when the cache's X is already that of q
// (bitwise; data.kin, chain_kinematics.hpp); a new q marks the cache's poses, Sx and J stale.
void updateJointPlacements(const Chain& model, ChainData& data, const VectorCRef& q);

// Motion subspaces in later bodies: data.Sx[i n + j] = X_{i<-j} S_j (j <= i), the axis of joint j
// expressed in body i. Uses data.X from updateJointPlacements(). O(n^2) motion transforms, none
// when the cache's Sx is already that of X.
void updateSubspacesInBodies(const Chain& model, ChainData& data);

// Poses of every body (data.oX) and of the tip (data.oXtip) in the base frame at q (n), kept in
// the cache for that q. Returns data.oXtip.
const Pose& forwardKinematics(const Chain& model, ChainData& data, const VectorCRef& q);

// Tip Jacobian J (6 x n) in the base frame at q (n): rows 0-2 the linear velocity of the tip point,
// rows 3-5 the angular velocity. Column j: revolute [z_j x (p_tip - p_j); z_j], prismatic [z_j; 0],
// z_j the joint axis in the base frame (Siciliano et al. 2009, eq. 3.30). Runs forwardKinematics().
void tipJacobian(const Chain& model, ChainData& data, const VectorCRef& q, MatrixRef J);

// Velocity product Jdot(q, qd) qd (6) in the base frame: rows 0-2 the classical acceleration of the
// tip point, rows 3-5 the angular acceleration, both at qdd = 0 (so J qdd + Jdot qd is the tip
// acceleration). Recursion of body bias accelerations a_i = X_i a_{i-1} + v_i x S_i qd_i, shifted
// to the tip point, plus the term omega x v that turns a spatial acceleration into a classical
// one (Featherstone 2008, ch. 2). q, qd (n). Fills data.v, data.a and runs forwardKinematics().
void tipJdotQd(const Chain& model, ChainData& data, const VectorCRef& q, const VectorCRef& qd,
               VectorRef out);

// The tip Jacobian of tipJacobian() at q, computed once per q in the cache (data.kin->J6, 6 x n):
// the reference stays that of q until the next call at another q on a ChainData of that cache.
const Matrix& cachedTipJacobian(const Chain& model, ChainData& data, const VectorCRef& q);

// tipJacobian() and tipJdotQd() at the poses forwardKinematics() left in data (data.X, data.oX,
// data.oXtip): the same operations without recomputing the joints' sines and cosines, for callers
// that keep the poses of the last q (the task constraints' workspace).
void tipJacobianAtPoses(const Chain& model, const ChainData& data, MatrixRef J);
void tipJdotQdAtPoses(const Chain& model, ChainData& data, const VectorCRef& qd, VectorRef out);

}  // namespace apfc::rbd
