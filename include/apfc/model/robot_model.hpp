// Rigid-robot dynamics for n joints, linear in a parameter vector theta (paper section III).
//
//   tau = M(q) qdd + C(q, qd) qd + G(q)                                   (eq. 15, T_d and f apart)
//   M(q) qr_dd + C(q, qd) qr_d + G(q) = Y(q, qd, qr_d, qr_dd) theta        (Slotine-Li regressor)
//
// The model holds the structure (kinematics, what is known); the parameters theta are passed to
// each
// call, so the same model evaluates the true plant (theta) and the controller's estimate
// (theta_hat).
// Scratch memory lives in a RobotData created once by createData(); no call allocates after that.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "apfc/core/types.hpp"

namespace apfc {

// Workspace of a RobotModel; models derive their own. Sized once by RobotModel::createData().
struct RobotData {
  virtual ~RobotData() = default;
  Matrix C;  // Coriolis scratch (n x n) for the default bias()
  Vector g;  // gravity scratch (n)
};

class RobotModel {
 public:
  virtual ~RobotModel() = default;

  // Number of joints n.
  virtual int nq() const = 0;
  // Number of parameters l (length of theta).
  virtual int numParameters() const = 0;
  // The model's own parameter values (the truth when the model is the plant), size l.
  virtual const Vector& parameters() const = 0;
  // One name per entry of theta, e.g. "m1".
  virtual std::vector<std::string> parameterNames() const = 0;
  // A workspace sized for this model. May allocate; call once, outside real-time loops.
  virtual std::unique_ptr<RobotData> createData() const = 0;

  // Inertia matrix M(q; theta), n x n, symmetric positive definite (Property 1).
  virtual void mass(const VectorCRef& theta, const VectorCRef& q, RobotData& data,
                    MatrixRef M) const = 0;
  // Coriolis matrix C(q, qd; theta), n x n, with Mdot - 2C skew-symmetric (Property 2).
  virtual void coriolis(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                        RobotData& data, MatrixRef C) const = 0;
  // Gravity torque G(q; theta), n.
  virtual void gravity(const VectorCRef& theta, const VectorCRef& q, RobotData& data,
                       VectorRef G) const = 0;
  // Slotine-Li regressor Y (n x l): Y theta = M qr_dd + C(q, qd) qr_d + G.
  virtual void regressor(const VectorCRef& q, const VectorCRef& qd, const VectorCRef& qr_d,
                         const VectorCRef& qr_dd, RobotData& data, MatrixRef Y) const = 0;

  // The two products of the Slotine-Li regressor Y = Y(q, qd, qr_d, qr_dd) at one state (the
  // gradient law's, eq. 26 and 31): Ytheta (n) = Y theta and Yts (l) = Y^T s for s (n). Default:
  // regressor() into Y (n x l, the caller's scratch), then the two products; a model that forms
  // them without Y (ChainRobotModel, rbd/slotine_li_products.hpp) leaves Y unspecified. Real-time
  // safe after createData().
  virtual void regressorProducts(const VectorCRef& q, const VectorCRef& qd, const VectorCRef& qr_d,
                                 const VectorCRef& qr_dd, const VectorCRef& theta,
                                 const VectorCRef& s, RobotData& data, MatrixRef Y,
                                 VectorRef Ytheta, VectorRef Yts) const;
  // Whether regressorProducts() forms the products without Y (then cheaper than the regressor);
  // false for the default route.
  virtual bool productsWithoutRegressor() const { return false; }

  // Bias h = C(q, qd) qd + G(q), n. Default: from coriolis() and gravity(); models may do better.
  virtual void bias(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                    RobotData& data, VectorRef h) const;
};

}  // namespace apfc
