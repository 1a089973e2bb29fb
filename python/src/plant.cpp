// apfc.Plant: a scenario's plant (the analytic constrained plant or MuJoCo) stepped from Python,
// so user code (a disturbance, a filter, a logger) can sit between the controller and the plant.
#include <pybind11/stl.h>

#include "apfc/sim/analytic_plant.hpp"
#include "common.hpp"
#ifdef APFC_HAVE_MUJOCO
#include "apfc/mujoco/mujoco_plant.hpp"
#include "apfc/mujoco/sensed_plant.hpp"
#endif

namespace apfc::python {

namespace {

class PyPlant {
 public:
  explicit PyPlant(ScenarioPtr sc) : sc_(std::move(sc)) {
    try {
      if (sc_->plant == "mujoco") {
#ifdef APFC_HAVE_MUJOCO
        mujoco_ = std::make_unique<MujocoPlant>(*sc_->mujoco, sc_->constraint.get());
        plant_ = std::make_unique<SensedPlant>(*mujoco_);  // the encoders, as runScenario
#else
        throw std::runtime_error("plant: mujoco: this build has no MuJoCo support");
#endif
      } else {
        dyn_ = sc_->makeDynamics();
        plant_ = std::make_unique<AnalyticPlant>(*dyn_, sc_->sim.integrator, sc_->sim.project);
      }
    } catch (const std::exception& e) {
      throw py::value_error(utf8Message(sc_->file + ": " + e.what()));
    }
    tau_.setZero(plant_->nq());
    lambda_.setZero(plant_->numMultipliers());
    check(plant_->reset(sc_->sim.t0, sc_->q0, sc_->qd0), "reset");
  }

  py::tuple reset(const py::object& q0, const py::object& qd0, const py::object& t0) {
    const int n = plant_->nq();
    const Vector q = q0.is_none() ? sc_->q0 : Vector(vectorArg(arrayArg(q0, "q0"), n, "q0"));
    const Vector qd = qd0.is_none() ? sc_->qd0 : Vector(vectorArg(arrayArg(qd0, "qd0"), n, "qd0"));
    tau_.setZero();
    check(plant_->reset(t0.is_none() ? sc_->sim.t0 : t0.cast<double>(), q, qd), "reset");
    return state();
  }

  py::tuple step(const InArray& tau, const py::object& dt) {
    tau_ = vectorArg(tau, plant_->nq(), "tau");
    const double h = dt.is_none() ? sc_->sim.control_period : dt.cast<double>();
    if (!(h > 0.0)) throw py::value_error("dt: expected a step > 0 [s]");
    Status st;
    {
      py::gil_scoped_release release;
      st = plant_->advance(h, tau_);
    }
    check(st, "step");
    return state();
  }

  py::array_t<double> contactForce(const py::object& tau) {
    if (!tau.is_none()) tau_ = vectorArg(arrayArg(tau, "tau"), plant_->nq(), "tau");
    check(plant_->multipliers(tau_, lambda_), "contact_force");
    return toNumpy(lambda_);
  }

  py::tuple state() const { return py::make_tuple(toNumpy(plant_->q()), toNumpy(plant_->qd())); }
  Plant& plant() const { return *plant_; }
  const Vector& tau() const { return tau_; }

 private:
  void check(Status st, const char* what) const {
    if (st == Status::Ok) return;
    std::string msg = std::string("plant ") + what + " at t = " + std::to_string(plant_->time()) +
                      ": " + toString(st);
#ifdef APFC_HAVE_MUJOCO
    if (mujoco_ && mujoco_->lastError()[0] != '\0') msg += ": " + std::string(mujoco_->lastError());
#endif
    throw std::runtime_error(msg);
  }

  ScenarioPtr sc_;  // the plant points into the scenario's model and constraint
  std::unique_ptr<ConstrainedDynamics> dyn_;
#ifdef APFC_HAVE_MUJOCO
  std::unique_ptr<MujocoPlant> mujoco_;
#endif
  std::unique_ptr<Plant> plant_;
  Vector tau_, lambda_;
};

}  // namespace

void bindPlant(py::module_& m) {
  using py::arg;
  py::class_<PyPlant>(m, "Plant", R"doc(
A scenario's plant, stepped from Python with the torque held over each step: the analytic
constrained plant (plant: analytic) or MuJoCo (plant: mujoco; q and qd are then the encoder
readings the controller would see). Starts at the scenario's (q0, qd0) at t0.

    q, qd = plant.step(tau)          # one control period (default) with tau held
    lam = plant.contact_force()      # the true multipliers (N) under the torque held
)doc")
      .def_static(
          "from_scenario",
          [](const ScenarioPtr& sc) {
            if (!sc) throw py::value_error("from_scenario: expected a Scenario, got None");
            return std::make_unique<PyPlant>(sc);
          },
          arg("scenario"), "The scenario's plant. Raises ValueError if it cannot be built.")
      .def("reset", &PyPlant::reset, arg("q0") = py::none(), arg("qd0") = py::none(),
           arg("t0") = py::none(),
           "Sets the state (defaults: the scenario's q0, qd0, t0); returns (q, qd).")
      .def("step", &PyPlant::step, arg("tau"), arg("dt") = py::none(), R"doc(
Advances by dt (default: the scenario's control period) with the joint torque tau (n) held;
returns (q, qd). Raises RuntimeError with the cause on a numerical failure (or, MuJoCo, a lost
contact beyond mujoco.contact_loss_timeout).
)doc")
      .def("contact_force", &PyPlant::contactForce, arg("tau") = py::none(),
           "The true constraint multipliers (r; MuJoCo: the measured normal force) at the current "
           "state under tau (default: the torque of the last step).")
      .def_property_readonly(
          "q", [](const PyPlant& p) { return toNumpy(p.plant().q()); }, "Joint positions now (n).")
      .def_property_readonly(
          "qd", [](const PyPlant& p) { return toNumpy(p.plant().qd()); },
          "Joint velocities now (n).")
      .def_property_readonly(
          "t", [](const PyPlant& p) { return p.plant().time(); }, "Time now [s].")
      .def_property_readonly(
          "steps", [](const PyPlant& p) { return p.plant().steps(); },
          "Integrator (MuJoCo) steps so far.")
      .def_property_readonly(
          "name", [](const PyPlant& p) { return p.plant().name(); },
          "'analytic' or 'mujoco+sensor'.")
      .def_property_readonly(
          "nq", [](const PyPlant& p) { return p.plant().nq(); }, "Number of joints n.")
      .def_property_readonly(
          "num_multipliers", [](const PyPlant& p) { return p.plant().numMultipliers(); },
          "Number of multipliers r.")
      .def(
          "constraint_residual", [](const PyPlant& p) { return p.plant().constraintResidual(); },
          "|Phi(q)|_inf of the current state.");
}

}  // namespace apfc::python
