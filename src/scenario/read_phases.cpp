// phases, task.*: the contact task (apfc/scenario/phase_task.hpp), MuJoCo only; payload.*: the
// payload on the tool, known to the plant only.
#include <set>

#include "apfc/model/two_link.hpp"
#include "apfc/scenario/phase_task.hpp"
#include "component_readers.hpp"
#ifdef APFC_HAVE_URDF
#include "apfc/model/joint_friction_model.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#endif

namespace apfc::scenario {

namespace {

using Kind = TaskPhase::Kind;

const std::vector<std::pair<std::string, Kind>>& kinds() {
  static const std::vector<std::pair<std::string, Kind>> k = {
      {"move", Kind::Move},         {"excite", Kind::Excite},  {"hold", Kind::Hold},
      {"approach", Kind::Approach}, {"ramp", Kind::Ramp},      {"press", Kind::Press},
      {"release", Kind::Release},   {"retract", Kind::Retract}};
  return k;
}

// Reads one entry of the phases list; errors name "phases[k].key" at the entry's line.
class EntryReader {
 public:
  EntryReader(const Reader& rd, YAML::Node entry, size_t k)
      : rd_(rd), e_(std::move(entry)), at_("phases[" + std::to_string(k + 1) + "]") {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const YAML::Node n = key.empty() ? e_ : e_[key];
    const int line = (n.IsDefined() ? n : e_).Mark().line;
    if (line < 0) rd_.fail("phases", at_ + (key.empty() ? "" : "." + key) + ": " + what);
    throw ScenarioError(rd_.file() + ":" + std::to_string(line + 1) + ": " + at_ +
                        (key.empty() ? "" : "." + key) + ": " + what);
  }
  bool has(const std::string& key) const { return e_[key].IsDefined() && !e_[key].IsNull(); }
  double number(const std::string& key, double fallback) const {
    if (!has(key)) return fallback;
    const YAML::Node n = e_[key];
    double v = 0.0;
    try {
      if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number");
    }
    if (!std::isfinite(v)) fail(key, "expected a finite number");
    return v;
  }
  Vector vector(const std::string& key, int size) const {
    const YAML::Node n = e_[key];
    if (!n.IsSequence() || static_cast<int>(n.size()) != size)
      fail(key, "expected a list of " + std::to_string(size) + " numbers");
    Vector v(size);
    for (int i = 0; i < size; ++i) {
      try {
        v[i] = n[static_cast<size_t>(i)].as<double>();
      } catch (const YAML::Exception&) {
        fail(key, "expected numbers");
      }
      if (!std::isfinite(v[i])) fail(key, "expected finite numbers");
    }
    return v;
  }
  std::string string(const std::string& key) const {
    if (!e_[key].IsScalar()) fail(key, "expected a string");
    return e_[key].Scalar();
  }
  bool boolean(const std::string& key) const {
    if (!has(key)) return false;
    try {
      return e_[key].as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "expected true or false");
    }
  }

 private:
  const Reader& rd_;
  YAML::Node e_;
  std::string at_;
};

// The tool point at p_target by damped least squares from q (null space pulled to q).
Vector liftedPose(PointKinematics& kin, Vector q, const Vector& p_target, bool& ok) {
  const int m = kin.dim();
  Vector p(m);
  Matrix J(m, q.size());
  ok = false;
  for (int it = 0; it < 500; ++it) {
    kin.position(q, p);
    const Vector e = p_target - p;
    if (e.norm() < 1e-10) {
      ok = true;
      break;
    }
    kin.jacobian(q, J);
    q += J.transpose() * (J * J.transpose() + 1e-8 * Matrix::Identity(m, m)).ldlt().solve(e);
  }
  return q;
}

struct Geometry {
  std::unique_ptr<PointKinematics> kin;
  Vector q_surface, p_surface, normal;  // the path's start pose and point, the unit normal
  // the pose with the tool `height` above the path's start along -normal
  Vector above(const Reader& rd, double height, const std::function<void(std::string)>& bad) {
    bool ok = false;
    Vector q = liftedPose(*kin, q_surface, p_surface - height * normal, ok);
    if (!ok) bad("no joint pose puts the tool " + fmt(height) + " m above the path's start");
    (void)rd;
    return q;
  }
  double height(const Vector& q) {
    Vector p(kin->dim());
    kin->position(q, p);
    return -normal.dot(p - p_surface);
  }
};

void readSettings(const Reader& rd, const Scenario& sc, const LoadState& ls, PhaseTaskSpec& s) {
  TaskPhasesParams& tp = s.params;
  tp.period = sc.sim.control_period;
  tp.blend_time = rd.number("task.blend_time");
  if (tp.blend_time < tp.period)
    rd.fail("task.blend_time", "expected at least one control period (" + fmt(tp.period) + " s)");
  tp.observer_gain = rd.number("task.observer_gain");
  tp.loss_fraction = rd.number("task.loss_fraction");
  tp.force_reached_fraction = rd.number("task.force_reached_fraction");
  rd.choice("task.loss_policy", {"stop"});
  tp.adapt_in_contact = rd.boolean("task.adapt_in_contact");
  tp.identify =
      rd.choice("task.identification.method", {"adaptive", "least_squares"}) == "least_squares";
  tp.identification.filter_bandwidth = rd.number("task.identification.filter_bandwidth");
  tp.identification.skip = rd.number("task.identification.skip");
  tp.identification.prior_weight = rd.number("task.identification.prior_weight");
  tp.adapt_after_identification = rd.boolean("task.identification.adapt_after");
  tp.identification_blend = rd.number("task.identification.blend_time");
  ContactDetectorParams& d = tp.detector;
  d.k_on = rd.number("task.detector.k_on");
  d.k_off = rd.number("task.detector.k_off");
  if (!(d.k_on > d.k_off)) rd.fail("task.detector.k_on", "expected > task.detector.k_off");
  d.on_floor = rd.number("task.detector.on_floor");
  d.off_floor = rd.number("task.detector.off_floor");
  if (d.off_floor > d.on_floor)
    rd.fail("task.detector.off_floor", "expected <= task.detector.on_floor");
  d.on_samples = static_cast<int>(rd.integer("task.detector.on_samples"));
  d.off_samples = static_cast<int>(rd.integer("task.detector.off_samples"));
  tp.approach_move.accel_time = rd.number("task.approach.accel_time");
  tp.retract_move.accel_time = rd.number("task.retract.accel_time");
  tp.retract_move.stop_time = rd.number("task.retract.stop_time");
  s.path_start_time = rd.number("task.path_start_time");
  if (rd.has("task.table_move.after_press")) {
    s.table_move_after = rd.number("task.table_move.after_press");
    s.table_shift = rd.vector("task.table_move.shift", 3);
  } else if (rd.has("task.table_move.shift")) {
    rd.fail("task.table_move.after_press", "missing required key (with task.table_move.shift)");
  }
  FreeSpaceControllerParams& f = s.free;
  f.K_v =
      rd.has("task.free.K_v") ? rd.vector("task.free.K_v", ls.n) : Vector(sc.paper.K_v.diagonal());
  if (!(f.K_v.array() > 0.0).all()) rd.fail("task.free.K_v", "expected entries > 0");
  f.Lambda = Vector::Constant(ls.n, rd.number("task.free.Lambda"));
  f.Gamma = rd.number("task.free.Gamma_scale") * sc.paper.Gamma1.diagonal();
  if (!(f.Gamma.array() > 0.0).all())
    rd.fail("controller.Gamma1", "the free-space law needs a positive diagonal");
  f.theta_hat0 = sc.paper.theta_hat0;
}

void readExcitation(const Reader& rd, const Scenario& sc, const Vector& q0, Geometry& g,
                    PhaseTaskSpec& s) {
  FourierExcitationParams& fp = s.excitation;
  const int n = static_cast<int>(q0.size());
  fp.q0 = q0;
  const YAML::Node a = rd.valueOrDefault("task.excitation.amplitude");
  fp.amplitude = a.IsScalar()
                     ? Vector(Vector::Constant(n, rd.toNumber("task.excitation.amplitude", a)))
                     : rd.toVector("task.excitation.amplitude", a, n);
  if (!(fp.amplitude.array() >= 0.0).all()) rd.fail("task.excitation.amplitude", "expected >= 0");
  rd.recordVector("task.excitation.amplitude", fp.amplitude);
  fp.period = rd.number("task.excitation.period");
  fp.harmonics = static_cast<int>(rd.integer("task.excitation.harmonics"));
  fp.cycles = static_cast<int>(rd.integer("task.excitation.cycles"));
  fp.candidates = static_cast<int>(rd.integer("task.excitation.candidates"));
  fp.seed = static_cast<std::uint64_t>(rd.integer("task.excitation.seed"));
  s.excitation_clearance = rd.number("task.excitation.clearance");
  if (g.height(q0) <= s.excitation_clearance)
    rd.fail("task.excitation.clearance",
            "the excitation's centre is " + fmt(g.height(q0)) + " m above the surface");
  // designed on the rigid-body model: a joint's armature never moves apart from its link's
  // inertia about the same axis, so with it every candidate's condition number is infinite
  const RobotModel* rigid = sc.model.get();
#ifdef APFC_HAVE_URDF
  if (const auto* jf = dynamic_cast<const JointFrictionModel*>(rigid)) rigid = &jf->inner();
#endif
  try {
    s.design = designFourierExcitation(
        *rigid, fp, [&](const Vector& q) { return g.height(q) > s.excitation_clearance; });
  } catch (const std::exception& e) {
    rd.fail("task.excitation", e.what());
  }
  rd.record("task.excitation.condition_number", s.design.condition);
}

}  // namespace

void readPhases(const Reader& rd, Scenario& sc, const LoadState& ls) {
  if (!rd.has("phases")) {
    if (rd.has("task")) rd.fail("task", "given without phases");
    return;
  }
  if (sc.plant != "mujoco")
    rd.fail("phases",
            "expected plant: mujoco (the analytic plant is rigid and bilateral: it cannot leave "
            "the surface)");
  if (sc.controller_type != "paper" || sc.paper.estimator == MultiplierEstimator::Measured)
    rd.fail("controller.type", "phases need a sensorless paper-family law in contact");
  if (ls.r != 1) rd.fail("constraint.type", "phases need a surface (one multiplier)");
  if (!sc.tool_point) rd.fail("constraint.type", "phases need a constraint with a tool point");
  const YAML::Node list = rd.node("phases");
  if (!list.IsSequence() || list.size() == 0) rd.fail("phases", "expected a list of phases");
  auto spec = std::make_shared<PhaseTaskSpec>();
  readSettings(rd, sc, ls, *spec);

  Geometry g;
  g.kin = makePointKinematics(*sc.constraint, sc.tool_point);
  const int m = g.kin->dim();
  g.normal = rd.vector("task.normal", m);
  if (!(g.normal.norm() > 0.0)) rd.fail("task.normal", "expected a nonzero direction");
  g.normal.normalize();
  spec->params.normal = g.normal;
  {
    auto path = sc.makeMotionReference();
    Reference start(ls.n, ls.r, sc.constraint->sensorDim());
    if (path->evaluate(sc.sim.t0, start) != Status::Ok)
      rd.fail("trajectory", "the pressing path cannot be evaluated at its start");
    g.q_surface = start.q;
    g.p_surface.resize(m);
    g.kin->position(start.q, g.p_surface);
  }
  if (rd.has("task.q_start") == rd.has("task.start_height"))
    rd.fail("task", "expected exactly one of q_start or start_height");
  Vector pose = rd.has("task.q_start")
                    ? rd.vector("task.q_start", ls.n)
                    : g.above(rd, rd.number("task.start_height"),
                              [&](const std::string& w) { rd.fail("task.start_height", w); });
  if (g.height(pose) <= 0.0)
    rd.fail(rd.has("task.q_start") ? "task.q_start" : "task.start_height",
            "expected the tool clear of the surface (it is " + fmt(-g.height(pose)) + " m inside)");
  spec->q_start = pose;

  static const std::set<std::string> allowed = {"kind",     "name",      "duration", "q_target",
                                                "height",   "calibrate", "settle",   "speed",
                                                "distance", "lambda_d"};
  nlohmann::json rec = nlohmann::json::array();
  bool pressing = false;
  for (size_t k = 0; k < list.size(); ++k) {
    const EntryReader e(rd, list[k], k);
    if (!list[k].IsMap()) e.fail("", "expected a map {kind: ..., ...}");
    for (auto it = list[k].begin(); it != list[k].end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (!allowed.count(key))
        e.fail(key,
               "unknown key (expected kind, name, duration, q_target, height, calibrate, "
               "settle, speed, distance, lambda_d)");
    }
    if (!e.has("kind")) e.fail("kind", "missing required key");
    const std::string kind = e.string("kind");
    TaskPhase ph;
    bool known = false;
    for (const auto& [name, kd] : kinds())
      if (name == kind) ph.kind = kd, known = true;
    if (!known)
      e.fail("kind",
             "expected move, excite, hold, approach, ramp, press, release or retract, got '" +
                 kind + "'");
    ph.name = e.has("name") ? e.string("name") : kind;
    ph.duration = e.number("duration", 0.0);
    ph.calibrate = e.boolean("calibrate");
    ph.settle = e.number("settle", 0.0);
    ph.speed = e.number("speed", 0.0);
    ph.distance = e.number("distance", 0.0);
    ph.lambda_d = e.number("lambda_d", 0.0);
    const bool timed = ph.kind != Kind::Excite && ph.kind != Kind::Retract;
    if (timed && !(ph.duration > 0.0)) e.fail("duration", "expected a number > 0");
    if (!timed && e.has("duration"))
      e.fail("duration", "not used by " + kind + " (its length follows from its other keys)");
    if (ph.calibrate && ph.kind != Kind::Move && ph.kind != Kind::Hold)
      e.fail("calibrate", "only move and hold phases calibrate the detector");
    if (ph.settle < 0.0 || (timed && ph.settle >= ph.duration))
      e.fail("settle", "expected 0 <= settle < duration");
    if ((ph.kind == Kind::Approach || ph.kind == Kind::Retract) && !(ph.speed > 0.0))
      e.fail("speed", "expected a number > 0");
    if (ph.kind == Kind::Retract) {
      const NormalMoveParams& rm = spec->params.retract_move;
      const double dmin = 0.5 * ph.speed * (rm.accel_time + rm.stop_time);
      if (!(ph.distance > 0.0 && ph.distance >= dmin))
        e.fail("distance", "expected >= speed (accel_time + stop_time) / 2 = " + fmt(dmin) + " m");
    }
    if (ph.kind == Kind::Ramp && !(ph.lambda_d > 0.0)) e.fail("lambda_d", "expected > 0");
    if (ph.kind == Kind::Release && ph.lambda_d < 0.0) e.fail("lambda_d", "expected >= 0");
    if (ph.kind == Kind::Ramp || ph.kind == Kind::Press) pressing = true;
    if (ph.kind == Kind::Move) {
      if (e.has("q_target") == e.has("height"))
        e.fail("q_target", "expected exactly one of q_target or height");
      ph.q_target = e.has("q_target") ? e.vector("q_target", ls.n)
                                      : g.above(rd, e.number("height", 0.0),
                                                [&](const std::string& w) { e.fail("height", w); });
      pose = ph.q_target;
    } else if (e.has("q_target") || e.has("height")) {
      e.fail(e.has("q_target") ? "q_target" : "height", "only move phases take a target");
    }
    if (ph.kind == Kind::Excite) {
      if (spec->excite) e.fail("kind", "only one excite phase is supported");
      spec->excite = true;
      readExcitation(rd, sc, pose, g, *spec);
    }
    rec.push_back({{"kind", kind},
                   {"name", ph.name},
                   {"duration", ph.duration},
                   {"calibrate", ph.calibrate},
                   {"settle", ph.settle},
                   {"speed", ph.speed},
                   {"distance", ph.distance},
                   {"lambda_d", ph.lambda_d}});
    if (ph.kind == Kind::Move)
      rec.back()["q_target"] =
          std::vector<double>(ph.q_target.data(), ph.q_target.data() + ph.q_target.size());
    spec->params.phases.push_back(std::move(ph));
  }
  if (!pressing) rd.fail("phases", "expected a ramp or press phase");
  rd.record("phases", rec);
  rd.recordVector("task.q_start_effective", spec->q_start);
  sc.phase_task = std::move(spec);
}

void readPayload(const Reader& rd, Scenario& sc) {
  if (!rd.has("payload")) return;
  auto p = std::make_shared<ScenarioPayload>();
  p->payload.mass = rd.number("payload.mass");
  p->payload.com = rd.vector("payload.com", 3);
  p->payload.inertia = rd.matrix("payload.inertia", 3, 3);
  try {
    validatePayload(p->payload);
  } catch (const std::exception& e) {
    rd.fail("payload", e.what());
  }
  // the true theta of arm + payload, for the analytic plant and the reported estimate errors
  try {
    if (const auto* two = dynamic_cast<const TwoLinkModel*>(sc.model.get()))
      p->theta_shift = payloadShift(*two, p->payload);
#ifdef APFC_HAVE_URDF
    if (const auto* chain = dynamic_cast<const rbd::ChainRobotModel*>(sc.model.get()))
      p->theta_shift = payloadShift(*chain, p->payload);
    // with joint friction and armature (robot.joint_dynamics): the rigid part's shift, none of
    // the joints' own terms
    if (const auto* jf = dynamic_cast<const JointFrictionModel*>(sc.model.get()))
      if (const auto* chain = dynamic_cast<const rbd::ChainRobotModel*>(&jf->inner())) {
        p->theta_shift = Vector::Zero(jf->numParameters());
        p->theta_shift.head(jf->numInnerParameters()) = payloadShift(*chain, p->payload);
      }
#endif
  } catch (const std::invalid_argument& e) {
    if (sc.plant != "mujoco") rd.fail("payload", e.what());
  }
  if (sc.plant != "mujoco" && p->theta_shift.size() == 0)
    rd.fail("payload", "this robot model cannot carry a payload on the analytic plant");
  sc.payload = std::move(p);
}

}  // namespace apfc::scenario
