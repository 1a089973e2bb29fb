// Real-time safety of the per-sample calls of the arm building blocks: the natural adaptation's
// gradient, rate and step, the natural law of the controller (composite form, plain and normalised,
// with and without the normalised prediction error), the normalised composite law (with and
// without it), and the joint friction model's M, bias and regressor make no heap allocation after
// construction (counting operator new, and Eigen's EIGEN_RUNTIME_NO_MALLOC guard in a copy of the
// core built for it; tests/estimation/CMakeLists.txt).
#include <gtest/gtest.h>

#include <memory>

#include "apfc/constraint/task_plane.hpp"
#include "apfc/control/composite_adaptation.hpp"
#include "apfc/control/natural_adaptation.hpp"
#include "apfc/control/natural_adaptation_law.hpp"
#include "apfc/model/joint_friction_model.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/random_chain.hpp"
#include "arm_on_plane.hpp"
#include "counting_new.hpp"

namespace {

using namespace apfc;

class NoAllocScope {
 public:
  NoAllocScope() : news0_(g_news.load()), eigen0_(g_eigen_failures.load()) {
    Eigen::internal::set_is_malloc_allowed(false);
    g_counting.store(true);
  }
  ~NoAllocScope() {
    g_counting.store(false);
    Eigen::internal::set_is_malloc_allowed(true);
  }
  long news() const { return g_news.load() - news0_; }
  long eigenFailures() const { return g_eigen_failures.load() - eigen0_; }

 private:
  long news0_, eigen0_;
};

TEST(ArmRealtime, NaturalAdaptationAndFrictionModelDoNotAllocate) {
  const rbd::RandomArm arm = rbd::randomArm(2);
  auto chain = std::make_shared<const rbd::Chain>(arm.chain);
  auto inner = std::make_shared<const rbd::ChainRobotModel>(chain, Eigen::Vector3d(0, 0, -9.81));
  const int n = chain->nq();
  JointFrictionModel fm(inner, jointFrictionFromChain(*chain, Vector::Constant(n, 0.01)));
  auto data = fm.createData();
  const int l = fm.numParameters();
  NaturalAdaptationParams prm;
  prm.links = n;
  prm.extra = 3 * n;
  prm.gamma = Vector::Ones(4 * n);
  prm.composite_gain = 1.0;
  NaturalAdaptation law(prm, n);
  Vector theta0 = fm.parameters();
  theta0.tail(3 * n).setConstant(0.05);  // positive friction and armature starts
  Vector z(l), g(l), zdot(l), th(l), h(n), tau_f(n), xb2(n), q = arm.q0, qd(n);
  Matrix Y(n, l), Yf(n, l), M(n, n);
  law.initialState(theta0, z);
  qd.setConstant(0.3);
  xb2.setConstant(0.01);
  tau_f.setConstant(0.5);
  // warm-up, then guarded
  for (int pass = 0; pass < 2; ++pass) {
    std::unique_ptr<NoAllocScope> guard;
    if (pass == 1) guard = std::make_unique<NoAllocScope>();
    for (int k = 0; k < 100; ++k) {
      fm.regressor(q, qd, qd, qd, *data, Y);
      fm.mass(theta0, q, *data, M);
      fm.bias(theta0, q, qd, *data, h);
      Yf = Y;
      ASSERT_EQ(law.gradient(z, Y, xb2, Yf, tau_f, g), Status::Ok);
      ASSERT_EQ(law.rate(z, g, zdot), Status::Ok);
      ASSERT_EQ(law.advance(1e-3, z, g), Status::Ok);
      law.theta(z, th);
    }
    if (guard) {
      EXPECT_EQ(guard->news(), 0);
      EXPECT_EQ(guard->eigenFailures(), 0) << g_first_eigen_failure;
    }
  }
  EXPECT_GT(law.minEigenvalue(z), 0.0);
}

// 0: the plain composite term; 1: normalised per direction; 2: and its prediction error
// normalised (prediction_normalisation.hpp); 3: with the record normalised too; 4: normalised per
// direction and gated by the tracking error with a settle time (composite_gate.hpp); 5: normalised
// per direction with the filter at 5 ms (tangent_prediction_filter.hpp, decimated); 6: normalised
// per direction with the retraction step and D_e on every third refresh; 7: the plain term with
// the retraction step (natural_law_options.hpp); 8: the gate confined to the start (window 0.05 s:
// the gate, its taper and 1 within the 0.2 s run)
class ArmRealtimeLaw : public ::testing::TestWithParam<int> {};

// the natural law (composite form) with the plain and with the normalised composite term, whose
// record and factorisation run every 10 samples
TEST_P(ArmRealtimeLaw, NaturalAdaptationLawDoesNotAllocate) {
  const test::ArmOnPlane a2(2);
  const rbd::RandomArm& arm = a2.arm;
  const rbd::ChainRobotModel& model = a2.model;
  const TaskPlaneConstraint& plane = a2.plane;
  const int n = a2.n, l = a2.l;
  CompositeAdaptationParams cp;
  cp.gain = 1.0;
  cp.least_squares = GetParam() >= 1 && GetParam() != 7;
  cp.normalisation = GetParam() == 2 || GetParam() == 3 ? 0.1 : 0.0;
  cp.normalise_record = GetParam() == 3;
  cp.gate = GetParam() == 4 ? 0.05 : 0.0;
  cp.settle_time = GetParam() == 4 ? 0.5 : 0.0;
  cp.filter_period = GetParam() == 5 ? 5e-3 : 0.0;
  if (GetParam() == 8) {
    cp.gate = 0.05;
    cp.gate_time = 0.05;
  }
  const Vector theta0 = 0.8 * model.parameters();
  NaturalLawOptions opt;
  opt.step = GetParam() >= 6 ? NaturalStep::Retraction : NaturalStep::Exponential;
  opt.metric_every = GetParam() == 6 ? 3 : 1;
  NaturalAdaptationLaw law(model, plane, theta0, Vector::Ones(n), &cp, opt);
  Vector x(law.stateSize()), xdot(law.stateSize()), q = arm.q0, qd = Vector::Constant(n, 0.3);
  const Vector tau = Vector::Constant(n, 0.5), xb2 = Vector::Constant(n, 0.01);
  Matrix Y(n, l);
  auto data = model.createData();
  model.regressor(q, qd, qd, qd, *data, Y);
  const JointStart start{theta0, q, qd, true};
  law.initialState(0.0, start, x);
  for (int pass = 0; pass < 2; ++pass) {
    std::unique_ptr<NoAllocScope> guard;
    if (pass == 1) guard = std::make_unique<NoAllocScope>();
    for (int k = 0; k < 100; ++k) {
      const VectorCRef qr(q), qdr(qd), taur(tau);
      const AdaptationPoint ap{1e-3 * (k + 100 * pass), qr, qdr, Y, xb2, taur};
      ASSERT_EQ(law.rate(ap, x, xdot), Status::Ok);
      law.advance(1e-3, xdot, x);
    }
    if (guard) {
      EXPECT_EQ(guard->news(), 0);
      EXPECT_EQ(guard->eigenFailures(), 0) << g_first_eigen_failure;
    }
  }
  EXPECT_TRUE(x.allFinite());
}

INSTANTIATE_TEST_SUITE_P(Metric, ArmRealtimeLaw, ::testing::Values(0, 1, 2, 3, 4, 5, 6, 7, 8));

// the gradient composite law normalised per direction, its prediction error unnormalised (0) and
// normalised (0.1)
class ArmRealtimeComposite : public ::testing::TestWithParam<double> {};

TEST_P(ArmRealtimeComposite, NormalisedCompositeLawDoesNotAllocate) {
  const test::ArmOnPlane a2(2);
  const rbd::RandomArm& arm = a2.arm;
  const rbd::ChainRobotModel& model = a2.model;
  const TaskPlaneConstraint& plane = a2.plane;
  const int n = a2.n, l = a2.l;
  CompositeAdaptationParams cp;
  cp.gain = 1.0;
  cp.least_squares = true;
  cp.normalisation = GetParam();
  const Vector theta0 = 0.8 * model.parameters();
  CompositeAdaptation law(model, plane, theta0, Matrix::Identity(l, l), cp);
  Vector x(law.stateSize()), xdot(law.stateSize()), q = arm.q0, qd = Vector::Constant(n, 0.3);
  const Vector tau = Vector::Constant(n, 0.5), xb2 = Vector::Constant(n, 0.01);
  Matrix Y(n, l);
  auto data = model.createData();
  model.regressor(q, qd, qd, qd, *data, Y);
  law.initialState(0.0, JointStart{theta0, q, qd, true}, x);
  for (int pass = 0; pass < 2; ++pass) {
    std::unique_ptr<NoAllocScope> guard;
    if (pass == 1) guard = std::make_unique<NoAllocScope>();
    for (int k = 0; k < 100; ++k) {
      const VectorCRef qr(q), qdr(qd), taur(tau);
      const AdaptationPoint ap{1e-3 * (k + 100 * pass), qr, qdr, Y, xb2, taur};
      ASSERT_EQ(law.rate(ap, x, xdot), Status::Ok);
      law.advance(1e-3, xdot, x);
    }
    if (guard) {
      EXPECT_EQ(guard->news(), 0);
      EXPECT_EQ(guard->eigenFailures(), 0) << g_first_eigen_failure;
    }
  }
  EXPECT_TRUE(x.allFinite());
}

INSTANTIATE_TEST_SUITE_P(Normalisation, ArmRealtimeComposite, ::testing::Values(0.0, 0.1));

}  // namespace
