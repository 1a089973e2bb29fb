#include "apfc/scenario/run.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "apfc/model/joint_friction_model.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/scenario/arm_geometry.hpp"
#include "apfc/scenario/csv_sink.hpp"
#include "apfc/scenario/phase_task.hpp"
#include "apfc/scenario/tuning_problem.hpp"
#include "apfc/sim/analytic_plant.hpp"
#ifdef APFC_HAVE_MUJOCO
#include "apfc/mujoco/mujoco_plant.hpp"
#include "apfc/mujoco/payload.hpp"
#include "apfc/mujoco/sensed_plant.hpp"
#endif

namespace apfc {

nlohmann::json metricsJson(const RunMetrics& m) {
  return {
      {"max_abs_q_error_last_quarter", m.max_pos_err_last_quarter},
      {"max_abs_dq_error_last_quarter", m.max_vel_err_last_quarter},
      {"rms_xb1", m.rms_xb1},
      {"max_abs_lambda_minus_lambda_d_after_1s", m.max_force_err_after_1s},
      {"max_abs_lambda_minus_lambda_d_second_half", m.max_force_err_second_half},
      {"rms_lambda_minus_lambda_d_second_half", m.rms_force_err_second_half},
      {"max_abs_lambda_minus_lambda_hat_after_1s", m.max_est_err_after_1s},
      {"max_abs_lambda_minus_lambda_hat_second_half", m.max_est_err_second_half},
      {"rms_lambda_minus_lambda_hat_second_half", m.rms_est_err_second_half},
      {"mean_lambda_1_second_half", m.mean_lambda_second_half},
      {"final_theta_hat", m.final_theta_hat},
      {"max_abs_phi", m.max_phi},
      {"max_abs_tau", m.max_tau},
      {"rms_tau", m.rms_tau},
      {"tau_total_variation_per_s", m.tau_total_variation_per_s},
      {"t_transient", m.t_transient},
      {"rms_q_error_after_transient", m.rms_pos_err_after_transient},
      {"max_q_error_after_transient", m.max_pos_err_after_transient},
      {"rms_lambda_minus_lambda_d_after_transient", m.rms_force_err_after_transient},
      {"max_lambda_minus_lambda_d_after_transient", m.max_force_err_after_transient},
      {"rms_lambda_minus_lambda_hat_after_transient", m.rms_est_err_after_transient},
      {"max_lambda_minus_lambda_hat_after_transient", m.max_est_err_after_transient},
  };
}

namespace {

#ifdef APFC_HAVE_MUJOCO
// The plant's description and its contact events (unilateral table).
nlohmann::json mujocoSummary(const MujocoPlant& plant, const SimulationResult& res) {
  nlohmann::json j;
  j["type"] = "mujoco";
  j["model"] = plant.options().model;
  j["contact"] = plant.bilateral() ? "bilateral" : "unilateral";
  j["timestep"] = plant.timestep();
  j["mujoco_steps"] = res.steps;
  if (!plant.bilateral()) {
    nlohmann::json events = nlohmann::json::array();
    for (const auto& e : plant.contactLossEvents()) {
      nlohmann::json ev{{"event", "contact_lost"}, {"t", e.lost_at}};
      if (e.regained_at >= 0.0) {
        ev["regained_at"] = e.regained_at;
        ev["duration"] = e.regained_at - e.lost_at;
      } else {
        ev["regained_at"] = nullptr;
        ev["duration"] = res.t_end - e.lost_at;
      }
      events.push_back(ev);
    }
    j["in_contact_at_start"] = plant.inContactAtReset();
    j["first_contact_at"] = plant.firstContactTime() >= 0.0
                                ? nlohmann::json(plant.firstContactTime())
                                : nlohmann::json(nullptr);
    j["contact_losses"] = plant.contactLosses();
    j["contact_events"] = events;
    j["events_truncated"] = plant.contactLosses() > MujocoPlant::kMaxContactEvents;
  }
  return j;
}
#endif

// The force comparison against MuJoCo's measured contact force (lambda_1 of the log), under the
// names of the MuJoCo report.
nlohmann::json mujocoForceMetrics(const RunMetrics& m) {
  return {{"max_abs_lambda_mujoco_minus_lambda_hat_after_1s", m.max_est_err_after_1s},
          {"max_abs_lambda_mujoco_minus_lambda_hat_second_half", m.max_est_err_second_half},
          {"rms_lambda_mujoco_minus_lambda_hat_second_half", m.rms_est_err_second_half},
          {"max_abs_lambda_mujoco_minus_lambda_d_after_1s", m.max_force_err_after_1s},
          {"max_abs_lambda_mujoco_minus_lambda_d_second_half", m.max_force_err_second_half},
          {"rms_lambda_mujoco_minus_lambda_d_second_half", m.rms_force_err_second_half},
          {"mean_lambda_mujoco_second_half", m.mean_lambda_second_half}};
}

}  // namespace

RunOutput runScenario(const Scenario& sc, const std::function<void(double)>& progress,
                      LogSink* sink) {
  RunOutput out;
  const int n = sc.model->nq(), r = sc.constraint->dim(), l = sc.model->numParameters();
  auto reference = sc.makeReference();
  auto controller = sc.makeController();
  // observers and filters start from the actual initial state (no start-up spike)
  if (auto* paper = dynamic_cast<PaperController*>(controller.get()))
    paper->setInitialJointState(sc.q0, sc.qd0);
  SimulationOptions opt = sc.sim;
  opt.progress = progress;
  // the metrics accumulate as the rows are made; the rows are kept only without a sink
  MetricsAccumulator metrics(n, r, l, opt.t0, lastOutputTime(opt), sc.t_transient);
  CartesianSink cartesian(sc, metrics.transientStart());
  TeeSink tee_metrics(&metrics, &cartesian);
  TeeSink tee(sink, &tee_metrics);
  opt.log_sink = &tee;
  opt.keep_log = sink == nullptr;
  // a URDF arm's joint torques are limited to its joints' effort (sampled mode)
  const RobotModel* rigid = sc.model.get();  // with joint friction: its rigid-body model's chain
  if (const auto* jf = dynamic_cast<const JointFrictionModel*>(rigid)) rigid = &jf->inner();
  if (auto* chain_model = dynamic_cast<const rbd::ChainRobotModel*>(rigid);
      chain_model != nullptr && opt.guard.torque_limit.size() == 0) {
    Vector effort(n);
    for (int i = 0; i < n; ++i) effort[i] = chain_model->chain().joints()[i].effort;
    if ((effort.array() < std::numeric_limits<double>::infinity()).any())
      opt.guard.torque_limit = effort;
  }
  nlohmann::json plant_info;
  if (sc.plant == "mujoco") {
#ifdef APFC_HAVE_MUJOCO
    // MuJoCo as the plant; the controller sees the encoder readings (SensedPlant)
    // a contact task applies the contact-loss timeout itself, inside its pressing phases
    MujocoPlantOptions po = *sc.mujoco;
    if (sc.phase_task) po.contact_loss_timeout = std::numeric_limits<double>::infinity();
    MujocoPlant plant(po, sc.constraint.get());
    if (sc.payload) addPayload(plant, sc.payload->payload);
    if (sc.phase_task) {
      PhaseRunOutput task = runPhaseTask(sc, plant, opt);
      out.result = std::move(task.result);
      out.summary["phases"] = std::move(task.phases);
      out.summary["events"] = std::move(task.events);
    } else {
      SensedPlant sensed(plant);
      out.result =
          simulateSampled(sensed, *controller, *reference, sc.ref_template, sc.q0, sc.qd0, opt);
      if (!out.result.ok() && plant.lastError()[0] != '\0')
        out.result.message += ": " + std::string(plant.lastError());
    }
    plant_info = mujocoSummary(plant, out.result);
#else
    throw std::runtime_error("plant: mujoco: this build has no MuJoCo support");
#endif
  } else if (opt.mode == SimulationOptions::Mode::Continuous) {
    auto dynamics = sc.makeDynamics();
    out.result =
        simulateContinuous(*dynamics, *controller, *reference, sc.ref_template, sc.q0, sc.qd0, opt);
  } else {
    auto dynamics = sc.makeDynamics();
    AnalyticPlant plant(*dynamics, opt.integrator, opt.project);
    out.result =
        simulateSampled(plant, *controller, *reference, sc.ref_template, sc.q0, sc.qd0, opt);
  }
  if (out.result.ok()) out.metrics = metrics.result();

  nlohmann::json& s = out.summary;
  s["scenario"] = sc.values;
  s["scenario_file"] = sc.file;
  s["model"] = {{"n", n},
                {"r", r},
                {"l", l},
                {"parameter_names", sc.model->parameterNames()},
                {"true_parameters", std::vector<double>(sc.model->parameters().data(),
                                                        sc.model->parameters().data() + l)}};
  s["plant"] = plant_info.is_null() ? nlohmann::json{{"type", "analytic"}} : plant_info;
  if (out.result.ok() && sc.plant == "mujoco") s["mujoco"] = mujocoForceMetrics(out.metrics);
  s["warnings"] = sc.warnings;
  s["status"] = out.result.ok() ? "ok" : toString(out.result.status);
  if (!out.result.ok()) s["error"] = out.result.message;
  s["metrics"] = metricsJson(out.metrics);
  s["metrics"]["final_theta_hat_names"] = sc.model->parameterNames();
  // a phased run: the windows of simulation.duration (its second half, last quarter, after the
  // transient or 1 s) straddle free space, impact and contact, and the task may end before
  // duration; those metrics are left null, the phases' own are in summary.phases
  if (sc.phase_task) {
    for (auto* block : {&s["metrics"], &s["mujoco"]})
      for (auto it = block->begin(); it != block->end(); ++it)
        for (const char* w : {"second_half", "last_quarter", "after_transient", "after_1s"})
          if (it.key().find(w) != std::string::npos) it.value() = nullptr;
    s["metrics"]["phased_run"] = "windowed metrics null: see phases[]";
  }
  // the gains' design and margins (controller.tuning), the observability floor (paper laws)
  if (sc.values.contains("controller") && sc.values["controller"].contains("tuning_design"))
    s["tuning"] = sc.values["controller"]["tuning_design"];
  if (sc.controller_type == "paper" || sc.controller_type == "adaptive_sensor")
    s["metrics"].update(forceErrorFloorJson(sc));
  // the tool point in Cartesian space against the desired one, after the transient
  if (out.result.ok()) s["cartesian"] = cartesian.metrics();
  // a law without a multiplier estimate has no estimation error
  const bool estimates = controller->estimatesMultipliers();
  s["estimates_multipliers"] = estimates;
  if (!estimates)
    for (const char* k :
         {"max_abs_lambda_minus_lambda_hat_after_1s", "max_abs_lambda_minus_lambda_hat_second_half",
          "rms_lambda_minus_lambda_hat_second_half", "rms_lambda_minus_lambda_hat_after_transient",
          "max_lambda_minus_lambda_hat_after_transient"})
      s["metrics"][k] = nullptr;
  s["run"] = {
      {"steps", out.result.steps},
      {"rejected_steps", out.result.rejected},
      {"min_step", out.result.min_step},
      {"controller_updates", out.result.controller_updates},
      {"controller_calls", out.result.controller_calls},
      {"controller_time_s", out.result.controller_time_s},
      {"controller_time_per_call_s",
       out.result.controller_calls > 0
           ? out.result.controller_time_s / static_cast<double>(out.result.controller_calls)
           : 0.0},
      {"wall_time_s", out.result.wall_time},
      {"real_time_factor", out.result.wall_time > 0 ? sc.sim.duration / out.result.wall_time : 0.0},
      {"output_rows", out.result.log.numRows()},
      {"faults",
       {{"torque_limits",
         opt.guard.torque_limit.size() > 0 && opt.mode == SimulationOptions::Mode::Sampled},
        {"saturated_samples", out.result.faults.saturated_samples},
        {"nonfinite_measurements", out.result.faults.nonfinite_measurements},
        {"law_failures", out.result.faults.law_failures},
        {"late_samples", out.result.faults.late_samples},
        {"missed_samples", out.result.faults.missed_samples}}},
      {"t_end", out.result.t_end}};
  return out;
}

void writeCsv(const TrajectoryLog& log, const std::string& path) {
  CsvSink csv(path);
  csv.begin(log.columns());
  std::vector<double> row(static_cast<size_t>(log.numColumns()));
  for (long k = 0; k < log.numKeptRows(); ++k) {
    for (int c = 0; c < log.numColumns(); ++c) row[static_cast<size_t>(c)] = log.at(k, c);
    csv.row(row.data());
  }
  csv.finish();
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream os(tmp);
    if (!os) throw std::runtime_error(path + ": cannot write");
    os << text;
    os.flush();
    if (!os) {
      os.close();
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  moveIntoPlace(tmp, path);
}

void moveIntoPlace(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot write: " + ec.message());
  }
}

}  // namespace apfc
