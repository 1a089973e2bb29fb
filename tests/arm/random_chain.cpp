// The seeded random arms (model/rbd/random_chain.hpp): the URDF text loads with the URDF loader
// into the same chain, M is symmetric positive definite, the inertias are physically consistent,
// the task starts on its surface, the draw is reproducible, and the scenario text loads.
#include "apfc/model/rbd/random_chain.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <filesystem>
#include <fstream>
#include <random>

#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/kinematics.hpp"
#include "apfc/model/rbd/pseudo_inertia.hpp"
#include "apfc/scenario/scenario.hpp"
#include "apfc/urdf/urdf_loader.hpp"

namespace apfc::rbd {
namespace {

std::filesystem::path writeArm(const RandomArm& arm, const std::string& stem) {
  const auto dir = std::filesystem::temp_directory_path() / "apfc_random_arms";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / (stem + ".urdf")) << arm.urdf;
  std::ofstream(dir / (stem + ".yaml")) << arm.scenarioYaml(stem + ".urdf");
  return dir / stem;
}

TEST(RandomChain, ArmsLoadAndAreConsistent) {
  int spheres = 0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const RandomArm arm = randomArm(seed);
    const int n = arm.chain.nq();
    ASSERT_GE(n, 3);
    ASSERT_LE(n, 7);
    spheres += arm.sphere ? 1 : 0;
    const auto stem = writeArm(arm, "arm" + std::to_string(seed));
    const Chain loaded = urdf::loadChainFromUrdf(stem.string() + ".urdf");
    ASSERT_EQ(loaded.nq(), n);
    EXPECT_LT((loaded.inertialParameters() - arm.chain.inertialParameters()).norm(),
              1e-12 * arm.chain.inertialParameters().norm());
    for (int i = 0; i < n; ++i) {
      EXPECT_GT(pseudoInertiaMinEigenvalue(loaded.inertialParameters().segment<10>(10 * i)), 0.0);
      EXPECT_GE(loaded.body(i).mass, 0.2);
      EXPECT_LE(loaded.body(i).mass, 5.0);
    }
    // M SPD at the start posture and at random postures
    ChainData data(loaded);
    Matrix M(n, n);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int trial = 0; trial < 5; ++trial) {
      Vector q = trial == 0 ? arm.q0 : Vector::NullaryExpr(n, [&]() { return u(rng); });
      crba(loaded, data, loaded.inertialParameters(), q, M);
      EXPECT_LT((M - M.transpose()).norm(), 1e-14 * M.norm());
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix>(M).eigenvalues()(0), 0.0);
    }
    // the start posture puts the tool at the circle's start, on the surface
    const Eigen::Vector3d p0 = forwardKinematics(loaded, data, arm.q0).p;
    EXPECT_LT((p0 - (arm.centre + arm.radius * Eigen::Vector3d::UnitX())).norm(), 1e-12);
    if (arm.sphere) {
      EXPECT_NEAR((p0 - arm.sphere_centre).norm(), arm.sphere_radius, 1e-12);
    } else {
      EXPECT_NEAR(-p0.z(), arm.plane_offset, 1e-12);
    }
  }
  EXPECT_GT(spheres, 10);
  EXPECT_LT(spheres, 40);
}

TEST(RandomChain, Reproducible) {
  EXPECT_EQ(randomArm(7).urdf, randomArm(7).urdf);
  EXPECT_NE(randomArm(7).urdf, randomArm(8).urdf);
}

TEST(RandomChain, ScenarioTextLoads) {
  // the file names only robot, constraint, trajectory, force and controller type; today's loader
  // also wants the start (initial.q / from_reference) and refuses registry names as type, given
  // here as overrides until the loader derives them
  for (std::uint64_t seed : {1u}) {  // one: the loader solves the IK along the whole run (~9 s)
    const RandomArm arm = randomArm(seed);
    const auto stem = writeArm(arm, "scn" + std::to_string(seed));
    std::ostringstream q;
    q << "initial.q=[";
    for (Eigen::Index k = 0; k < arm.q0.size(); ++k) q << (k ? "," : "") << arm.q0(k);
    q << "]";
    const auto s = loadScenario(stem.string() + ".yaml",
                                {q.str(), "initial.from_reference=true", "controller.type=paper",
                                 "controller.theta_hat0_scale=0.8"});
    ASSERT_TRUE(s);
    EXPECT_LT((s->q0 - arm.q0).norm(), 1e-6) << seed;
  }
}

}  // namespace
}  // namespace apfc::rbd
