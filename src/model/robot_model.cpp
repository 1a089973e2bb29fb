#include "apfc/model/robot_model.hpp"

namespace apfc {

void RobotModel::regressorProducts(const VectorCRef& q, const VectorCRef& qd,
                                   const VectorCRef& qr_d, const VectorCRef& qr_dd,
                                   const VectorCRef& theta, const VectorCRef& s, RobotData& data,
                                   MatrixRef Y, VectorRef Ytheta, VectorRef Yts) const {
  // the regressor's route: Y formed, then Y theta and Y^T s
  regressor(q, qd, qr_d, qr_dd, data, Y);
  Ytheta.noalias() = Y * theta;
  Yts.noalias() = Y.transpose() * s;
}

void RobotModel::bias(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                      RobotData& data, VectorRef h) const {
  // h = C qd + G, using the workspace's scratch
  coriolis(theta, q, qd, data, data.C);
  gravity(theta, q, data, data.g);
  h.noalias() = data.C * qd;
  h += data.g;
}

}  // namespace apfc
