#include "task_support.hpp"

#include <mujoco/mujoco.h>

#include "apfc/model/payload.hpp"
#include "apfc/model/two_link.hpp"
#include "apfc/sim/joint_sensor.hpp"
#include "apfc/trajectory/fourier_excitation.hpp"

namespace apfc::contact_test {

void simulate(TaskPhases& task, MujocoPlant& plant, const Vector& q0,
              const std::function<double(const Vector&)>& height, const TaskOptions& o,
              double t_end, TaskRun& run) {
  const double h = task.params().period;
  const int n = plant.nq();
  if ((run.status = plant.reset(0.0, q0, Vector::Zero(n))) != Status::Ok) return;
  // the encoders (the plant-independent model of sim/joint_sensor.hpp): 2^20 counts per turn,
  // velocity from the counts with a 2 ms filter
  JointSensorParams sp;
  if (o.encoder_noise) {
    sp.counts_per_turn = 1L << 20;
    sp.velocity = JointSensorParams::Velocity::Difference;
    sp.qd_filter_time_constant = 2e-3;
  }
  JointSensor sensor(n, sp);
  sensor.reset(plant.q(), plant.qd());
  task.reset(0.0, sensor.q(), sensor.qd());
  run.theta_start = task.thetaHat();
  Vector tau(n), lam(1), q_read = sensor.q(), theta_before = task.thetaHat();
  run.fault_qd = sensor.qd();
  const int table_geom = mj_name2id(plant.model(), mjOBJ_GEOM, plant.options().table_geom.c_str());
  bool excited = false;
  for (long k = 0; k * h < t_end && !task.done(); ++k) {
    const double t = k * h;
    const bool contact = plant.inContact();
    const bool watch = o.around_update && t >= 1.0;
    if (watch) o.around_update(true);
    if (k > 0) sensor.sample(plant.q(), plant.qd(), h);
    q_read = sensor.q();  // (sized: no allocation)
    if (o.nan_reading_at > 0.0 && std::abs(t - o.nan_reading_at) < 0.5 * h) q_read[0] = NAN;
    const double t_task = o.skip_samples_at > 0.0 && t >= o.skip_samples_at ? t + 2.0 * h : t;
    theta_before = task.thetaHat();
    run.status = task.update(t_task, q_read, sensor.qd(), tau);
    if (watch) o.around_update(false);
    run.faults = task.guard().counters();
    if (task.guard().faults().saturated_joints > 0 && task.thetaHat() != theta_before)
      ++run.saturated_theta_moved;
    if (run.status != Status::Ok) {
      run.fault_tau = tau;
      break;
    }
    run.fault_qd = sensor.qd();  // the last velocity the guard accepted
    if (!excited && task.phase() >= 1) {
      excited = true;
      run.theta_after_excitation = task.thetaHat();
    }
    plant.multipliers(tau, lam);
    run.log.push_back({t, lam[0], task.lambdaDesired(), task.lambdaHat(), task.blend(),
                       height(plant.q()), contact, task.phase(), tau});
    if (o.drop_table_at > 0.0 && std::abs(t - o.drop_table_at) < 0.5 * h)
      for (int i = 0; i < 3; ++i)
        const_cast<mjModel*>(plant.model())->geom_pos[3 * table_geom + i] += o.drop_shift[i];
    if ((run.status = plant.advance(h, tau)) != Status::Ok) break;
  }
  run.theta_end = task.thetaHat();
  for (int i = 0; i < std::min(task.eventCount(), TaskPhases::kMaxEvents); ++i)
    run.events.push_back(task.event(i));
  run.first_contact = plant.firstContactTime();
  run.losses = plant.contactLossEvents();
  run.threshold_on = task.detector().onThreshold();
  run.threshold_off = task.detector().offThreshold();
  run.noise_std = task.detector().noiseStd();
  run.bias = task.detector().bias();
  run.aborted = task.aborted();
  run.done = task.done();
}

TaskRun runTwoLinkTask(const TaskOptions& o) {
  TaskRun run;
  // the controller's side: the paper's arm in base parameters (no payload), the sensorless law of
  // scenarios/paper_2link_sensorless_mujoco.yaml
  auto sc =
      loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/paper_2link_sensorless_mujoco.yaml",
                   {"robot.parameterization=base",
                    "controller.theta_hat0=[1.3333333333333333, "
                    "0.5, 0.3333333333333333, 1.5, 0.5]"});
  const auto& model = dynamic_cast<const TwoLinkModel&>(*sc->model);
  const auto& table = dynamic_cast<const PlanarWorktable&>(*sc->constraint);
  auto constrained = sc->makeController();
  auto& paper = dynamic_cast<PaperController&>(*constrained);
  Payload payload;
  payload.mass = o.payload_mass;
  payload.inertia = Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal();
  run.theta_true = model.parameters() + payloadShift(model, payload);

  // the plant: MuJoCo's arm with the payload, encoders, starting in free space
  MujocoPlantOptions po;
  po.model = std::string(APFC_MODELS_DIR) + "/two_link.xml";
  po.contact_loss_timeout = std::numeric_limits<double>::infinity();
  MujocoPlant plant(po, sc->constraint.get());
  addPayload(plant, payload);
  const double h = 1e-3;

  // poses: excitation well below the table (tool y < -0.1 all along), hover 5 cm below the path's
  // start on the table face
  Vector q_exc(2);
  q_exc << -0.6, 0.9;
  FourierExcitationParams fp;
  fp.q0 = q_exc;
  fp.amplitude = Vector::Constant(2, 0.35);
  fp.period = 4.0;
  fp.cycles = o.excitation_cycles;
  const auto design =
      designFourierExcitation(model, fp, [&](const Vector& q) { return table.tip(q).y() < -0.1; });
  run.excitation_condition = design.condition;
  FourierExcitation excitation(q_exc, design.a, design.b, fp.period, fp.cycles);
  // the pressing path: q1 = 0.1 + 0.3 (1 - cos(w t)) on y = 0, at rest at its start
  ConstrainedReference path(
      table, {0}, JointTrajectory({SineLaw{-0.3, 2.0 * M_PI / 4.0, M_PI / 2.0, 0.4, 0.0}}),
      (Vector(2) << 0.0, -0.5).finished());
  Reference start(2, 1, 2);
  path.evaluate(0.0, start);
  const Eigen::Vector2d p_start = table.tip(start.q);
  const Vector q_hover = ik2(p_start.x(), p_start.y() - 0.05, start.q[1]);

  // the phases
  std::vector<TaskPhase> ph(9);
  ph[0] = makePhase(TaskPhase::Kind::Excite, "excite");
  ph[1] = makePhase(TaskPhase::Kind::Move, "move_to_hover", 2.0);
  ph[1].calibrate = true;
  ph[1].settle = 0.2;
  ph[1].q_target = q_hover;
  ph[2] = makePhase(TaskPhase::Kind::Hold, "hold_calibrate", 1.0);
  ph[2].calibrate = true;
  ph[2].settle = 0.0;
  ph[3] = makePhase(TaskPhase::Kind::Approach, "approach", 6.0);
  ph[3].speed = o.approach_speed;
  ph[4] = makePhase(TaskPhase::Kind::Ramp, "ramp", 0.5);
  ph[4].lambda_d = o.lambda_d;
  ph[5] = makePhase(TaskPhase::Kind::Press, "press", o.press_time);
  ph[6] = makePhase(TaskPhase::Kind::Release, "release", 0.3);
  ph[6].lambda_d = o.release_fraction * o.lambda_d;
  ph[7] = makePhase(TaskPhase::Kind::Retract, "retract");
  ph[7].speed = 0.1;
  ph[7].distance = 0.05;
  ph[8] = makePhase(TaskPhase::Kind::Hold, "hold", 0.5);
  run.phases = ph;

  TaskPhasesParams tp;
  tp.phases = ph;
  tp.period = h;
  tp.normal = (Vector(2) << 0.0, 1.0).finished();
  tp.observer_gain = o.observer_gain;
  tp.identify = o.identify;
  tp.adapt_after_identification = !o.identify;
  tp.approach_move.accel_time = o.approach_accel_time;
  tp.retract_move.accel_time = 0.02;
  tp.retract_move.stop_time = 0.3;
  FreeSpaceControllerParams fc;
  fc.K_v = Vector::Constant(2, 20.0);
  fc.Lambda = Vector::Constant(2, 10.0);
  fc.Gamma = Vector::Constant(5, o.gamma);
  fc.theta_hat0 = model.parameters();
  FreeSpaceController free(model, fc);
  auto kin = makePointKinematics(
      table, [&](const VectorCRef& q, ConstraintData&, VectorRef p) { p = table.tip(q); });
  StateSeeder seed = [&](const Vector& th, const Vector& q, const Vector& qd, double t,
                         VectorRef z) {
    paper.setInitialJointState(q, qd);
    paper.initialState(t, z);
    z.head(th.size()) = th;
  };
  TaskPhases task(tp, free, *constrained, seed, model, table, *kin, &excitation, &path);
  task.setGuard(o.guard);

  const double t_end =
      fp.period * fp.cycles + 2.0 + 1.0 + 6.0 + 0.5 + o.press_time + 0.3 + 2.0 + 0.5;
  simulate(
      task, plant, q_exc, [&](const Vector& q) { return table.tip(q).y(); }, o, t_end, run);
  return run;
}

}  // namespace apfc::contact_test
