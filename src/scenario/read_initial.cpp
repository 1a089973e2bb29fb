// initial.*: the initial state, completed or projected onto the manifold (initial_state.hpp).
#include "apfc/scenario/initial_state.hpp"
#include "component_readers.hpp"

namespace apfc::scenario {

void readInitial(const Reader& rd, Scenario& sc, const LoadState& ls) {
  const int n = ls.n, r = ls.r;
  const bool from_ref = rd.boolean("initial.from_reference");
  if (rd.has("initial.q"))
    sc.q0 = rd.vector("initial.q", n);
  else if (from_ref)
    sc.q0 = Vector::Zero(n);
  else
    rd.fail("initial.q", "missing required key");
  sc.qd0 = rd.has("initial.qd") ? rd.vector("initial.qd", n) : Vector::Zero(n);
  if (!rd.has("initial.qd")) rd.recordVector("initial.qd", sc.qd0);
  InitialStateOptions o;
  o.complete = rd.boolean("initial.complete");
  o.project = rd.boolean("initial.project");
  o.tolerance = rd.number("initial.tolerance");
  const bool task = sc.trajectory_type == "task";
  if (task) sc.posture = rd.has("trajectory.posture") ? rd.vector("trajectory.posture", n) : sc.q0;
  // without initial.q a task's inverse kinematics starts from its posture, not from q = 0
  const Vector seed = task && !rd.has("initial.q") ? sc.posture : sc.q0;
  sc.q_guess = rd.has("trajectory.q_guess") ? rd.vector("trajectory.q_guess", n) : seed;
  checkIkGridSize(rd, sc);
  if (from_ref) {
    // at rest at q_d(t0)
    std::unique_ptr<ReferenceGenerator> gen;
    try {
      gen = sc.makeReference();
    } catch (const std::exception& e) {
      rd.fail("trajectory", e.what());
    }
    Reference ref(n, r, sc.constraint->sensorDim());
    if (gen->evaluate(sc.sim.t0, ref) != Status::Ok)
      rd.fail("trajectory", "the desired motion cannot be evaluated at t0");
    sc.q0 = ref.q;
    sc.qd0.setZero();
  } else {
    // a task trajectory has no independent joints: its state is projected, not completed
    const bool joint = sc.trajectory_type == "joint";
    const auto res = configureInitialState(
        *sc.constraint, joint ? sc.independent : std::vector<int>{}, sc.laws, o, sc.q0, sc.qd0);
    if (!res.ok) rd.fail("initial." + res.key, res.message);
  }
  rd.recordVector("initial.q_effective", sc.q0);
  rd.recordVector("initial.qd_effective", sc.qd0);
}

}  // namespace apfc::scenario
