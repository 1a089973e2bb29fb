#include "apfc/model/robot_model.hpp"

namespace apfc {

void RobotModel::bias(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                      RobotData& data, VectorRef h) const {
  // h = C qd + G, using the workspace's scratch
  coriolis(theta, q, qd, data, data.C);
  gravity(theta, q, data, data.g);
  h.noalias() = data.C * qd;
  h += data.g;
}

}  // namespace apfc
