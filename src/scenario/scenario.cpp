#include "apfc/scenario/scenario.hpp"

#include <filesystem>
#include <system_error>

#include "apfc/model/rbd/chain_kinematics.hpp"
#include "apfc/scenario/phase_task.hpp"
#include "component_readers.hpp"

namespace apfc {

std::unique_ptr<ReferenceGenerator> Scenario::makeReference() const {
  auto motion = makeMotionReference();
  if (force_steps.empty()) return motion;
  return std::make_unique<ForceSchedule>(std::move(motion), ref_template.lambda_d, force_steps);
}

std::unique_ptr<ReferenceGenerator> Scenario::makeMotionReference() const {
  if (trajectory_type == "joint")
    return std::make_unique<ConstrainedReference>(*constraint, independent, JointTrajectory(laws),
                                                  q_guess);
  // task: the inverse kinematics is solved once, on the run's time span (plus a margin)
  auto kin = makePointKinematics(*constraint, tool_point);
  return std::make_unique<TaskSpaceReference>(*constraint, *kin, TaskPath(task_path), q_guess,
                                              posture, sim.t0, sim.duration + 0.01, task_options);
}

std::unique_ptr<Controller> Scenario::makeController() const {
  // the controller's parts evaluate the chain at the sample's q: their chain workspaces share one
  // kinematics cache (model/rbd/chain_kinematics.hpp), filled once per q
  const rbd::ChainKinematicsSharing share;
  if (controller_type == "reduced_state")
    return std::make_unique<ReducedStateController>(*model, *constraint, reduced_state);
  if (controller_type == "impedance")
    return std::make_unique<ImpedanceController>(*model, *constraint, impedance);
  return std::make_unique<PaperController>(*model, *constraint, paper);  // paper, adaptive_sensor
}

std::unique_ptr<ConstrainedDynamics> Scenario::makeDynamics() const {
  // the plant's parameters: the arm's, and the payload's on the tool
  const Vector theta =
      payload ? Vector(model->parameters() + payload->theta_shift) : Vector(model->parameters());
  return std::make_unique<ConstrainedDynamics>(*model, theta, *constraint, disturbance.get(),
                                               dynamics);
}

namespace {

// A scenario is a few kB; a larger file is refused before yaml-cpp builds its tree.
constexpr std::uintmax_t kMaxScenarioBytes = 4u << 20;

YAML::Node parseFile(const std::string& file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (!ec && size > kMaxScenarioBytes)
    throw ScenarioError(file + ": the scenario file is " + std::to_string(size) +
                        " bytes, over the limit of " + std::to_string(kMaxScenarioBytes));
  if (ec && std::filesystem::exists(file))
    throw ScenarioError(file + ": expected a regular scenario file");
  try {
    YAML::Node root = YAML::LoadFile(file);
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    return root;
  } catch (const YAML::BadFile&) {
    throw ScenarioError(file + ": cannot open the scenario file");
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file + ":" + std::to_string(e.mark.line + 1) +
                        ": not valid YAML: " + e.msg);
  }
}

}  // namespace

std::unique_ptr<Scenario> loadScenario(const std::string& file,
                                       const std::vector<std::string>& overrides) {
  YAML::Node root = parseFile(file);
  std::map<std::string, std::string> set_by;
  for (const auto& ov : overrides) set_by[scenario::applyOverride(root, file, ov)] = ov;

  auto sc = std::make_unique<Scenario>();
  sc->file = file;
  const scenario::Reader rd(file, root, sc->values, set_by);
  rd.checkTree();
  sc->name = rd.string("name", std::filesystem::path(file).stem().string().c_str());
  rd.string("description");

  // the components, each configuring its part; later ones use the earlier ones' results
  scenario::LoadState ls;
  scenario::readRobot(rd, *sc, ls);
  scenario::readConstraint(rd, *sc, ls);
  scenario::readTrajectory(rd, *sc, ls);
  scenario::readForce(rd, *sc, ls);
  scenario::readSimulation(rd, *sc);
  scenario::readJointSensor(rd, *sc);
  scenario::readInitial(rd, *sc, ls);
  scenario::readController(rd, *sc, ls);
  scenario::readMujoco(rd, *sc, ls);  // and the run's size, which needs MuJoCo's step
  scenario::readPayload(rd, *sc);
  scenario::readPhases(rd, *sc, ls);
  scenario::readForceSensor(rd, *sc);
  scenario::readReport(rd, *sc);
  scenario::readDisturbance(rd, *sc, ls);
  return sc;
}

}  // namespace apfc
