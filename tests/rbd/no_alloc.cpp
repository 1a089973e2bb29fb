// Real-time check: after one warm-up call, 1000 calls of each hot routine (recursions, the
// ChainRobotModel methods in every parameterisation, the task constraints) allocate nothing.
//
// Three guards: a counting global operator new (all forms), a counting malloc interposed over
// glibc's (Eigen allocates with std::malloc, also inside the library's own translation units), and
// Eigen's EIGEN_RUNTIME_NO_MALLOC check with set_is_malloc_allowed(false), its assertion routed
// to a counter so that it is active in release builds too (it covers Eigen code instantiated here).
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
std::atomic<long> g_eigen_asserts{0};
}  // namespace

void apfcEigenAssertFailed() {
  if (g_counting.load()) ++g_eigen_asserts;
}
#define eigen_assert(x) ((x) ? static_cast<void>(0) : ::apfcEigenAssertFailed())

#include <gtest/gtest.h>

#include "apfc/constraint/task_line.hpp"
#include "apfc/constraint/task_plane.hpp"
#include "apfc/constraint/task_sphere.hpp"
#include "apfc/constraint/task_stacked.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/coriolis.hpp"
#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/kinematics.hpp"
#include "apfc/model/rbd/regressor.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "apfc/model/rbd/slotine_li_products.hpp"
#include "rbd_test_support.hpp"

// ---- counting allocation functions
#if !defined(__SANITIZE_ADDRESS__)
#define APFC_COUNT_MALLOC 1
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_malloc(size);
}
#endif

namespace {
void* countedNew(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* countedAlignedNew(std::size_t size, std::align_val_t align) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  const std::size_t a = static_cast<std::size_t>(align);
  void* p = std::aligned_alloc(a, (size + a - 1) / a * a);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return countedNew(size); }
void* operator new[](std::size_t size) { return countedNew(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new(std::size_t size, std::align_val_t align) {
  return countedAlignedNew(size, align);
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return countedAlignedNew(size, align);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace apfc::rbd::test {
namespace {

constexpr int kCalls = 1000;

// Runs call once to warm up, then kCalls times with counting on; returns the allocations seen.
template <typename F>
long allocationsOf(F&& call) {
  call();
  g_allocations = 0;
  g_eigen_asserts = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  g_counting = true;
  for (int k = 0; k < kCalls; ++k) call();
  g_counting = false;
  Eigen::internal::set_is_malloc_allowed(true);
  return g_allocations.load() + g_eigen_asserts.load();
}

TEST(NoAllocation, CountersDetectAllocations) {
  // the guards themselves work: a heap vector and an Eigen temporary are both seen
  EXPECT_GT(allocationsOf([] {
              std::vector<int> v(3);
              (void)v;
            }),
            0);
#ifdef APFC_COUNT_MALLOC
  EXPECT_GT(allocationsOf([] {
              void* p = std::malloc(16);
              std::free(p);
            }),
            0);
#endif
  Eigen::VectorXd x = Eigen::VectorXd::Ones(50);
  double sink = 0.0;
  EXPECT_GT(allocationsOf([&] { sink += Eigen::VectorXd(2.0 * x).sum(); }), 0);
  EXPECT_GT(sink, 0.0);
}

class NoAllocation : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = loadCase(GetParam()); }
  ModelCase model_;
};

TEST_P(NoAllocation, HotCallsAfterWarmUp) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  const Eigen::Vector3d& g = model_.gravity;
  ChainData data(chain);
  StateSampler sample(chain, 101);
  const Eigen::VectorXd q = sample.position();
  const Eigen::VectorXd qd = sample.vector(2.0), qr_d = sample.vector(2.0);
  const Eigen::VectorXd qdd = sample.vector(5.0);
  const Vector& pi = chain.inertialParameters();
  Eigen::VectorXd tau(n);
  Eigen::MatrixXd M(n, n), C(n, n), Y(n, 10 * n), Yf(n, 2 * n), J(6, n);
  Eigen::Matrix<double, 6, 1> a6;

  EXPECT_EQ(allocationsOf([&] { forwardKinematics(chain, data, q); }), 0) << "forwardKinematics";
  EXPECT_EQ(allocationsOf([&] { tipJacobian(chain, data, q, J); }), 0) << "tipJacobian";
  EXPECT_EQ(allocationsOf([&] { tipJdotQd(chain, data, q, qd, a6); }), 0) << "tipJdotQd";
  EXPECT_EQ(allocationsOf([&] { rnea(chain, data, pi, q, qd, qdd, g, tau); }), 0) << "rnea";
  EXPECT_EQ(allocationsOf([&] { nonLinearEffects(chain, data, pi, q, qd, g, tau); }), 0)
      << "nonLinearEffects";
  EXPECT_EQ(allocationsOf([&] { generalizedGravity(chain, data, pi, q, g, tau); }), 0)
      << "generalizedGravity";
  EXPECT_EQ(allocationsOf([&] { slotineLiRnea(chain, data, pi, q, qd, qr_d, qdd, g, tau); }), 0)
      << "slotineLiRnea";
  EXPECT_EQ(allocationsOf([&] { crba(chain, data, pi, q, M); }), 0) << "crba";
  EXPECT_EQ(allocationsOf([&] { coriolisMatrix(chain, data, pi, q, qd, C); }), 0)
      << "coriolisMatrix";
  EXPECT_EQ(allocationsOf([&] { jointTorqueRegressor(chain, data, q, qd, qr_d, qdd, g, Y); }), 0)
      << "jointTorqueRegressor";
  EXPECT_EQ(allocationsOf([&] { frictionRegressor(qd, qr_d, Yf); }), 0) << "frictionRegressor";
  Eigen::VectorXd Ypi(n), Yts(10 * n);
  EXPECT_EQ(
      allocationsOf([&] { slotineLiProducts(chain, data, pi, q, qd, qr_d, qdd, qd, g, Ypi, Yts); }),
      0)
      << "slotineLiProducts";

  // the RobotModel interface in each parameterisation
  for (const auto parameterisation : {Parameterisation::Full, Parameterisation::Base}) {
    for (const bool friction : {false, true}) {
      ChainRobotModelOptions options;
      options.parameterisation = parameterisation;
      options.friction = friction;
      const ChainRobotModel robot(model_.chain, g, options);
      const std::string which =
          std::string(parameterisation == Parameterisation::Full ? "full" : "base") +
          (friction ? "+friction" : "");
      auto rd = robot.createData();
      const Vector& theta = robot.parameters();
      Eigen::MatrixXd Yr(n, robot.numParameters());
      EXPECT_EQ(allocationsOf([&] { robot.mass(theta, q, *rd, M); }), 0) << which << " mass";
      EXPECT_EQ(allocationsOf([&] { robot.coriolis(theta, q, qd, *rd, C); }), 0)
          << which << " coriolis";
      EXPECT_EQ(allocationsOf([&] { robot.gravity(theta, q, *rd, tau); }), 0)
          << which << " gravity";
      EXPECT_EQ(allocationsOf([&] { robot.bias(theta, q, qd, *rd, tau); }), 0) << which << " bias";
      EXPECT_EQ(allocationsOf([&] { robot.regressor(q, qd, qr_d, qdd, *rd, Yr); }), 0)
          << which << " regressor";
      Eigen::VectorXd Yth(n), Yts_r(robot.numParameters());
      EXPECT_EQ(allocationsOf([&] {
                  robot.regressorProducts(q, qd, qr_d, qdd, theta, qd, *rd, Yr, Yth, Yts_r);
                }),
                0)
          << which << " regressorProducts";
    }
  }

  // the task constraints (the plant's constrained solve calls them every step)
  const Eigen::Vector3d p = forwardKinematics(chain, data, q).p;
  auto plane = std::make_shared<TaskPlaneConstraint>(model_.chain, Eigen::Vector3d::UnitZ(), p.z());
  auto sphere =
      std::make_shared<TaskSphereConstraint>(model_.chain, p + Eigen::Vector3d::UnitX(), 1.0);
  auto line = std::make_shared<TaskLineConstraint>(model_.chain, p, Eigen::Vector3d::UnitY());
  const StackedConstraint stacked({plane, sphere, line});
  const HolonomicConstraint* all[] = {plane.get(), sphere.get(), line.get(), &stacked};
  for (const HolonomicConstraint* c : all) {
    auto cd = c->createData();
    Eigen::VectorXd phi(c->dim()), jd(c->dim());
    Eigen::MatrixXd Jc(c->dim(), n), Js(3, n);
    EXPECT_EQ(allocationsOf([&] { c->phi(q, *cd, phi); }), 0) << "phi";
    EXPECT_EQ(allocationsOf([&] { c->jacobian(q, *cd, Jc); }), 0) << "jacobian";
    EXPECT_EQ(allocationsOf([&] { c->jdotQd(q, qd, *cd, jd); }), 0) << "jdotQd";
    EXPECT_EQ(allocationsOf([&] { c->sensorJacobian(q, *cd, Js); }), 0) << "sensorJacobian";
  }
}

INSTANTIATE_TEST_SUITE_P(Models, NoAllocation, ::testing::ValuesIn(modelNames()));

}  // namespace
}  // namespace apfc::rbd::test
