// The contact task on MuJoCo's iiwa14 (models/iiwa14_table.xml) with an unknown 2 kg payload:
// the issue's own case. Starts 5 cm above the table after identification, approaches, presses
// 10 N along a line (at rest at its start) and releases.
#include <gtest/gtest.h>

#include <iostream>

#include "task_support.hpp"

namespace apfc::contact_test {
namespace {

// tool point 5 cm above p by damped least squares from q (the null space pulled to q)
Vector liftedPose(PointKinematics& kin, Vector q, const Vector& p_target) {
  Vector p(3);
  Matrix J(3, q.size());
  for (int it = 0; it < 200; ++it) {
    kin.position(q, p);
    kin.jacobian(q, J);
    const Vector e = p_target - p;
    if (e.norm() < 1e-12) break;
    q += J.transpose() * (J * J.transpose() + 1e-8 * Matrix::Identity(3, 3)).ldlt().solve(e);
  }
  return q;
}

const char* const kOldGamma1 =
    "[895.1, 8.611e+05, 0.09467, 0.6447, 2e+06, 2e+06, 1.262e+04, 0.6384, 2e+06, 1.594e+04, 5083, "
    "2e+06, 2e+06, 2.172e+04, 3211, 2e+06, 0.5677, 5.668, 2e+06, 2e+06, 4.916e+04, 5.586, 2e+06, "
    "590, 5.491e+04, 2e+06, 2e+06, 1.06e+05, 2.712e+04, 2e+06, 209, 1.73e+04, 2e+06, 2e+06, 2e+06, "
    "1.102e+04, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06, 2e+06]";

TaskRun runIiwaTask(const TaskOptions& o) {
  TaskRun run;
  // the file's law before it got joint dynamics and the natural law (issue 11, item 7): composite
  // adaptation of the 43 base parameters with its per-parameter Gamma1, MuJoCo's MJCF joints
  auto sc =
      loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table_sensorless_mujoco.yaml",
                   {"robot.urdf=../models/iiwa14.urdf",
                    "robot.parameterization=base",
                    "robot.joint_dynamics=null",
                    "robot.armature=null",
                    "mujoco.joint_dynamics=null",
                    "mujoco.armature=null",
                    "mujoco.solref=null",
                    "controller.adaptation=composite",
                    "controller.natural.gamma=null",
                    "controller.theta_hat0=null",
                    "controller.K_v=[40, 40, 20, 20, 4, 3, 0.2]",
                    "controller.P=3",
                    "controller.eps_min=1.0",
                    "controller.inertia_floor=2.0e-4",
                    "controller.Gamma1=" + std::string(kOldGamma1),
                    "controller.theta_hat0_scale=1.0",
                    "controller.composite.gain=10",
                    "controller.composite.filter_bandwidth=10",
                    "trajectory.path=line",
                    "trajectory.end=[0.65, 0.0, 0.30]",
                    "simulation.duration=" + std::to_string(o.press_time)});
  const RobotModel& model = *sc->model;
  const HolonomicConstraint& table = *sc->constraint;
  auto constrained = sc->makeController();
  auto& paper = dynamic_cast<PaperController&>(*constrained);
  auto path = sc->makeMotionReference();
  auto kin = makePointKinematics(table, sc->tool_point);
  const int n = model.nq(), l = model.numParameters();
  Payload payload;
  payload.mass = o.payload_mass;
  payload.com = Eigen::Vector3d(0.0, 0.0, 0.02);
  payload.inertia = Eigen::Vector3d(2e-3, 2e-3, 1e-3).asDiagonal();
  run.theta_true =
      model.parameters() + payloadShift(dynamic_cast<const rbd::ChainRobotModel&>(model), payload);

  MujocoPlantOptions po = *sc->mujoco;
  po.contact_loss_timeout = std::numeric_limits<double>::infinity();
  MujocoPlant plant(po, sc->constraint.get());
  addPayload(plant, payload);
  const double h = 1e-3;

  // poses: hover 5 cm above the line's start, the excitation about a pose 15 cm above it
  Reference start(n, 1, 3);
  path->evaluate(0.0, start);
  Vector p0(3);
  kin->position(start.q, p0);
  const Vector q_hover = liftedPose(*kin, start.q, p0 + Eigen::Vector3d(0, 0, 0.05));
  const Vector q_exc = liftedPose(*kin, start.q, p0 + Eigen::Vector3d(0, 0, 0.15));
  FourierExcitationParams fp;
  fp.q0 = q_exc;
  fp.amplitude = Vector::Constant(n, o.excitation_amplitude);
  fp.period = 4.0;
  fp.cycles = o.excitation_cycles;
  Vector pq(3);
  const auto design = designFourierExcitation(model, fp, [&](const Vector& q) {
    kin->position(q, pq);
    return pq.z() > 0.36;
  });
  run.excitation_condition = design.condition;
  FourierExcitation excitation(q_exc, design.a, design.b, fp.period, fp.cycles);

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
  tp.normal = (Vector(3) << 0.0, 0.0, -1.0).finished();
  tp.observer_gain = o.observer_gain;
  tp.approach_move.accel_time = o.approach_accel_time;
  tp.retract_move.accel_time = 0.02;
  tp.retract_move.stop_time = 0.3;
  FreeSpaceControllerParams fc;
  fc.K_v = sc->paper.K_v.diagonal();
  fc.Lambda = Vector::Constant(n, 10.0);
  fc.Gamma = o.gamma * sc->paper.Gamma1.diagonal();
  fc.theta_hat0 = model.parameters();
  FreeSpaceController free(model, fc);
  StateSeeder seed = [&](const Vector& th, const Vector& q, const Vector& qd, double t,
                         VectorRef z) {
    paper.setInitialJointState(q, qd);
    paper.initialState(t, z);
    z.head(l) = th;
  };
  TaskPhases task(tp, free, *constrained, seed, model, table, *kin, &excitation, path.get());
  const double t_end = fp.period * fp.cycles + 2.0 + 1.0 + 6.0 + 0.5 + o.press_time + 0.3 + 2.0;
  simulate(
      task, plant, q_exc,
      [&](const Vector& q) {
        kin->position(q, pq);
        return 0.30 - pq.z();
      },
      o, t_end, run);
  return run;
}

double relErr(const Vector& a, const Vector& b) { return (a - b).norm() / b.norm(); }

double meanPress(const TaskRun& r) {
  double s = 0.0;
  long c = 0;
  for (const auto& x : r.log)
    if (x.phase == 5) s += x.lambda_mj, ++c;
  return c ? s / c : 0.0;
}

TEST(ContactTaskIiwa, TwoKilogramPayload) {
  TaskOptions o;
  o.payload_mass = 2.0;
  o.lambda_d = 10.0;
  // the free law's Gamma: 0.1 x the scenario's per-parameter Gamma1 (measured: 1 x identifies the
  // payload to 8.3 % only, 0.03 x and a cap of 10..1000 on the entries diverge, 0.01 x leaves
  // theta_hat at 278 % after the excitation)
  o.gamma = 0.1;
  const TaskRun r = runIiwaTask(o);
  for (const auto& e : r.events)
    std::cout << "[ event ] " << e.t << " s " << toString(e.kind) << " phase " << e.phase << " ("
              << e.value << ")\n";
  ASSERT_EQ(r.status, Status::Ok);
  const TaskMetrics m = measure(r);
  std::cout << "[ info ] iiwa: excitation cond " << r.excitation_condition << "; theta_hat error "
            << relErr(r.theta_start, r.theta_true) << " -> "
            << relErr(r.theta_after_excitation, r.theta_true) << " -> "
            << relErr(r.theta_end, r.theta_true) << "; sigma " << r.noise_std << " N, on "
            << r.threshold_on << " N; latency " << m.detection_latency * 1e3
            << " ms, false detections " << m.false_detections << ", false releases "
            << m.false_releases << ", impact " << m.impact_spike << " N (to ramp end "
            << m.impact_peak << " N), press max " << m.press_max << " N (after 1 s "
            << m.press_max_after1 << " N), mean lambda_mj " << meanPress(r) << " N, rms "
            << m.press_rms << " N; release " << m.release_detected << " vs MuJoCo " << m.release_mj
            << " s\n";
  // what this arm reaches today (docs/contact-tasks.md, section 5): the sequence runs through,
  // contact is detected within the goal's 0..5 ms (measured 3.1 ms) and the release within 10 ms
  // (measured -7 ms); the force goals are NOT met (the payload's weight is identified to ~5 % only,
  // mean pressing force 16.4 N for 10 N) and the free motion after the release has false detections
  // (none before the first contact)
  EXPECT_TRUE(r.done);
  EXPECT_FALSE(r.aborted);
  EXPECT_LT(relErr(r.theta_after_excitation, r.theta_true), relErr(r.theta_start, r.theta_true));
  EXPECT_GE(m.detection_latency, 0.0);
  EXPECT_LE(m.detection_latency, 5e-3 + 1e-9);
  ASSERT_GT(m.release_mj, 0.0);
  EXPECT_LE(std::abs(m.release_detected - m.release_mj), 10e-3);
}

}  // namespace
}  // namespace apfc::contact_test
