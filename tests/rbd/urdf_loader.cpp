// URDF loading: the shipped models load as expected, fixed joints merge, and each kind of bad input
// fails with a message naming the file, the element and what was expected.
#include "apfc/urdf/urdf_loader.hpp"

#include <gtest/gtest.h>

#include "apfc/model/rbd/kinematics.hpp"
#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

TEST(UrdfLoader, Iiwa14) {
  const Chain chain = urdf::loadChainFromUrdf(modelPath("iiwa14.urdf"));
  ASSERT_EQ(chain.nq(), 7);
  EXPECT_EQ(chain.baseName(), "base");
  EXPECT_EQ(chain.tipName(), "iiwa_link_ee");
  EXPECT_EQ(chain.joint(0).name, "iiwa_joint_1");
  EXPECT_EQ(chain.joint(6).name, "iiwa_joint_7");
  EXPECT_EQ(chain.body(0).name, "iiwa_link_1");
  EXPECT_DOUBLE_EQ(chain.body(1).mass, 6.35);
  EXPECT_DOUBLE_EQ(chain.joint(0).effort, 320.0);
  EXPECT_DOUBLE_EQ(chain.joint(3).upper, 2.09439510239);
  EXPECT_DOUBLE_EQ(chain.joint(4).damping, 0.5);
  // the fixed ee joint becomes the tip offset; link_0 is welded to the ground
  EXPECT_LT((chain.tipOffset().p - Eigen::Vector3d(0, 0, 0.045)).norm(), 1e-15);
  // at q = 0 the arm stands upright: tip height is the sum of the z offsets
  ChainData data(chain);
  const Pose& tip = forwardKinematics(chain, data, Eigen::VectorXd::Zero(7));
  EXPECT_NEAR(tip.p.z(), 0.1575 + 0.2025 + 0.2045 + 0.2155 + 0.1845 + 0.2155 + 0.081 + 0.045,
              1e-12);
  EXPECT_NEAR(tip.p.head<2>().norm(), 0.0, 1e-12);
}

TEST(UrdfLoader, Planar3) {
  const Chain chain = urdf::loadChainFromUrdf(modelPath("planar3.urdf"));
  ASSERT_EQ(chain.nq(), 3);
  EXPECT_EQ(chain.tipName(), "tool");
  EXPECT_TRUE(std::isinf(chain.joint(0).lower));  // continuous
  ChainData data(chain);
  const Eigen::Vector3d q(0.3, -0.5, 0.9);
  const Pose& tip = forwardKinematics(chain, data, q);
  const double x = 1.0 * std::cos(0.3) + 0.8 * std::cos(-0.2) + 0.6 * std::cos(0.7);
  const double y = 1.0 * std::sin(0.3) + 0.8 * std::sin(-0.2) + 0.6 * std::sin(0.7);
  EXPECT_LT((tip.p - Eigen::Vector3d(x, y, 0.0)).norm(), 1e-14);
  EXPECT_NEAR(chain.body(2).com.x(), 0.3, 1e-15);
  EXPECT_NEAR(chain.body(2).inertia(2, 2), 0.6 * 0.36 / 12.0, 1e-15);
}

TEST(UrdfLoader, MixedChainMergesWeldedLinks) {
  const std::string file = writeTempFile("mixed_loader.urdf", kMixedUrdf);
  const Chain chain = urdf::loadChainFromUrdf(file);
  ASSERT_EQ(chain.nq(), 4);
  EXPECT_EQ(chain.joint(1).type, JointType::Prismatic);
  EXPECT_NEAR(chain.joint(0).axis.norm(), 1.0, 1e-15);
  // l2b merges into l2, l3_side into l3; the pedestal is welded to the ground
  EXPECT_NEAR(chain.body(1).mass, 1.8 + 0.7, 1e-15);
  EXPECT_NEAR(chain.body(2).mass, 1.2 + 0.4, 1e-15);
  EXPECT_EQ(chain.tipName(), "tool");
  // the same chain when base and tip are named
  const Chain named = urdf::loadChainFromUrdf(file, "world", "tool");
  EXPECT_EQ((named.inertialParameters() - chain.inertialParameters()).norm(), 0.0);
  // a sub-chain: from l1 to l4 leaves joint j1 out and l4 is the tip link
  const Chain sub = urdf::loadChainFromUrdf(file, "l1", "l4");
  EXPECT_EQ(sub.nq(), 3);
  EXPECT_EQ(sub.joint(0).name, "j2");
}

TEST(UrdfLoader, TipOffsetIsAppended) {
  Pose offset;
  offset.p = Eigen::Vector3d(0.0, 0.0, 0.1);
  const Chain chain = urdf::loadChainFromUrdf(modelPath("iiwa14.urdf"), "", "", offset);
  EXPECT_LT((chain.tipOffset().p - Eigen::Vector3d(0, 0, 0.145)).norm(), 1e-15);
}

// A small robot with a configurable second link and joint, for the error cases.
std::string twoLink(const std::string& joint2_type, const std::string& link2_inertial,
                    const std::string& extra = "") {
  return R"(<?xml version="1.0"?>
<robot name="bad">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="l1"><inertial><mass value="1"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="j2" type=")" +
         joint2_type + R"("><parent link="l1"/><child link="l2"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="l2">)" +
         link2_inertial + R"(</link>
)" + extra +
         "</robot>\n";
}

// An <inertial> element with the given mass and inertia tensor entries.
std::string inertial(const std::string& mass, const std::string& ixx, const std::string& ixy,
                     const std::string& iyy, const std::string& izz) {
  return "<inertial><mass value=\"" + mass + "\"/><inertia ixx=\"" + ixx + "\" ixy=\"" + ixy +
         "\" ixz=\"0\" iyy=\"" + iyy + "\" iyz=\"0\" izz=\"" + izz + "\"/></inertial>";
}

const std::string kGoodInertial = inertial("1", "0.1", "0", "0.1", "0.1");

// Loads contents from a temp file and returns the error message ("" when it loads).
std::string loadError(const std::string& name, const std::string& contents,
                      const std::string& base = "", const std::string& tip = "") {
  const std::string file = writeTempFile(name, contents);
  try {
    urdf::loadChainFromUrdf(file, base, tip);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// The message starts with "<file>: " and contains each of parts.
void expectMessage(const std::string& message, const std::string& name,
                   const std::vector<std::string>& parts) {
  ASSERT_FALSE(message.empty()) << name << " loaded without error";
  EXPECT_NE(message.find(name + ": "), std::string::npos) << message;
  for (const std::string& part : parts) {
    EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
  }
}

TEST(UrdfLoaderErrors, GoodReferenceLoads) {
  EXPECT_EQ(loadError("good.urdf", twoLink("revolute", kGoodInertial)), "");
}

TEST(UrdfLoaderErrors, MissingFile) {
  try {
    urdf::loadChainFromUrdf("/nonexistent/robot.urdf");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf: file: cannot be opened"),
              std::string::npos);
  }
}

TEST(UrdfLoaderErrors, NotParseable) {
  expectMessage(loadError("garbage.urdf", "<robot name='x'><link name="), "garbage.urdf",
                {"robot: not a parseable URDF"});
}

TEST(UrdfLoaderErrors, MissingBaseAndTipLinks) {
  const std::string good = twoLink("revolute", kGoodInertial);
  expectMessage(loadError("nobase.urdf", good, "nope", ""), "nobase.urdf",
                {"link 'nope'", "no such link"});
  expectMessage(loadError("notip.urdf", good, "", "nope"), "notip.urdf",
                {"link 'nope'", "no such link"});
  // a tip that is not below the base
  expectMessage(loadError("above.urdf", good, "l1", "base"), "above.urdf",
                {"link 'base'", "not below the base link 'l1'"});
}

TEST(UrdfLoaderErrors, BranchingWithoutTip) {
  const std::string branch = R"(<joint name="j3" type="revolute"><parent link="l1"/>
    <child link="l3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
    </joint><link name="l3">)" +
                             kGoodInertial + "</link>\n";
  const std::string contents = twoLink("revolute", kGoodInertial, branch);
  expectMessage(loadError("branch.urdf", contents), "branch.urdf",
                {"link 'l1'", "not a serial chain", "l2", "l3", "give the tip link"});
  // with a tip it is a serial chain again
  EXPECT_EQ(loadError("branch_tip.urdf", contents, "", "l3"), "");
}

TEST(UrdfLoaderErrors, NonPositiveMass) {
  const std::string zero = inertial("0", "0.1", "0", "0.1", "0.1");
  const std::string negative = inertial("-2", "0.1", "0", "0.1", "0.1");
  expectMessage(loadError("zeromass.urdf", twoLink("revolute", zero)), "zeromass.urdf",
                {"link 'l2'", "mass must be positive"});
  expectMessage(loadError("negmass.urdf", twoLink("revolute", negative)), "negmass.urdf",
                {"link 'l2'", "mass must be positive", "-2"});
}

TEST(UrdfLoaderErrors, InertiaNotPhysical) {
  const std::string triangle = inertial("1", "0.1", "0", "0.1", "0.5");
  const std::string indefinite = inertial("1", "0.1", "0.2", "0.1", "0.1");
  const std::string zero = inertial("1", "0", "0", "0", "0");
  expectMessage(loadError("triangle.urdf", twoLink("revolute", triangle)), "triangle.urdf",
                {"link 'l2'", "triangle inequality"});
  expectMessage(loadError("indefinite.urdf", twoLink("revolute", indefinite)), "indefinite.urdf",
                {"link 'l2'", "positive definite"});
  expectMessage(loadError("zeroinertia.urdf", twoLink("revolute", zero)), "zeroinertia.urdf",
                {"link 'l2'", "positive definite"});
}

TEST(UrdfLoaderErrors, UnsupportedJointTypes) {
  expectMessage(loadError("floating.urdf", twoLink("floating", kGoodInertial)), "floating.urdf",
                {"joint 'j2'", "unsupported joint type 'floating'"});
  expectMessage(loadError("planar.urdf", twoLink("planar", kGoodInertial)), "planar.urdf",
                {"joint 'j2'", "unsupported joint type 'planar'"});
}

}  // namespace
}  // namespace apfc::rbd::test
