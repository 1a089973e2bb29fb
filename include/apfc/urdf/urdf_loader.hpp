// URDF adapter: builds an apfc::rbd::Chain from a URDF file with urdfdom (target apfc::urdf; the
// core never sees urdfdom).
//
// The chain runs from the base link to the tip link. Revolute and continuous joints become revolute
// joints, prismatic joints prismatic ones; fixed joints are merged: their placement folds into the
// next moving joint (or the tip offset) and every link welded to a moving body through fixed
// joints, on the path or on a side branch, adds its inertia to that body. Links welded to the base
// are fixed to the ground and drop out. Side branches behind a moving joint off the base-to-tip
// path are not part of the chain (their dynamics are ignored). Joint limits, effort and velocity
// limits, damping and friction are copied (infinite when absent, e.g. for continuous joints).
#pragma once

#include <cstddef>
#include <string>

#include "apfc/model/rbd/chain.hpp"

namespace apfc::urdf {

// Largest URDF accepted [bytes]: the iiwa's is 12 kB; a longer file or stream (/dev/zero) is
// refused once this much has been read.
inline constexpr std::size_t kMaxUrdfBytes = std::size_t{16} << 20;

// Loads the serial chain of file between base (default: the URDF root link) and tip (default: the
// single leaf below base; any branching into more than one sub-chain with moving joints, or
// several leaves, is an error then). tip_offset is appended to the tip link's frame (pose of the
// tool frame in the tip link). Allocates; throws std::runtime_error with a message
// "<file>: <link/joint/element>: <what was expected>" when the file cannot be read or parsed, a
// named link is missing or not below base, the path is not a serial chain, a link on it has an
// <inertial> with zero or negative mass or an inertia that is not positive definite or violates
// the triangle inequality of its principal moments, a joint is floating, planar or unknown, the
// links do not form a tree (a kinematic loop: a link with two parent joints), or the file is over
// kMaxUrdfBytes. urdfdom's own messages are folded into the one-line message.
rbd::Chain loadChainFromUrdf(const std::string& file, const std::string& base = "",
                             const std::string& tip = "", const rbd::Pose& tip_offset = {});

// The same, from the URDF text itself; name stands for the file in messages.
rbd::Chain loadChainFromUrdfText(const std::string& text, const std::string& name,
                                 const std::string& base = "", const std::string& tip = "",
                                 const rbd::Pose& tip_offset = {});

}  // namespace apfc::urdf
