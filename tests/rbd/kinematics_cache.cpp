// The per-sample kinematics cache (model/rbd/chain_kinematics.hpp): ChainData built in one sharing
// scope share one cache; every kernel read through it gives the same bits as on a ChainData of its
// own (the uncached computation at that q), and a cache filled at one q is never read at another,
// whichever ChainData of the scope moved it.
#include <gtest/gtest.h>

#include <cstring>

#include "apfc/constraint/task_plane.hpp"
#include "apfc/model/rbd/chain_kinematics.hpp"
#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/kinematics.hpp"
#include "apfc/model/rbd/momentum_regressor.hpp"
#include "apfc/model/rbd/regressor.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

// the same bits: the same size and every byte equal
template <class A, class B>
bool sameBits(const A& a, const B& b) {
  const Eigen::MatrixXd x = a, y = b;
  return x.rows() == y.rows() && x.cols() == y.cols() &&
         std::memcmp(x.data(), y.data(), sizeof(double) * static_cast<std::size_t>(x.size())) == 0;
}

// Every q-dependent quantity of the kernels on one ChainData at (q, qd): the poses' tip, the tip
// Jacobian (cached and not), the mass matrix (Sx), the bias, the regressor and the momentum
// regressors, and a plane constraint's J and Jdot qd on a TaskPointData (fed the same chain).
struct Quantities {
  Eigen::MatrixXd tipR, tipP, J6, J6c, M, h, Y, Phi, Xi, Jc, jdqd;
};

Quantities evaluate(const ModelCase& mc, ChainData& data, const TaskPlaneConstraint& plane,
                    ConstraintData& cdata, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const Chain& c = *mc.chain;
  const int n = c.nq();
  const Eigen::VectorXd& pi = c.inertialParameters();
  Quantities out;
  const Pose& tip = forwardKinematics(c, data, q);
  out.tipR = tip.R;
  out.tipP = tip.p;
  out.J6.resize(6, n);
  tipJacobian(c, data, q, out.J6);
  out.J6c = cachedTipJacobian(c, data, q);
  out.M.resize(n, n);
  crba(c, data, pi, q, out.M);
  out.h.resize(n, 1);
  nonLinearEffects(c, data, pi, q, qd, mc.gravity, out.h);
  out.Y.resize(n, 10 * n);
  jointTorqueRegressor(c, data, q, qd, 0.5 * qd, qd, mc.gravity, out.Y);
  out.Phi.resize(n, 10 * n);
  out.Xi.resize(n, 10 * n);
  momentumRegressors(c, data, q, qd, mc.gravity, out.Phi, out.Xi);
  out.Jc.resize(1, n);
  plane.jacobian(q, cdata, out.Jc);
  out.jdqd.resize(1, 1);
  plane.jdotQd(q, qd, cdata, out.jdqd);
  return out;
}

void expectSameBits(const Quantities& a, const Quantities& b, const std::string& what) {
  EXPECT_TRUE(sameBits(a.tipR, b.tipR)) << what << ": tip rotation";
  EXPECT_TRUE(sameBits(a.tipP, b.tipP)) << what << ": tip position";
  EXPECT_TRUE(sameBits(a.J6, b.J6)) << what << ": tip Jacobian";
  EXPECT_TRUE(sameBits(a.J6c, b.J6c)) << what << ": cached tip Jacobian";
  EXPECT_TRUE(sameBits(a.M, b.M)) << what << ": mass matrix";
  EXPECT_TRUE(sameBits(a.h, b.h)) << what << ": bias";
  EXPECT_TRUE(sameBits(a.Y, b.Y)) << what << ": regressor";
  EXPECT_TRUE(sameBits(a.Phi, b.Phi)) << what << ": momentum regressor";
  EXPECT_TRUE(sameBits(a.Xi, b.Xi)) << what << ": bias regressor";
  EXPECT_TRUE(sameBits(a.Jc, b.Jc)) << what << ": constraint Jacobian";
  EXPECT_TRUE(sameBits(a.jdqd, b.jdqd)) << what << ": constraint Jdot qd";
}

class KinematicsCache : public ::testing::TestWithParam<std::string> {};

TEST_P(KinematicsCache, DataOfOneScopeShareOneCacheOutsideAScopeEachHasItsOwn) {
  const ModelCase mc = loadCase(GetParam());
  const TaskPlaneConstraint plane(mc.chain, Eigen::Vector3d(0.2, -0.1, 1.0), 0.3);
  ChainData lone_a(*mc.chain), lone_b(*mc.chain);
  EXPECT_NE(lone_a.kin, lone_b.kin);
  const ChainKinematicsSharing share;
  ChainData a(*mc.chain), b(*mc.chain);
  const auto cdata = plane.createData();
  EXPECT_EQ(a.kin, b.kin);
  EXPECT_EQ(static_cast<TaskPointData&>(*cdata).chain.kin, a.kin);
  // the names of the workspace are the cache's entries
  EXPECT_EQ(&a.X, &a.kin->X);
  EXPECT_EQ(&b.Sx, &a.kin->Sx);
  {
    // an inner scope has its own
    const ChainKinematicsSharing inner;
    ChainData c(*mc.chain);
    EXPECT_NE(c.kin, a.kin);
  }
  ChainData d(*mc.chain);
  EXPECT_EQ(d.kin, a.kin);
}

TEST_P(KinematicsCache, SharedCacheGivesTheUncachedBitsAndNeverAStaleEntry) {
  const ModelCase mc = loadCase(GetParam());
  const TaskPlaneConstraint plane(mc.chain, Eigen::Vector3d(0.2, -0.1, 1.0), 0.3);
  StateSampler sample(*mc.chain, 7);
  const Eigen::VectorXd q1 = sample.position(), q2 = sample.position();
  const Eigen::VectorXd qd1 = sample.vector(1.5), qd2 = sample.vector(1.5);

  // the reference: a fresh workspace of its own (nothing cached) for each evaluation
  auto fresh = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    ChainData data(*mc.chain);
    const auto cdata = plane.createData();
    return evaluate(mc, data, plane, *cdata, q, qd);
  };
  const Quantities ref1 = fresh(q1, qd1), ref2 = fresh(q2, qd2);
  // the two states differ in every quantity that depends on q (the test can fail)
  ASSERT_FALSE(sameBits(ref1.J6, ref2.J6));
  ASSERT_FALSE(sameBits(ref1.M, ref2.M));

  const ChainKinematicsSharing share;
  ChainData a(*mc.chain), b(*mc.chain);
  const auto ca = plane.createData(), cb = plane.createData();
  // a at q1 fills the cache; b at q1 reads it; b at q2 moves it; a at q1 again must not read q2's
  expectSameBits(evaluate(mc, a, plane, *ca, q1, qd1), ref1, "a at q1");
  expectSameBits(evaluate(mc, b, plane, *cb, q1, qd1), ref1, "b at q1 (shared)");
  expectSameBits(evaluate(mc, b, plane, *cb, q2, qd2), ref2, "b at q2");
  expectSameBits(evaluate(mc, a, plane, *ca, q1, qd1), ref1, "a at q1 after b at q2");
  expectSameBits(evaluate(mc, a, plane, *ca, q2, qd2), ref2, "a at q2");
  // q moved by a small step (as from one sample to the next): the new values
  const Eigen::VectorXd q3 = q2 + Eigen::VectorXd::Constant(mc.chain->nq(), 0.01);
  const Quantities ref3 = fresh(q3, qd2);
  ASSERT_FALSE(sameBits(ref3.J6, ref2.J6));
  expectSameBits(evaluate(mc, b, plane, *cb, q3, qd2), ref3, "b at q3");
  // the cached Jacobian's reference follows the cache: at q2 again, q2's
  EXPECT_TRUE(sameBits(cachedTipJacobian(*mc.chain, a, q2), ref2.J6));
}

INSTANTIATE_TEST_SUITE_P(Models, KinematicsCache, ::testing::ValuesIn(modelNames()));

}  // namespace
}  // namespace apfc::rbd::test
