// Cross-check against orocos-KDL 1.5 (kdl_parser on the same URDF): M from ChainDynParam::
// JntToMass, C qd from JntToCoriolis, G from JntToGravity and tau from ChainIdSolver_RNE, at 100
// seeded random states, to 1e-9 relative.
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "apfc/model/rbd/coriolis.hpp"
#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

class KdlCrossCheck : public ::testing::TestWithParam<std::string> {};

TEST_P(KdlCrossCheck, MassCoriolisGravityAndInverseDynamics) {
  const std::string file = modelPath(GetParam() + ".urdf");
  const ModelCase model = loadCase(GetParam());
  const Chain& chain = *model.chain;
  const int n = chain.nq();

  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromFile(file, tree));
  KDL::Chain kchain;
  ASSERT_TRUE(tree.getChain(chain.baseName(), chain.tipName(), kchain));
  ASSERT_EQ(static_cast<int>(kchain.getNrOfJoints()), n);
  const KDL::Vector g(model.gravity.x(), model.gravity.y(), model.gravity.z());
  KDL::ChainDynParam dyn(kchain, g);
  KDL::ChainIdSolver_RNE id(kchain, g);

  ChainData data(chain);
  StateSampler sample(chain, 91);
  const Vector& pi = chain.inertialParameters();
  KDL::JntArray kq(n), kqd(n), kqdd(n), kcor(n), kgrav(n), ktau(n);
  KDL::JntSpaceInertiaMatrix kM(n);
  KDL::Wrenches no_wrench(kchain.getNrOfSegments(), KDL::Wrench::Zero());
  Eigen::MatrixXd M(n, n), C(n, n);
  Eigen::VectorXd G(n), tau(n);
  double err_M = 0.0, err_Cqd = 0.0, err_G = 0.0, err_tau = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    const Eigen::VectorXd qdd = sample.vector(5.0);
    kq.data = q;
    kqd.data = qd;
    kqdd.data = qdd;
    ASSERT_GE(dyn.JntToMass(kq, kM), 0);
    ASSERT_GE(dyn.JntToCoriolis(kq, kqd, kcor), 0);
    ASSERT_GE(dyn.JntToGravity(kq, kgrav), 0);
    ASSERT_GE(id.CartToJnt(kq, kqd, kqdd, no_wrench, ktau), 0);

    crba(chain, data, pi, q, M);
    coriolisMatrix(chain, data, pi, q, qd, C);
    generalizedGravity(chain, data, pi, q, model.gravity, G);
    rnea(chain, data, pi, q, qd, qdd, model.gravity, tau);
    err_M = std::max(err_M, relativeError(M, kM.data));
    err_Cqd = std::max(err_Cqd, relativeError(Eigen::VectorXd(C * qd), kcor.data));
    err_G = std::max(err_G, relativeError(G, kgrav.data, 1.0));
    err_tau = std::max(err_tau, relativeError(tau, ktau.data));
  }
  std::cout << "[ info ] " << GetParam() << " vs KDL, max relative error over 100 states: M "
            << err_M << ", C qd " << err_Cqd << ", G " << err_G << ", RNEA tau " << err_tau << "\n";
  EXPECT_LT(err_M, 1e-9);
  EXPECT_LT(err_Cqd, 1e-9);
  EXPECT_LT(err_G, 1e-9);
  EXPECT_LT(err_tau, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Models, KdlCrossCheck, ::testing::Values("iiwa14", "planar3"));

}  // namespace
}  // namespace apfc::rbd::test
