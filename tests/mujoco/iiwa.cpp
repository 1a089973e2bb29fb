// models/iiwa14_table.xml: its hand-written MJCF against MuJoCo's own import of models/iiwa14.urdf
// (the same numbers: mass matrix, bias forces and body poses at 100 seeded random states), and the
// plant on it: at the keyframe "touch" the tool is on scenarios/iiwa14_table.yaml's plane, a
// gravity-compensated push of F down gives lambda_1 = F, and a table moved 2 m down is refused as
// out of reach.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <iostream>
#include <random>

#include "mujoco_test_support.hpp"

namespace apfc::mujoco_test {
namespace {

MujocoPlantOptions iiwaOptions() {
  MujocoPlantOptions o;
  o.model = modelPath("iiwa14_table.xml");
  return o;
}

TEST(MujocoIiwa, MjcfHasTheUrdfsNumbers) {
  MujocoPlant plant(iiwaOptions());
  const mjModel* a = plant.model();
  mjData* da = plant.data();
  char error[1000] = "";
  mjModel* b = mj_loadXML(modelPath("iiwa14.urdf").c_str(), nullptr, error, sizeof(error));
  ASSERT_NE(b, nullptr) << error;
  mjData* db = mj_makeData(b);
  ASSERT_EQ(plant.nq(), 7);
  ASSERT_EQ(a->nv, b->nv);
  for (int j = 0; j < 7; ++j) {
    EXPECT_STREQ(mj_id2name(a, mjOBJ_JOINT, j), mj_id2name(b, mjOBJ_JOINT, j));
    EXPECT_EQ(a->dof_damping[j], b->dof_damping[j]);
    EXPECT_EQ(a->jnt_range[2 * j], b->jnt_range[2 * j]);
    EXPECT_EQ(a->jnt_range[2 * j + 1], b->jnt_range[2 * j + 1]);
  }
  for (int k = 0; k < 3; ++k) EXPECT_EQ(a->opt.gravity[k], b->opt.gravity[k]);

  std::mt19937 gen(77u);
  std::uniform_real_distribution<double> angle(-2.0, 2.0), rate(-2.0, 2.0);
  double err_M = 0.0, err_h = 0.0, err_pose = 0.0;
  std::vector<double> Ma(49), Mb(49);
  for (int trial = 0; trial < 100; ++trial) {
    for (int j = 0; j < 7; ++j) {
      da->qpos[j] = db->qpos[j] = angle(gen);
      da->qvel[j] = db->qvel[j] = rate(gen);
    }
    mj_forward(a, da);
    mj_forward(b, db);
    mj_fullM(a, Ma.data(), da->qM);
    mj_fullM(b, Mb.data(), db->qM);
    // relative to the largest entry of each
    double e_M = 0.0, s_M = 0.0, e_h = 0.0, s_h = 0.0;
    for (int k = 0; k < 49; ++k) {
      e_M = std::max(e_M, std::abs(Ma[k] - Mb[k]));
      s_M = std::max(s_M, std::abs(Mb[k]));
    }
    for (int k = 0; k < 7; ++k) {
      e_h = std::max(e_h, std::abs(da->qfrc_bias[k] - db->qfrc_bias[k]));
      s_h = std::max(s_h, std::abs(db->qfrc_bias[k]));
    }
    err_M = std::max(err_M, e_M / s_M);
    err_h = std::max(err_h, e_h / s_h);
    for (int i = 1; i < b->nbody; ++i) {
      const int ia = mj_name2id(a, mjOBJ_BODY, mj_id2name(b, mjOBJ_BODY, i));
      ASSERT_GE(ia, 0);
      for (int k = 0; k < 3; ++k)
        err_pose = std::max(err_pose, std::abs(da->xpos[3 * ia + k] - db->xpos[3 * i + k]));
      for (int k = 0; k < 9; ++k)
        err_pose = std::max(err_pose, std::abs(da->xmat[9 * ia + k] - db->xmat[9 * i + k]));
    }
  }
  std::cout << "[ info ] iiwa14_table.xml vs MuJoCo's import of iiwa14.urdf over 100 states: max "
               "relative error M "
            << err_M << ", C qd + G " << err_h << "; body poses " << err_pose << "\n";
  EXPECT_LT(err_M, 1e-12);
  EXPECT_LT(err_h, 1e-12);
  EXPECT_LT(err_pose, 1e-12);
  mj_deleteData(db);
  mj_deleteModel(b);
}

TEST(MujocoIiwa, GravityCompensatedPushGivesTheForce) {
  MujocoPlant plant(iiwaOptions());
  const mjModel* m = plant.model();
  mjData* d = plant.data();
  EXPECT_TRUE(plant.reach().checked);
  const int key = mj_name2id(m, mjOBJ_KEY, "touch");
  ASSERT_GE(key, 0);
  Vector q0(7);
  for (int j = 0; j < 7; ++j) q0[j] = m->key_qpos[m->nq * key + j];
  ASSERT_EQ(plant.reset(0.0, q0, Vector::Zero(7)), Status::Ok);
  const int tool = mj_name2id(m, mjOBJ_GEOM, "tool");
  // the tool centre on scenarios/iiwa14_table.yaml's plane z = 0.30 m, at its circle's centre
  EXPECT_NEAR(d->geom_xpos[3 * tool], 0.55, 1e-12);
  EXPECT_NEAR(d->geom_xpos[3 * tool + 1], 0.0, 1e-12);
  EXPECT_NEAR(d->geom_xpos[3 * tool + 2], 0.30, 1e-12);
  const double F = 20.0;  // [N] down
  std::vector<double> jacp(3 * 7);
  Vector tau(7), lambda(1);
  for (int k = 0; k < 1000; ++k) {
    // tau = C qd + G + J_tool^T (0, 0, -F) at the current state (MuJoCo's own bias and Jacobian)
    mj_forward(m, d);
    mj_jac(m, d, jacp.data(), nullptr, d->geom_xpos + 3 * tool, m->geom_bodyid[tool]);
    for (int j = 0; j < 7; ++j) tau[j] = d->qfrc_bias[j] - F * jacp[2 * 7 + j];
    ASSERT_EQ(plant.advance(1e-3, tau), Status::Ok) << plant.lastError();
  }
  ASSERT_EQ(plant.multipliers(tau, lambda), Status::Ok);
  std::cout << "[ info ] iiwa at 'touch', gravity compensated, 20 N down for 1 s: lambda_1 "
            << lambda[0] << " N, penetration " << plant.penetration() << " m, |q - q0| "
            << (plant.q() - q0).cwiseAbs().maxCoeff() << " rad\n";
  EXPECT_NEAR(lambda[0], F, 1e-3 * F);
  EXPECT_TRUE(plant.inContact());
  EXPECT_LT(plant.penetration(), 1e-3);
  EXPECT_LT((plant.q() - q0).cwiseAbs().maxCoeff(), 1e-2);
}

TEST(MujocoIiwa, TableBelowTheReachIsRefused) {
  MujocoPlantOptions o = iiwaOptions();
  o.table_shift = Eigen::Vector3d(0.0, 0.0, -2.0);
  try {
    MujocoPlant plant(o);
    FAIL() << "expected the plant to refuse a table 2 m below the arm";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("out of the tool's reach"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("iiwa_joint_1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace apfc::mujoco_test
