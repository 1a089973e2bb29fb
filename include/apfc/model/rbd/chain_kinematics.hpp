// The kinematics of a serial Chain at one q, cached once per q and shared by every ChainData that
// reads it (the per-sample kinematics cache): the joint placements X, the body and tip poses oX,
// oXtip, the joint axes carried into later bodies Sx and the tip Jacobian J6 (kinematics.hpp).
//
// Every entry depends on q alone and is keyed on the q it was computed at (bitwise): a call at
// another q recomputes the placements and marks the rest stale, so a stale entry is never read,
// whichever ChainData asked last. Within one sample of a controller its parts (the law's
// regressor and constraint Jacobian, the model multiplier's CRBA, bias and Jdot qd, the tangent
// filter's momentum regressors, projector and Jdot) all evaluate at the sample's q, so the
// shared cache computes the sines and cosines, the poses, Sx and J once for all of them.
//
// Sharing: while a ChainKinematicsSharing lives on a thread, every ChainData built on that thread
// for the same Chain gets that scope's cache (a controller's parts, built inside one scope); a
// ChainData built outside any scope has a cache of its own (the behaviour before the cache was
// shared). The cache keeps no reference to the model beyond its address as the sharing key: the
// Chain stays immutable, the cache is the data's. The datas sharing one cache must be used from
// one thread. No call after construction allocates.
#pragma once

#include <memory>
#include <vector>

#include "apfc/core/types.hpp"
#include "apfc/model/rbd/spatial.hpp"

namespace apfc::rbd {

class Chain;

struct ChainKinematics {
  explicit ChainKinematics(const Chain& model);

  const Chain* chain;        // the chain it is sized for (the sharing key only)
  Vector q;                  // the q of every valid entry below (n)
  bool X_valid = false;      // X is that of q
  std::vector<Pose> X;       // pose of body i in body i-1 (base for i = 0) at q (n)
  bool poses_valid = false;  // oX and oXtip are those of X
  std::vector<Pose> oX;      // pose of body i in the base frame (n)
  Pose oXtip;                // pose of the tip frame in the base frame
  bool Sx_valid = false;     // Sx is that of X
  std::vector<Motion> Sx;    // axis of joint j seen in body i at entry i n + j, j <= i (n^2)
  bool J_valid = false;      // J6 is that of the poses
  Matrix J6;                 // tip Jacobian [linear; angular] (6 x n)
};

// A sharing scope (RAII, not copyable): the ChainData built on this thread while it lives share one
// ChainKinematics per Chain. Scopes nest; the innermost one is used.
class ChainKinematicsSharing {
 public:
  ChainKinematicsSharing();
  ~ChainKinematicsSharing();
  ChainKinematicsSharing(const ChainKinematicsSharing&) = delete;
  ChainKinematicsSharing& operator=(const ChainKinematicsSharing&) = delete;

  // The cache a new ChainData of model gets: the innermost scope's (made on first use), or a new
  // one outside any scope.
  static std::shared_ptr<ChainKinematics> acquire(const Chain& model);

 private:
  ChainKinematicsSharing* outer_;
  std::vector<std::shared_ptr<ChainKinematics>> caches_;
};

}  // namespace apfc::rbd
