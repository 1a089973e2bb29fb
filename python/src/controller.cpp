// apfc.Controller: a scenario's controller run at its sample period (SampledController) from the
// user's own loop, the reference evaluated at each call.
#include <pybind11/stl.h>

#include "common.hpp"

namespace apfc::python {

namespace {

class PyController {
 public:
  PyController(ScenarioPtr sc, double period) : sc_(std::move(sc)) {
    if (!(period > 0.0)) throw py::value_error("period: expected a sample period > 0 [s]");
    try {
      c_ = sc_->makeController();
      refgen_ = sc_->makeReference();
    } catch (const std::exception& e) {
      throw py::value_error(utf8Message(sc_->file + ": " + e.what()));
    }
    ref_ = sc_->ref_template;
    s_ = std::make_unique<SampledController>(*c_, period);
    tau_.setZero(c_->nq());
    theta_.setZero(c_->numParameters());
    configure(sc_->q0, sc_->qd0, sc_->sim.t0);
  }

  void reset(const py::object& q0, const py::object& qd0, const py::object& t0) {
    const int n = c_->nq();
    const Vector q = q0.is_none() ? sc_->q0 : Vector(vectorArg(arrayArg(q0, "q0"), n, "q0"));
    const Vector qd = qd0.is_none() ? sc_->qd0 : Vector(vectorArg(arrayArg(qd0, "qd0"), n, "qd0"));
    configure(q, qd, t0.is_none() ? sc_->sim.t0 : t0.cast<double>());
  }

  py::array_t<double> update(double t, const py::handle& q, const py::handle& qd) {
    const int n = c_->nq();
    const auto qv = vectorArgFast(q, n, "q", qbuf_);
    const auto qdv = vectorArgFast(qd, n, "qd", qdbuf_);
    py::array_t<double> out(n);
    Eigen::Map<Vector> tau(out.mutable_data(), n);
    status_ = refgen_->evaluate(t, ref_);
    if (status_ == Status::Ok) status_ = s_->update(t, qv, qdv, ref_, tau);
    if (status_ != Status::Ok)
      throw std::runtime_error("controller: " + std::string(toString(status_)) +
                               " at t = " + std::to_string(t));
    return out;
  }

  void setForce(const InArray& lambda) {
    c_->setForceMeasurement(vectorArg(lambda, c_->numMultipliers(), "force"));
  }

  py::array_t<double> thetaHat() {
    c_->thetaHat(s_->state(), theta_);
    return toNumpy(theta_);
  }
  py::dict signals() const {
    const auto names = c_->signalNames();
    Vector v(static_cast<Eigen::Index>(names.size()));
    c_->signals(v);
    py::dict d;
    for (size_t i = 0; i < names.size(); ++i)
      d[py::str(names[i])] = v[static_cast<Eigen::Index>(i)];
    return d;
  }
  py::dict reference() const {
    py::dict d;
    d["q"] = toNumpy(ref_.q);
    d["qd"] = toNumpy(ref_.qd);
    d["qdd"] = toNumpy(ref_.qdd);
    d["lambda_d"] = toNumpy(ref_.lambda_d);
    return d;
  }

  const Controller& c() const { return *c_; }
  const SampledController& sampled() const { return *s_; }
  Status status() const { return status_; }

 private:
  // As runScenario: observers and filters start from the initial state, z from t0.
  void configure(const Vector& q0, const Vector& qd0, double t0) {
    if (auto* paper = dynamic_cast<PaperController*>(c_.get())) {
      try {
        paper->setInitialJointState(q0, qd0);
      } catch (const std::exception& e) {
        throw py::value_error(utf8Message(std::string("reset: ") + e.what()));
      }
    }
    s_->reset(t0);
    status_ = Status::Ok;
  }

  ScenarioPtr sc_;  // the controller points into the scenario's model and constraint
  std::unique_ptr<Controller> c_;
  std::unique_ptr<ReferenceGenerator> refgen_;
  Reference ref_;
  std::unique_ptr<SampledController> s_;
  Status status_ = Status::Ok;
  Vector tau_, theta_, qbuf_, qdbuf_;  // qbuf_, qdbuf_: copies of inputs that are not float64
};

}  // namespace

void bindController(py::module_& m) {
  using py::arg;
  py::class_<PyController>(m, "Controller", R"doc(
A scenario's control law run at a fixed sample period (the adaptive laws integrated over each
sample, the torque held in between), for a loop of your own:

    ctrl = apfc.Controller.from_scenario(sc)
    ctrl.reset(q0, qd0)
    tau = ctrl.update(t, q, qd)      # every period, t = t0 + k * period

update() evaluates the scenario's reference at t. Laws with a force sensor (adaptive_sensor,
impedance) read the force set by ``set_force`` (or ``force = ...``) before each update.
)doc")
      .def_static(
          "from_scenario",
          [](const ScenarioPtr& sc, const py::object& period) {
            if (!sc) throw py::value_error("from_scenario: expected a Scenario, got None");
            return PyController(sc,
                                period.is_none() ? sc->sim.control_period : period.cast<double>());
          },
          arg("scenario"), arg("period") = py::none(),
          "The scenario's controller at period [s] (default: simulation.control_rate's period).")
      .def("reset", &PyController::reset, arg("q0") = py::none(), arg("qd0") = py::none(),
           arg("t0") = py::none(),
           "Resets the state to the initial state at t0 (defaults: the scenario's q0, qd0, t0); "
           "observers start from (q0, qd0).")
      .def("update", &PyController::update, arg("t"), arg("q"), arg("qd"), R"doc(
One control sample at time t on the joint reading (q, qd), n each: the torque tau (n) to hold
over [t, t + period); the state advances to t + period. Raises RuntimeError with the cause on a
numerical failure (NaN, singular constraint, ...), ValueError on wrong sizes.
)doc")
      .def("set_force", &PyController::setForce, arg("force"),
           "The force reading (multipliers, r) for the next update (sensor-based laws).")
      .def_property(
          "force", [](const PyController&) { return py::none(); }, &PyController::setForce,
          "Write-only: the force reading (r) for the next update (sensor-based laws).")
      .def_property_readonly(
          "uses_force", [](const PyController& p) { return p.c().usesForceMeasurement(); },
          "True when the law reads a force measurement.")
      .def_property_readonly(
          "lambda_hat", [](const PyController& p) { return toNumpy(p.c().lambdaHat()); },
          "The multiplier estimate of the last update (r).")
      .def_property_readonly(
          "lambda_d", [](const PyController& p) { return toNumpy(p.c().lambdaDesired()); },
          "The desired multipliers of the last update (r).")
      .def_property_readonly("theta_hat", &PyController::thetaHat,
                             "The parameter estimate in the state now (after the last update: "
                             "what the next update starts from), l.")
      .def_property_readonly(
          "actuator_torque", [](const PyController& p) { return toNumpy(p.c().actuatorTorque()); },
          "Gamma = B^-1 tau of the last update (n).")
      .def_property_readonly(
          "status",
          [](const PyController& p) {
            return p.status() == Status::Ok ? std::string("ok") : toString(p.status());
          },
          "'ok' or the failure of the last update.")
      .def_property_readonly(
          "state", [](const PyController& p) { return toNumpy(p.sampled().state()); },
          "The controller state z.")
      .def_property_readonly("signals", &PyController::signals,
                             "The law's named signals of the last update (dict).")
      .def_property_readonly("reference", &PyController::reference,
                             "The reference of the last update: q, qd, qdd, lambda_d.")
      .def_property_readonly(
          "period", [](const PyController& p) { return p.sampled().period(); },
          "Sample period [s].")
      .def_property_readonly(
          "nq", [](const PyController& p) { return p.c().nq(); }, "Number of joints n.")
      .def_property_readonly(
          "num_multipliers", [](const PyController& p) { return p.c().numMultipliers(); },
          "Number of multipliers r.")
      .def_property_readonly(
          "num_parameters", [](const PyController& p) { return p.c().numParameters(); },
          "Length l of theta_hat.");
}

}  // namespace apfc::python
