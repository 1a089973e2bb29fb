// apfc::RobotModel of any serial Chain (paper section III, eq. 15 and Properties 1-2), with the
// dynamics evaluated by the O(n) / O(n^2) recursions of this folder for a GIVEN theta.
//
// Parameterisations of theta:
//  - Full: the 10 inertial parameters per body (chain.hpp: [m, m c, I about the body origin]),
//    l = 10 n, plus with friction 2 n columns [fv_1, fc_1, ..., fv_n, fc_n] (l = 12 n).
//  - Base: the r base parameters of base_parameters.hpp (Gautier and Khalil 1990), l = r. Each call
//    maps theta_base to the full vector with the dependent entries zero (baseToFull); because
//    Y_full baseToFull(theta_base) = Y_base theta_base at every state, that vector reproduces M, C,
//    G and the regressor of theta_base exactly, though it need not be physically consistent.
// parameters() holds the values of the chain (the URDF), in the chosen parameterisation; the
// friction entries are the joints' damping (viscous) and friction (Coulomb) values.
//
// Friction (when enabled) is not part of C or G: coriolis() and gravity() are the rigid-body
// terms, regressor() has the friction columns of regressor.hpp, and
// bias() = C qd + G + fv qd + fc sign(qd), so tau = M qdd + bias() = Y(q, qd, qd, qdd) theta.
//
// After createData() no call allocates; each call is O(n) (gravity, bias) or O(n^2).
#pragma once

#include <memory>

#include "apfc/model/rbd/base_parameters.hpp"
#include "apfc/model/rbd/chain.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc::rbd {

enum class Parameterisation { Full, Base };

struct ChainRobotModelOptions {
  Parameterisation parameterisation = Parameterisation::Full;  // layout of theta
  bool friction = false;      // add viscous and Coulomb friction parameters per joint
  BaseParameterOptions base;  // sampling of the base-parameter map (Base only)
};

// Workspace of a ChainRobotModel.
struct ChainRobotData : RobotData {
  explicit ChainRobotData(const Chain& chain, int num_full);
  ChainData chain;  // recursion workspace
  Vector pi_full;   // full parameter vector (10 n or 12 n) mapped from a base theta
  Matrix Y_full;    // full regressor (n x 10 n or 12 n) before the base-column selection
  Matrix Y_full2;   // a second one (momentumRegressors)
  Vector yts_full;  // Y_full^T s (10 n or 12 n) before the base-entry selection (regressorProducts)
};

class ChainRobotModel : public RobotModel {
 public:
  // chain: the robot (shared, immutable); gravity (3): gravitational acceleration in the base
  // frame, m/s^2. Computes the base-parameter map when asked for (allocates, may throw).
  ChainRobotModel(std::shared_ptr<const Chain> chain, const Eigen::Vector3d& gravity,
                  ChainRobotModelOptions options = {});

  int nq() const override { return chain_->nq(); }
  int numParameters() const override { return static_cast<int>(theta_.size()); }
  const Vector& parameters() const override { return theta_; }
  std::vector<std::string> parameterNames() const override;
  std::unique_ptr<RobotData> createData() const override;

  // M(q; theta) (n x n) by the CRBA (crba.hpp).
  void mass(const VectorCRef& theta, const VectorCRef& q, RobotData& data,
            MatrixRef M) const override;
  // C(q, qd; theta) (n x n) of coriolis.hpp, Mdot - 2C skew-symmetric. Friction excluded.
  void coriolis(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd, RobotData& data,
                MatrixRef C) const override;
  // G(q; theta) (n) by RNEA at rest (rnea.hpp).
  void gravity(const VectorCRef& theta, const VectorCRef& q, RobotData& data,
               VectorRef G) const override;
  // Y (n x l) with Y theta = M qr_dd + C(q, qd) qr_d + G (+ friction, regressor.hpp).
  void regressor(const VectorCRef& q, const VectorCRef& qd, const VectorCRef& qr_d,
                 const VectorCRef& qr_dd, RobotData& data, MatrixRef Y) const override;
  // Y theta (n) and Y^T s (l) of regressor() without forming Y (slotine_li_products.hpp): one
  // two-velocity Newton-Euler pass with the bodies' inertias from theta (a base theta through
  // baseToFull) and one outward pass of s's carried axes; base entries (Y_full^T s)[b], friction
  // columns those of regressor.hpp. Y is not touched. O(n), no allocation.
  void regressorProducts(const VectorCRef& q, const VectorCRef& qd, const VectorCRef& qr_d,
                         const VectorCRef& qr_dd, const VectorCRef& theta, const VectorCRef& s,
                         RobotData& data, MatrixRef Y, VectorRef Ytheta,
                         VectorRef Yts) const override;
  bool productsWithoutRegressor() const override { return true; }
  // The momentum and bias regressors of momentum_regressor.hpp in this parameterisation, Phi and Xi
  // (n x l), with the friction columns of the generic route of control/adaptation.cpp (regressor()
  // differences, Y_G = Y(q, qd, 0, 0)):
  //   Phi = Y(q, qd, 0, qd) - Y_G:                       Phi theta = M qd (no friction),
  //   Xi = Y_G - [qd^T (Y(q, qd, e_k, 0) - Y_G)]_k:     Xi theta = G - C^T qd + fc sign(qd) - fv qd
  // (the viscous column, linear in qr_d, enters that route's C^T qd). One pass instead of n + 2
  // regressor evaluations.
  void momentumRegressors(const VectorCRef& q, const VectorCRef& qd, RobotData& data, MatrixRef Phi,
                          MatrixRef Xi) const;
  // h (n) = C qd + G (+ fv qd + fc sign(qd)) by one RNEA pass.
  void bias(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd, RobotData& data,
            VectorRef h) const override;

  const Chain& chain() const { return *chain_; }
  const std::shared_ptr<const Chain>& sharedChain() const { return chain_; }
  const Eigen::Vector3d& gravityVector() const { return gravity_; }
  const ChainRobotModelOptions& options() const { return options_; }
  // The base-parameter map (rank() == 0 for the full parameterisation).
  const BaseParameters& baseParameters() const { return base_; }

 private:
  // Full inertial parameters (10 n) for theta: a view of theta, or of the workspace after mapping.
  Eigen::Ref<const Vector> inertial(const VectorCRef& theta, ChainRobotData& d) const;
  int numFull() const { return (options_.friction ? 12 : 10) * chain_->nq(); }

  std::shared_ptr<const Chain> chain_;
  Eigen::Vector3d gravity_;
  ChainRobotModelOptions options_;
  BaseParameters base_;
  Vector theta_;
};

}  // namespace apfc::rbd
