// MujocoPlant's configuration errors and run-time contract: load errors name the file and carry
// MuJoCo's message, invalid options list every key, the timestep must divide the control period,
// motors and qfrc_applied apply the same torque, multipliers() leaves the trajectory unchanged, and
// a static push tau = J^T lambda_d shows the sign convention (lambda_1 = lambda_d > 0 pressing into
// the table) on both the unilateral and the bilateral model.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "apfc/constraint/worktable.hpp"
#include "mujoco_test_support.hpp"

namespace apfc::mujoco_test {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("apfc_mujoco_" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string errorOf(const MujocoPlantOptions& o) {
  try {
    MujocoPlant plant(o);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(MujocoPlantConfig, LoadErrorNamesTheFileAndMuJoCosMessage) {
  MujocoPlantOptions o;
  o.model = "/nonexistent/arm.xml";
  const std::string e = errorOf(o);
  EXPECT_NE(e.find("/nonexistent/arm.xml"), std::string::npos) << e;
  EXPECT_NE(e.find("MuJoCo cannot load the model"), std::string::npos) << e;

  o.model = writeTemp("broken.xml",
                      "<mujoco><worldbody><body name='a'><joint type='hinj'/>"
                      "</body></worldbody></mujoco>");
  const std::string e2 = errorOf(o);
  EXPECT_NE(e2.find(o.model), std::string::npos) << e2;
  EXPECT_NE(e2.find("hinj"), std::string::npos) << e2;  // MuJoCo's own message
  EXPECT_EQ(e2.find('\n'), std::string::npos) << "folded into one line: " << e2;
}

TEST(MujocoPlantConfig, InvalidOptionsAreAllListedByKey) {
  MujocoPlantOptions o = twoLinkOptions(false);
  o.timestep = -1.0;
  o.condim = 2;
  o.solimp = std::array<double, 5>{0.99, 0.9, 0.001, 0.5, 2.0};
  o.bilateral_tolerance = 0.0;
  const std::string e = errorOf(o);
  EXPECT_EQ(e.find('\n'), std::string::npos) << "one line: " << e;
  for (const char* key :
       {"mujoco.timestep", "mujoco.condim", "mujoco.solimp", "mujoco.bilateral_tolerance"})
    EXPECT_NE(e.find(key), std::string::npos) << key << " in: " << e;
}

TEST(MujocoPlantConfig, NamesThatDoNotExist) {
  MujocoPlantOptions o = twoLinkOptions(false);
  o.joints = {"q1", "elbow"};
  EXPECT_NE(errorOf(o).find("no joint named 'elbow'"), std::string::npos);
  o = twoLinkOptions(false);
  o.tool_geom = "pen";
  EXPECT_NE(errorOf(o).find("no geom named 'pen'"), std::string::npos);
  o = twoLinkOptions(true);
  o.equality = "floor";
  EXPECT_NE(errorOf(o).find("no equality constraint named 'floor'"), std::string::npos);
}

TEST(MujocoPlantConfig, MotorsMustBePlainAndUnlimited) {
  const std::string arm =
      "<mujoco><compiler inertiafromgeom='false'/><worldbody><geom name='table' type='box' "
      "pos='1 1 0' size='1 0.1 0.1'/><body name='l'><joint name='j' axis='0 0 1'/><inertial "
      "pos='0.5 0 0' mass='1' diaginertia='0.1 0.1 0.1'/><geom name='tool' type='sphere' "
      "pos='1 0 0' size='0.01'/></body></worldbody>";
  MujocoPlantOptions o;
  o.joints = {"j"};
  o.model = writeTemp("nomotor.xml", arm + "</mujoco>");
  EXPECT_NE(errorOf(o).find("joint 'j' has no motor"), std::string::npos) << errorOf(o);
  o.actuation = MujocoPlantOptions::Actuation::Applied;
  EXPECT_EQ(errorOf(o), "");  // qfrc_applied needs no motor
  o.actuation = MujocoPlantOptions::Actuation::Motors;
  o.model = writeTemp("limited.xml", arm +
                                         "<actuator><motor name='m' joint='j' ctrllimited='true' "
                                         "ctrlrange='-1 1'/></actuator></mujoco>");
  EXPECT_NE(errorOf(o).find("limits its control or force"), std::string::npos) << errorOf(o);
}

TEST(MujocoPlantConfig, DefaultJointsAreTheMotorDrivenOnes) {
  MujocoPlant plant(twoLinkOptions(true));
  EXPECT_EQ(plant.nq(), 2);  // q1, q2; the follower's slide joints have no motor
  EXPECT_EQ(plant.model()->nq, 4);
  EXPECT_EQ(plant.qposAddress(), (std::vector<int>{0, 1}));
  EXPECT_TRUE(plant.bilateral());
}

TEST(MujocoPlantConfig, TimestepMustDivideTheControlPeriod) {
  MujocoPlantOptions o = twoLinkOptions(false);
  o.timestep = 2e-4;
  MujocoPlant plant(o);
  EXPECT_EQ(plant.stepsPerPeriod(1e-3), 5);
  EXPECT_THROW(plant.stepsPerPeriod(1.1e-3), std::invalid_argument);
  try {
    plant.stepsPerPeriod(1.1e-3);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not a multiple of the MuJoCo timestep"),
              std::string::npos);
  }
  // at run time: a Status and the reason
  const Eigen::Vector2d tau(0.0, 0.0);
  EXPECT_EQ(plant.advance(1.1e-3, tau), Status::StepTooSmall);
  EXPECT_NE(std::string(plant.lastError()).find("not a multiple"), std::string::npos);
  EXPECT_EQ(plant.advance(1e-3, tau), Status::Ok);
  EXPECT_EQ(plant.steps(), 5);
  EXPECT_STREQ(plant.lastError(), "");
}

// A bounded torque sequence, the same for every plant.
Eigen::Vector2d torque(double t) { return {2.0 + std::sin(3.0 * t), std::cos(2.0 * t) - 0.5}; }

TEST(MujocoPlantRun, MotorsAndQfrcAppliedGiveTheSameTrajectory) {
  MujocoPlantOptions o = twoLinkOptions(false);
  MujocoPlant motors(o);
  o.actuation = MujocoPlantOptions::Actuation::Applied;
  MujocoPlant applied(o);
  const Vector q0 = Eigen::Vector2d(0.1, -0.2), qd0 = Vector::Zero(2);
  ASSERT_EQ(motors.reset(0.0, q0, qd0), Status::Ok);
  ASSERT_EQ(applied.reset(0.0, q0, qd0), Status::Ok);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector2d tau = torque(1e-3 * k);
    ASSERT_EQ(motors.advance(1e-3, tau), Status::Ok) << motors.lastError();
    ASSERT_EQ(applied.advance(1e-3, tau), Status::Ok) << applied.lastError();
  }
  EXPECT_EQ(motors.q(), applied.q());
  EXPECT_EQ(motors.qd(), applied.qd());
}

TEST(MujocoPlantRun, MultipliersLeaveTheTrajectoryUnchanged) {
  for (bool bilateral : {false, true}) {
    MujocoPlant a(twoLinkOptions(bilateral)), b(twoLinkOptions(bilateral));
    const Vector q0 = Eigen::Vector2d(0.1, -0.2), qd0 = Vector::Zero(2);
    ASSERT_EQ(a.reset(0.0, q0, qd0), Status::Ok);
    ASSERT_EQ(b.reset(0.0, q0, qd0), Status::Ok);
    Vector lambda(1);
    for (int k = 0; k < 500; ++k) {
      const Eigen::Vector2d tau = torque(1e-3 * k);
      ASSERT_EQ(a.multipliers(tau, lambda), Status::Ok);
      ASSERT_EQ(a.advance(1e-3, tau), Status::Ok) << a.lastError();
      ASSERT_EQ(b.advance(1e-3, tau), Status::Ok) << b.lastError();
    }
    EXPECT_EQ(a.q(), b.q()) << "bilateral " << bilateral;
    EXPECT_EQ(a.qd(), b.qd()) << "bilateral " << bilateral;
  }
}

// Holds tau = J^T lambda_d at q0 on the table for 0.3 s: the tool stays, lambda_1 -> lambda_d.
double staticPush(MujocoPlant& plant, double lambda_d, double* drift) {
  const PlanarWorktable table({1.0, 1.0}, 0.0);
  auto cd = table.createData();
  const Vector q0 = Eigen::Vector2d(0.1, -0.2), qd0 = Vector::Zero(2);
  Eigen::MatrixXd J(1, 2);
  table.jacobian(q0, *cd, J);
  const Vector tau = J.transpose() * lambda_d;
  EXPECT_EQ(plant.reset(0.0, q0, qd0), Status::Ok);
  for (int k = 0; k < 300; ++k)
    if (plant.advance(1e-3, tau) != Status::Ok) return NAN;
  Vector lambda(1);
  EXPECT_EQ(plant.multipliers(tau, lambda), Status::Ok);
  *drift = (plant.q() - q0).cwiseAbs().maxCoeff();
  return lambda[0];
}

TEST(MujocoPlantRun, StaticPushShowsThePapersSign) {
  double drift = 0.0;
  // unilateral: the arm presses into the table on its +y side (lambda_d = 6 of eq. 62). The
  // contact closes over the first steps; meanwhile J^T lambda_d also accelerates the tool along the
  // frictionless table, which then slides slowly (0.1 mm in 0.3 s): the force is 6 N to 1e-4.
  MujocoPlant uni(twoLinkOptions(false));
  EXPECT_NEAR(staticPush(uni, 6.0, &drift), 6.0, 6e-4);
  EXPECT_LT(drift, 3e-4);
  EXPECT_GT(uni.penetration(), 0.0);
  EXPECT_LT(uni.penetration(), 2e-4);  // compliant contact: ~0.1 mm at 6 N (solref 0.02)
  // bilateral: the same, and it also pulls (lambda_d < 0), which a table cannot
  MujocoPlant bi(twoLinkOptions(true));
  EXPECT_NEAR(staticPush(bi, 6.0, &drift), 6.0, 1e-6);
  EXPECT_LT(drift, 1e-6);
  EXPECT_NEAR(staticPush(bi, -6.0, &drift), -6.0, 1e-6);
  EXPECT_LT(drift, 1e-6);
}

TEST(MujocoPlantRun, PullingOffTheTableIsAContactLoss) {
  MujocoPlantOptions o = twoLinkOptions(false);
  o.contact_loss_timeout = 0.1;
  MujocoPlant uni(o);
  double drift = 0.0;
  EXPECT_TRUE(std::isnan(staticPush(uni, -6.0, &drift)));
  EXPECT_NE(std::string(uni.lastError()).find("no contact between the tool and the table"),
            std::string::npos)
      << uni.lastError();
}

TEST(MujocoPlantRun, ConstraintResidualIsThatOfTheGivenConstraint) {
  const PlanarWorktable table({1.0, 1.0}, 0.0);
  MujocoPlant with(twoLinkOptions(false), &table), without(twoLinkOptions(false));
  const Vector q0 = Eigen::Vector2d(0.3, 0.1), qd0 = Vector::Zero(2);
  ASSERT_EQ(with.reset(0.0, q0, qd0), Status::Ok);
  ASSERT_EQ(without.reset(0.0, q0, qd0), Status::Ok);
  EXPECT_NEAR(with.constraintResidual(), std::abs(std::sin(0.3) + std::sin(0.4)), 1e-15);
  EXPECT_EQ(without.constraintResidual(), 0.0);
}

TEST(MujocoPlantRun, BilateralResetRefusesAToolOffThePlane) {
  MujocoPlant bi(twoLinkOptions(true));
  EXPECT_EQ(bi.reset(0.0, Eigen::Vector2d(0.3, 0.1), Vector::Zero(2)), Status::ProjectionFailed);
  EXPECT_NE(std::string(bi.lastError()).find("off the plane"), std::string::npos);
  // the same state on a plane moved to its height is fine
  MujocoPlantOptions o = twoLinkOptions(true);
  o.table_shift = Eigen::Vector3d(0.0, std::sin(0.3) + std::sin(0.4), 0.0);
  MujocoPlant moved(o);
  EXPECT_EQ(moved.reset(0.0, Eigen::Vector2d(0.3, 0.1), Vector::Zero(2)), Status::Ok)
      << moved.lastError();
}

}  // namespace
}  // namespace apfc::mujoco_test
