// plant and mujoco.*: the MuJoCo plant's options, checked by MujocoPlantOptions::violations()
// (every violation at once) and by loading the model once.
#include <filesystem>

#include "component_readers.hpp"
#ifdef APFC_HAVE_MUJOCO
#include "apfc/mujoco/mujoco_plant.hpp"
#endif

namespace apfc::scenario {

#ifdef APFC_HAVE_MUJOCO
namespace {

// mujoco.joint_dynamics and mujoco.armature: the controlled joints' damping and frictionloss
// from the robot's URDF <dynamics damping friction> (by joint name), armature per joint
void readJointDynamics(const Reader& rd, const LoadState& ls, MujocoPlantOptions& o) {
  if (rd.choice("mujoco.joint_dynamics", {"model", "urdf"}) == "urdf") {
#ifdef APFC_HAVE_URDF
    if (!ls.chain)
      rd.fail("mujoco.joint_dynamics", "urdf needs robot.type urdf (the URDF's <dynamics>)");
    for (const rbd::Joint& j : ls.chain->joints())
      o.joint_dynamics.push_back({j.name, j.damping, j.friction});
#else
    rd.fail("mujoco.joint_dynamics", "this build has no URDF support (APFC_WITH_URDF=OFF)");
#endif
  }
  if (rd.has("mujoco.armature")) {
    const YAML::Node a = rd.node("mujoco.armature");
    const Vector v = a.IsScalar() ? Vector::Constant(ls.n, rd.toNumber("mujoco.armature", a))
                                  : rd.vector("mujoco.armature", ls.n);
    o.armature.assign(v.data(), v.data() + v.size());
    rd.recordVector("mujoco.armature", v);
  }
}

std::shared_ptr<MujocoPlantOptions> readOptions(const Reader& rd, const LoadState& ls) {
  const int n = ls.n;
  auto o = std::make_shared<MujocoPlantOptions>();
  std::string model = rd.string("mujoco.model", "");
  if (model.empty()) rd.fail("mujoco.model", "missing required key (the MJCF file)");
  if (std::filesystem::path(model).is_relative())
    model = (std::filesystem::path(rd.file()).parent_path() / model).string();
  o->model = std::filesystem::path(model).lexically_normal().string();
  if (rd.has("mujoco.joints")) {
    const YAML::Node js = rd.node("mujoco.joints");
    if (!js.IsSequence() || static_cast<int>(js.size()) != n)
      rd.fail("mujoco.joints", "expected a list of " + std::to_string(n) + " joint names");
    for (const auto& j : js) {
      if (!j.IsScalar()) rd.fail("mujoco.joints", "expected joint names");
      o->joints.push_back(j.Scalar());
    }
    rd.record("mujoco.joints", o->joints);
  }
  o->actuation = rd.choice("mujoco.actuation", {"motors", "applied"}) == "motors"
                     ? MujocoPlantOptions::Actuation::Motors
                     : MujocoPlantOptions::Actuation::Applied;
  readJointDynamics(rd, ls, *o);
  // unset keys keep the model's own <option>
  if (rd.has("mujoco.timestep")) o->timestep = rd.unchecked("mujoco.timestep");
  if (rd.has("mujoco.integrator")) {
    const std::string in = rd.choice("mujoco.integrator", {"euler", "rk4", "implicit"});
    o->integrator = in == "euler" ? MujocoPlantOptions::Integrator::Euler
                    : in == "rk4" ? MujocoPlantOptions::Integrator::Rk4
                                  : MujocoPlantOptions::Integrator::Implicit;
  }
  if (rd.has("mujoco.solver_tolerance"))
    o->solver_tolerance = rd.unchecked("mujoco.solver_tolerance");
  if (rd.has("mujoco.solver_iterations"))
    o->solver_iterations = static_cast<int>(rd.integer("mujoco.solver_iterations", false));
  o->tool_geom = rd.string("mujoco.tool_geom");
  o->table_geom = rd.string("mujoco.table_geom");
  o->equality = rd.string("mujoco.equality");
  if (rd.has("mujoco.normal")) o->normal = rd.vector("mujoco.normal", 3);
  if (rd.has("mujoco.table_shift")) o->table_shift = rd.vector("mujoco.table_shift", 3);
  if (rd.has("mujoco.solref")) {
    const Vector v = rd.vector("mujoco.solref", 2);
    o->solref = std::array<double, 2>{v[0], v[1]};
  }
  if (rd.has("mujoco.solimp")) {
    const Vector v = rd.vector("mujoco.solimp", 5);
    o->solimp = std::array<double, 5>{v[0], v[1], v[2], v[3], v[4]};
  }
  if (rd.has("mujoco.friction")) {
    const Vector v = rd.vector("mujoco.friction", 3);
    o->friction = std::array<double, 3>{v[0], v[1], v[2]};
  }
  if (rd.has("mujoco.condim")) o->condim = static_cast<int>(rd.integer("mujoco.condim", false));
  o->check_reachable = rd.boolean("mujoco.check_reachable");
  {
    // a number > 0, or .inf (never)
    const YAML::Node t = rd.valueOrDefault("mujoco.contact_loss_timeout");
    double v = 0.0;
    try {
      v = t.as<double>();
    } catch (const YAML::Exception&) {
      rd.fail("mujoco.contact_loss_timeout", "expected a number > 0 or .inf");
    }
    o->contact_loss_timeout = v;
    if (std::isfinite(v))
      rd.record("mujoco.contact_loss_timeout", v);
    else
      rd.record("mujoco.contact_loss_timeout", ".inf");
  }
  o->bilateral_tolerance = rd.unchecked("mujoco.bilateral_tolerance");
  return o;
}

}  // namespace
#endif

void readMujoco(const Reader& rd, Scenario& sc, const LoadState& ls) {
  sc.plant = rd.choice("plant", {"analytic", "mujoco"});
  if (sc.plant == "analytic") {
    if (rd.has("mujoco")) rd.fail("mujoco", "given, but plant is analytic (set plant: mujoco)");
    checkRunSize(rd, sc, 0.0);
    return;
  }
#ifdef APFC_HAVE_MUJOCO
  if (sc.sim.mode != SimulationOptions::Mode::Sampled)
    rd.fail("simulation.mode",
            "plant: mujoco runs in sampled mode only (simulation.mode: sampled): MuJoCo steps "
            "with the torque held over each sample");
  auto o = readOptions(rd, ls);
  // every bound at once, then the model itself: loading it here turns a bad file, a missing geom
  // or joint, an unreachable table or a timestep that does not divide the control period into an
  // input error before anything runs
  std::vector<std::pair<std::string, std::string>> bad;
  for (const auto& v : o->violations()) {
    const auto colon = v.find(':');
    bad.emplace_back("mujoco." + v.substr(0, colon), v.substr(colon + 2));
  }
  if (!bad.empty()) rd.failAll(bad);
  double timestep = 0.0;
  try {
    MujocoPlant probe(*o, sc.constraint.get());
    if (probe.nq() != ls.n)
      rd.fail("mujoco.joints", "the MuJoCo model drives " + std::to_string(probe.nq()) +
                                   " joints, the robot has " + std::to_string(ls.n));
    try {
      probe.stepsPerPeriod(sc.sim.control_period);
    } catch (const std::invalid_argument& e) {
      rd.fail(rd.has("mujoco.timestep") ? "mujoco.timestep" : "simulation.control_rate", e.what());
    }
    timestep = probe.timestep();
  } catch (const ScenarioError&) {
    throw;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    const char* key = what.find("reach") != std::string::npos             ? "mujoco.table_shift"
                      : what.find("joint_dynamics:") != std::string::npos ? "mujoco.joint_dynamics"
                      : what.find("armature:") != std::string::npos       ? "mujoco.armature"
                                                                          : "mujoco.model";
    rd.fail(key, what);
  }
  sc.mujoco = std::move(o);
  checkRunSize(rd, sc, timestep);
#else
  (void)ls;
  rd.fail("plant", "this build has no MuJoCo support (APFC_WITH_MUJOCO=OFF)");
#endif
}

}  // namespace apfc::scenario
