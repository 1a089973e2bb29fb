// robot.*: the two-link arm of the paper (eq. 60) or a serial chain from a URDF file.
#include <filesystem>

#include "apfc/model/two_link.hpp"
#include "component_readers.hpp"
#ifdef APFC_HAVE_URDF
#include "apfc/model/joint_friction_model.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/urdf/urdf_loader.hpp"
#endif

namespace apfc::scenario {

namespace {

std::unique_ptr<RobotModel> readTwoLink(const Reader& rd) {
  const Vector m = rd.vector("robot.masses", 2);
  const Vector l = rd.vector("robot.lengths", 2);
  const Vector lc = rd.vector("robot.com", 2);
  std::vector<std::pair<std::string, std::string>> bad;
  if (!(m.minCoeff() > 0.0)) bad.emplace_back("robot.masses", "expected masses > 0");
  if (!(l.minCoeff() > 0.0)) bad.emplace_back("robot.lengths", "expected lengths > 0");
  if (!(lc.minCoeff() >= 0.0)) bad.emplace_back("robot.com", "expected distances >= 0");
  if (!bad.empty()) rd.failAll(bad);
  TwoLinkParams tp;
  tp.m1 = m[0];
  tp.m2 = m[1];
  tp.l1 = l[0];
  tp.l2 = l[1];
  tp.lc1 = lc[0];
  tp.lc2 = lc[1];
  const YAML::Node inert = rd.node("robot.inertias");
  if (!inert.IsDefined() || (inert.IsScalar() && inert.Scalar() == "rod")) {
    tp.I1 = m[0] * l[0] * l[0] / 12.0;
    tp.I2 = m[1] * l[1] * l[1] / 12.0;
    rd.record("robot.inertias", "rod");
  } else {
    const Vector I = rd.toVector("robot.inertias", inert, 2);
    if (!(I.minCoeff() >= 0.0)) rd.fail("robot.inertias", "expected inertias >= 0");
    tp.I1 = I[0];
    tp.I2 = I[1];
  }
  // context-dependent defaults (the table states them): 0 and masses for the two-link arm
  tp.g = rd.has("robot.gravity") ? rd.number("robot.gravity") : 0.0;
  if (!rd.has("robot.gravity")) rd.record("robot.gravity", 0.0);
  const std::string par = rd.has("robot.parameterization")
                              ? rd.choice("robot.parameterization", {"masses", "base"})
                              : std::string("masses");
  rd.record("robot.parameterization", par);
  return std::make_unique<TwoLinkModel>(
      tp, par == "masses" ? TwoLinkParameterization::Masses : TwoLinkParameterization::Base);
}

}  // namespace

void readRobot(const Reader& rd, Scenario& sc, LoadState& ls) {
  const std::string robot_type = rd.choice("robot.type", {"two_link", "urdf"});
  if (robot_type == "two_link") {
    sc.model = readTwoLink(rd);
  } else {
#ifdef APFC_HAVE_URDF
    std::string urdf = rd.string("robot.urdf");
    if (urdf.empty()) rd.fail("robot.urdf", "missing required key (the URDF file)");
    const std::filesystem::path up(urdf);
    if (up.is_relative()) urdf = (std::filesystem::path(rd.file()).parent_path() / up).string();
    rbd::Pose tool;
    if (rd.has("robot.tip_offset")) tool.p = rd.vector("robot.tip_offset", 3);
    try {
      ls.chain = std::make_shared<const rbd::Chain>(urdf::loadChainFromUrdf(
          urdf, rd.string("robot.base", ""), rd.string("robot.tip", ""), tool));
    } catch (const std::exception& e) {
      rd.fail("robot.urdf", e.what());
    }
    Eigen::Vector3d g(0, 0, -9.81);
    if (rd.has("robot.gravity")) g = rd.vector("robot.gravity", 3);
    rd.record("robot.gravity", std::vector<double>{g[0], g[1], g[2]});
    rbd::ChainRobotModelOptions mo;
    const std::string par = rd.has("robot.parameterization")
                                ? rd.choice("robot.parameterization", {"full", "base"})
                                : std::string("base");
    rd.record("robot.parameterization", par);
    mo.parameterisation = par == "full" ? rbd::Parameterisation::Full : rbd::Parameterisation::Base;
    mo.friction = rd.boolean("robot.friction");
    if (rd.boolean("robot.joint_dynamics")) {
      // friction and armature per joint, in the plant and the controller's model
      if (mo.friction)
        rd.fail("robot.joint_dynamics", "expected robot.friction false (the terms come once)");
      const int n = ls.chain->nq();
      Vector armature = Vector::Zero(n);
      if (rd.has("robot.armature")) {
        const YAML::Node a = rd.node("robot.armature");
        armature = a.IsScalar() ? Vector::Constant(n, rd.toNumber("robot.armature", a))
                                : rd.vector("robot.armature", n);
        if (!(armature.array() >= 0.0).all()) rd.fail("robot.armature", "expected entries >= 0");
        rd.recordVector("robot.armature", armature);
      }
      const double vs = rd.number("robot.coulomb_velocity");
      auto inner = std::make_shared<const rbd::ChainRobotModel>(ls.chain, g, mo);
      sc.model = std::make_unique<JointFrictionModel>(
          inner, jointFrictionFromChain(*ls.chain, armature, vs));
    } else {
      sc.model = std::make_unique<rbd::ChainRobotModel>(ls.chain, g, mo);
    }
#else
    rd.fail("robot.type", "this build has no URDF support (APFC_WITH_URDF=OFF)");
#endif
  }
  ls.n = sc.model->nq();
  ls.l = sc.model->numParameters();
}

}  // namespace apfc::scenario
