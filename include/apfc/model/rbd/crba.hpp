// Composite-rigid-body algorithm for the joint-space inertia matrix of a serial Chain
// (Featherstone 2008, sec. 6.2, Table 6.2; Walker and Orin 1982).
#pragma once

#include "apfc/model/rbd/chain.hpp"

namespace apfc::rbd {

// Inertia matrix M(q; pi) (n x n, full symmetric matrix written) at q (n) for the parameters pi
// (10 n, chain.hpp). The composite inertia I^c_i of bodies i..n-1 is accumulated inward; then
// M_ii = S_i . I^c_i S_i and M_ji = M_ij = (X_{i<-j} S_j) . I^c_i S_i for j < i. Symmetric positive
// definite for physically consistent pi. O(n^2), no allocation; fills data.X, data.Sx.
void crba(const Chain& model, ChainData& data, const VectorCRef& pi, const VectorCRef& q,
          MatrixRef M);

}  // namespace apfc::rbd
