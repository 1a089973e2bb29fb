// The MuJoCo two-link models against apfc::TwoLinkModel (paper eq. 60): the mass matrix
// (mj_fullM of qM after mj_forward), the bias qfrc_bias = C qd (gravity off) and the tool's
// position (PlanarWorktable::tip) at 100 seeded random states, for both models (the bilateral one's
// arm block: its follower is a separate body).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <iostream>
#include <random>

#include "apfc/constraint/worktable.hpp"
#include "apfc/model/two_link.hpp"
#include "mujoco_test_support.hpp"

namespace apfc::mujoco_test {
namespace {

class TwoLinkAgainstModel : public ::testing::TestWithParam<bool> {};

TEST_P(TwoLinkAgainstModel, MassBiasAndToolPositionMatch) {
  const bool bilateral = GetParam();
  MujocoPlant plant(twoLinkOptions(bilateral));
  const mjModel* m = plant.model();
  mjData* d = plant.data();
  ASSERT_EQ(plant.nq(), 2);
  EXPECT_EQ(m->opt.gravity[0], 0.0);
  EXPECT_EQ(m->opt.gravity[1], 0.0);
  EXPECT_EQ(m->opt.gravity[2], 0.0);

  TwoLinkParams p;  // the paper's values: m = 1 kg, l = 1 m, lc = 0.5 m, I = m l^2 / 12
  const TwoLinkModel model(p, TwoLinkParameterization::Masses);
  const PlanarWorktable table({p.l1, p.l2}, 0.0);
  auto md = model.createData();
  const int tool = mj_name2id(m, mjOBJ_GEOM, "tool");
  const int nv = m->nv;
  const auto& qa = plant.qposAddress();
  const auto& va = plant.dofAddress();

  std::mt19937 gen(20240611u);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-3.0, 3.0);
  Eigen::MatrixXd M(2, 2), C(2, 2);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M_mj(nv, nv);
  double err_M = 0.0, err_h = 0.0, err_x = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::Vector2d q(angle(gen), angle(gen)), qd(rate(gen), rate(gen));
    mj_resetData(m, d);
    for (int i = 0; i < 2; ++i) {
      d->qpos[qa[static_cast<size_t>(i)]] = q[i];
      d->qvel[va[static_cast<size_t>(i)]] = qd[i];
    }
    mj_forward(m, d);
    mj_fullM(m, M_mj.data(), d->qM);
    model.mass(model.parameters(), q, *md, M);
    model.coriolis(model.parameters(), q, qd, *md, C);
    Eigen::Matrix2d M_arm;
    Eigen::Vector2d h_arm;
    for (int i = 0; i < 2; ++i) {
      h_arm[i] = d->qfrc_bias[va[static_cast<size_t>(i)]];
      for (int j = 0; j < 2; ++j)
        M_arm(i, j) = M_mj(va[static_cast<size_t>(i)], va[static_cast<size_t>(j)]);
    }
    // relative to the norm of the quantity (M >= 1/12 in norm; C qd scaled by |M| |qd|^2)
    err_M = std::max(err_M, (M_arm - M).cwiseAbs().maxCoeff() / M.cwiseAbs().maxCoeff());
    err_h = std::max(err_h, (h_arm - C * qd).cwiseAbs().maxCoeff() /
                                (M.cwiseAbs().maxCoeff() * qd.squaredNorm()));
    const Eigen::Vector2d tip = table.tip(q);
    err_x = std::max(err_x, std::max(std::abs(d->geom_xpos[3 * tool] - tip.x()),
                                     std::abs(d->geom_xpos[3 * tool + 1] - tip.y())));
    EXPECT_NEAR(d->geom_xpos[3 * tool + 2], 0.0, 1e-15);
  }
  std::cout << "[ info ] " << (bilateral ? "two_link_bilateral.xml" : "two_link.xml")
            << " vs TwoLinkModel over 100 states: max relative error M " << err_M << ", C qd "
            << err_h << "; tool position " << err_x << " m\n";
  EXPECT_LT(err_M, 1e-10);
  EXPECT_LT(err_h, 1e-10);
  EXPECT_LT(err_x, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Models, TwoLinkAgainstModel, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "bilateral" : "unilateral"; });

TEST(TwoLinkModelFile, NoDampingArmatureOrLimits) {
  MujocoPlant plant(twoLinkOptions(false));
  const mjModel* m = plant.model();
  for (int j = 0; j < m->njnt; ++j) {
    EXPECT_EQ(m->dof_damping[m->jnt_dofadr[j]], 0.0);
    EXPECT_EQ(m->dof_armature[m->jnt_dofadr[j]], 0.0);
    EXPECT_EQ(m->dof_frictionloss[m->jnt_dofadr[j]], 0.0);
    EXPECT_FALSE(m->jnt_limited[j]);
  }
  // the explicit inertias, not the geoms'
  const int b2 = mj_name2id(m, mjOBJ_BODY, "link2");
  EXPECT_EQ(m->body_mass[b2], 1.0);
  EXPECT_NEAR(m->body_inertia[3 * b2 + 2], 1.0 / 12.0, 1e-16);
}

}  // namespace
}  // namespace apfc::mujoco_test
