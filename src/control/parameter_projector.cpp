#include "apfc/control/parameter_projector.hpp"

#include "apfc/control/adaptation.hpp"

namespace apfc {

void BoxProjector::project(const VectorCRef& theta_hat, const VectorCRef&,
                           VectorRef theta_hat_dot) noexcept {
  projectRate(theta_hat, lo_, hi_, theta_hat_dot);
}

}  // namespace apfc
