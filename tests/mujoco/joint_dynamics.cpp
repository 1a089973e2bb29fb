// The MuJoCo plant's joint dynamics (MujocoPlantOptions::joint_dynamics, armature; the scenario
// keys mujoco.joint_dynamics and mujoco.armature): the URDF's <dynamics damping friction> become
// dof_damping and dof_frictionloss by joint name, the armature enters M(q) and MuJoCo's qpos0
// constants, names that do not match and bad values are one-line errors, MuJoCo's dry friction
// holds a joint against a torque below its level, and models/iiwa14_joint_friction.urdf is
// models/iiwa14.urdf with the Coulomb levels and nothing else changed.
#include "apfc/urdf/joint_dynamics.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "apfc/scenario/scenario.hpp"
#include "apfc/urdf/urdf_loader.hpp"
#include "mujoco_test_support.hpp"

namespace apfc::mujoco_test {
namespace {

const char* kJoints[7] = {"iiwa_joint_1", "iiwa_joint_2", "iiwa_joint_3", "iiwa_joint_4",
                          "iiwa_joint_5", "iiwa_joint_6", "iiwa_joint_7"};

MujocoPlantOptions iiwa() {
  MujocoPlantOptions o;
  o.model = modelPath("iiwa14_table.xml");
  o.contact_loss_timeout = std::numeric_limits<double>::infinity();  // the arm starts upright
  return o;
}

// the numbers: damping 0.5, frictionloss 0.1 / 0.02, armature 0.01 / 0.002 (joints 1-4 / 5-7)
MujocoPlantOptions iiwaWithJointDynamics() {
  MujocoPlantOptions o = iiwa();
  for (int k = 6; k >= 0; --k)  // reversed: matched by name, not position
    o.joint_dynamics.push_back({kJoints[k], 0.5 + 0.1 * k, k < 4 ? 0.1 : 0.02});
  for (int k = 0; k < 7; ++k) o.armature.push_back(k < 4 ? 0.01 : 0.002);
  return o;
}

std::string constructionError(const MujocoPlantOptions& o) {
  try {
    MujocoPlant p(o);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(MujocoJointDynamics, UrdfTermsAndArmatureReachMujocosModel) {
  MujocoPlant base(iiwa());
  MujocoPlant plant(iiwaWithJointDynamics());
  const mjModel* a = base.model();
  const mjModel* m = plant.model();
  for (int k = 0; k < 7; ++k) {
    const int v = plant.dofAddress()[static_cast<size_t>(k)];
    EXPECT_EQ(a->dof_damping[v], 0.5);  // the MJCF's own
    EXPECT_EQ(a->dof_frictionloss[v], 0.0);
    EXPECT_EQ(a->dof_armature[v], 0.0);
    EXPECT_DOUBLE_EQ(m->dof_damping[v], 0.5 + 0.1 * k);
    EXPECT_EQ(m->dof_frictionloss[v], k < 4 ? 0.1 : 0.02);
    EXPECT_EQ(m->dof_armature[v], k < 4 ? 0.01 : 0.002);
  }
  // M(q) gains exactly diag(armature), at any state; the qpos0 constants are recomputed
  mjData* da = base.data();
  mjData* dm = plant.data();
  const double q[7] = {0.3, 0.7, -0.2, -1.3, 0.4, 1.1, -0.5};
  for (int k = 0; k < 7; ++k) da->qpos[k] = dm->qpos[k] = q[k];
  mj_forward(a, da);
  mj_forward(m, dm);
  std::vector<double> Ma(49), Mm(49);
  mj_fullM(a, Ma.data(), da->qM);
  mj_fullM(m, Mm.data(), dm->qM);
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 7; ++c)
      EXPECT_NEAR(Mm[7 * r + c] - Ma[7 * r + c], r == c ? m->dof_armature[r] : 0.0, 1e-12);
  EXPECT_LT(m->dof_invweight0[6], 0.9 * a->dof_invweight0[6]);  // the wrist's weight drops
}

TEST(MujocoJointDynamics, NamesMustMatchBothWays) {
  MujocoPlantOptions o = iiwaWithJointDynamics();
  o.joint_dynamics[2].joint = "lbr_joint_5";
  std::string e = constructionError(o);
  EXPECT_NE(e.find("joint_dynamics: 'lbr_joint_5' is not a controlled joint of the model"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("iiwa_joint_1, iiwa_joint_2"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;

  o = iiwaWithJointDynamics();
  o.joint_dynamics.pop_back();  // iiwa_joint_1 (entered last)
  e = constructionError(o);
  EXPECT_NE(e.find("joint_dynamics: the controlled joint 'iiwa_joint_1' has no entry"),
            std::string::npos)
      << e;

  o = iiwaWithJointDynamics();
  o.armature.pop_back();
  e = constructionError(o);
  EXPECT_NE(e.find("armature: expected 7 entries"), std::string::npos) << e;
}

TEST(MujocoJointDynamics, BadValuesAreViolations) {
  MujocoPlantOptions o = iiwaWithJointDynamics();
  o.joint_dynamics[0].damping = -1.0;
  o.joint_dynamics[1].frictionloss = std::numeric_limits<double>::quiet_NaN();
  o.joint_dynamics[3].joint = o.joint_dynamics[4].joint;
  o.armature[5] = -0.01;
  const auto v = o.violations();
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0], "joint_dynamics: expected damping >= 0 for 'iiwa_joint_7', got -1");
  EXPECT_EQ(v[1].rfind("joint_dynamics: expected frictionloss >= 0 for 'iiwa_joint_6'", 0), 0u);
  EXPECT_EQ(v[2], "joint_dynamics: joint 'iiwa_joint_3' is given twice");
  EXPECT_EQ(v[3], "armature: expected entries >= 0, got -0.01 (joint 6)");
}

// Joint 1's axis is vertical: gravity does not act on it. Held by the others' gravity torques,
// it is pushed with 0.05 N m for 50 ms: frictionloss 0.1 N m holds it, without it it turns.
double jointOneRateUnderPush(bool frictionloss) {
  MujocoPlantOptions o = iiwaWithJointDynamics();
  if (!frictionloss)
    for (auto& jd : o.joint_dynamics) jd.frictionloss = 0.0;
  MujocoPlant plant(o);
  Vector q0(7);
  q0 << 0.0, 0.7, 0.0, -1.3, 0.0, 1.1, 0.0;
  EXPECT_EQ(plant.reset(0.0, q0, Vector::Zero(7)), Status::Ok);
  mjData* d = plant.data();
  mj_forward(plant.model(), d);
  Vector tau(7);
  for (int k = 0; k < 7; ++k) tau[k] = d->qfrc_bias[plant.dofAddress()[static_cast<size_t>(k)]];
  tau[0] += 0.05;
  for (int s = 0; s < 50; ++s) EXPECT_EQ(plant.advance(1e-3, tau), Status::Ok) << plant.lastError();
  return plant.qd()[0];
}

TEST(MujocoJointDynamics, DryFrictionHoldsAJointBelowItsLevel) {
  const double held = jointOneRateUnderPush(true);
  const double free = jointOneRateUnderPush(false);
  std::cout << "[ info ] joint 1 pushed with 0.05 N m for 50 ms: qd1 " << held
            << " rad/s with frictionloss 0.1 N m, " << free << " rad/s without\n";
  // measured: 4.7e-4 and 4.0e-3 rad/s. Without friction 0.05 N m / (M_11 + ia_1) * 50 ms, less
  // the damping (M_11 about 0.6 kg m^2 here). MuJoCo's dry friction is a soft constraint
  // (solreffriction, default timeconst 0.02 s): below its level the joint creeps at about a tenth
  // of the frictionless rate instead of sticking.
  EXPECT_GT(free, 0.002);
  EXPECT_LT(std::abs(held), 0.25 * free);
}

TEST(MujocoJointDynamics, FrictionUrdfIsTheIiwaWithCoulombLevels) {
  const auto plain = urdf::loadChainFromUrdf(modelPath("iiwa14.urdf"), "base", "iiwa_link_ee");
  const auto fric =
      urdf::loadChainFromUrdf(modelPath("iiwa14_joint_friction.urdf"), "base", "iiwa_link_ee");
  ASSERT_EQ(plain.nq(), 7);
  ASSERT_EQ(fric.nq(), 7);
  for (int k = 0; k < 7; ++k) {
    const rbd::Joint& a = plain.joint(k);
    const rbd::Joint& b = fric.joint(k);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(b.name, kJoints[k]);
    EXPECT_EQ(a.damping, b.damping);
    EXPECT_EQ(a.effort, b.effort);
    EXPECT_EQ(a.friction, 0.0);
    EXPECT_EQ(b.friction, k < 4 ? 0.1 : 0.02);
  }
  // the same dynamics: the full inertial parameters of every link
  const Vector pa = plain.inertialParameters(), pb = fric.inertialParameters();
  ASSERT_EQ(pa.size(), pb.size());
  EXPECT_EQ((pa - pb).cwiseAbs().maxCoeff(), 0.0);
}

std::string scenarioPath(const std::string& name) {
  return std::string(APFC_SOURCE_DIR) + "/scenarios/" + name;
}

std::string loadError(const std::string& name, const std::vector<std::string>& overrides) {
  try {
    loadScenario(scenarioPath(name), overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(MujocoJointDynamics, ScenarioKeysFillThePlantsOptions) {
  const auto sc =
      loadScenario(scenarioPath("iiwa14_table_mujoco.yaml"),
                   {"robot.urdf=../models/iiwa14_joint_friction.urdf", "mujoco.joint_dynamics=urdf",
                    "mujoco.armature=[0.01, 0.01, 0.01, 0.01, 0.002, 0.002, 0.002]"});
  ASSERT_TRUE(sc->mujoco);
  const auto& jd = sc->mujoco->joint_dynamics;
  ASSERT_EQ(jd.size(), 7u);
  for (int k = 0; k < 7; ++k) {
    EXPECT_EQ(jd[static_cast<size_t>(k)].joint, kJoints[k]);
    EXPECT_EQ(jd[static_cast<size_t>(k)].damping, 0.5);
    EXPECT_EQ(jd[static_cast<size_t>(k)].frictionloss, k < 4 ? 0.1 : 0.02);
    EXPECT_EQ(sc->mujoco->armature[static_cast<size_t>(k)], k < 4 ? 0.01 : 0.002);
  }
  // the default keeps the MJCF's values; a scalar armature goes to every joint
  const auto sd = loadScenario(scenarioPath("iiwa14_table_mujoco.yaml"), {"mujoco.armature=0.003"});
  EXPECT_TRUE(sd->mujoco->joint_dynamics.empty());
  ASSERT_EQ(sd->mujoco->armature.size(), 7u);
  EXPECT_EQ(sd->mujoco->armature[6], 0.003);
}

TEST(MujocoJointDynamics, ScenarioErrorsAreOneLine) {
  const auto oneLine = [](const std::string& e, const std::string& what) {
    EXPECT_NE(e.find(what), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  };
  // the two-link arm has no URDF
  oneLine(loadError("paper_2link_mujoco.yaml", {"mujoco.joint_dynamics=urdf"}),
          "mujoco.joint_dynamics: urdf needs robot.type urdf");
  oneLine(loadError("iiwa14_table_mujoco.yaml", {"mujoco.joint_dynamics=sdf"}),
          "mujoco.joint_dynamics:");
  oneLine(loadError("iiwa14_table_mujoco.yaml", {"mujoco.armature=[0.01, 0.01]"}),
          "mujoco.armature:");
  oneLine(loadError("iiwa14_table_mujoco.yaml", {"mujoco.armature=-0.01"}),
          "mujoco.armature: expected entries >= 0, got -0.01 (joint 1)");
  // a URDF whose joint 5 is named otherwise than MuJoCo's
  std::ifstream in(modelPath("iiwa14_joint_friction.urdf"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (size_t at = text.find("iiwa_joint_5"); at != std::string::npos;
       at = text.find("iiwa_joint_5", at))
    text.replace(at, 12, "lbr_joint_5");
  const auto renamed = std::filesystem::temp_directory_path() / "apfc_mjdyn_renamed.urdf";
  std::ofstream(renamed) << text;
  const std::string e = loadError("iiwa14_table_mujoco.yaml",
                                  {"robot.urdf=" + renamed.string(), "mujoco.joint_dynamics=urdf"});
  std::filesystem::remove(renamed);
  oneLine(e, "iiwa14_table_mujoco.yaml:");
  oneLine(e, "mujoco.joint_dynamics: MujocoPlant: ");
  oneLine(e,
          "joint_dynamics: 'lbr_joint_5' is not a controlled joint of the model (those are: "
          "iiwa_joint_1, ");
}

}  // namespace
}  // namespace apfc::mujoco_test
