// apfc.Model: a robot's rigid-body dynamics (eq. 15) and kinematics, from a URDF or the paper's
// two-link arm (eq. 60), evaluated on numpy arrays.
#include <pybind11/stl.h>

#include <cmath>

#include "apfc/model/two_link.hpp"
#include "common.hpp"
#ifdef APFC_HAVE_URDF
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/kinematics.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "apfc/urdf/urdf_loader.hpp"
#endif

namespace apfc::python {

namespace {

class PyModel {
 public:
  // owner: what keeps model alive (the model itself, or the scenario holding it)
  PyModel(std::shared_ptr<const RobotModel> model) : model_(std::move(model)) {
    data_ = model_->createData();
    n_ = model_->nq();
    l_ = model_->numParameters();
#ifdef APFC_HAVE_URDF
    chain_model_ = dynamic_cast<const rbd::ChainRobotModel*>(model_.get());
    if (chain_model_) cdata_ = std::make_unique<rbd::ChainData>(chain_model_->chain());
#endif
    two_link_ = dynamic_cast<const TwoLinkModel*>(model_.get());
  }

  int nq() const { return n_; }
  int numParameters() const { return l_; }

  py::array_t<double> mass(const InArray& q, const py::object& theta) {
    Matrix M(n_, n_);
    model_->mass(th(theta), vectorArg(q, n_, "q"), *data_, M);
    return toNumpy(M);
  }
  py::array_t<double> coriolis(const InArray& q, const InArray& qd, const py::object& theta) {
    Matrix C(n_, n_);
    model_->coriolis(th(theta), vectorArg(q, n_, "q"), vectorArg(qd, n_, "qd"), *data_, C);
    return toNumpy(C);
  }
  py::array_t<double> gravity(const InArray& q, const py::object& theta) {
    Vector G(n_);
    model_->gravity(th(theta), vectorArg(q, n_, "q"), *data_, G);
    return toNumpy(G);
  }
  // tau = M qdd + C qd + G (eq. 15 without contact and disturbance)
  py::array_t<double> rnea(const InArray& q, const InArray& qd, const InArray& qdd,
                           const py::object& theta) {
    const auto qv = vectorArg(q, n_, "q"), qdv = vectorArg(qd, n_, "qd"),
               qddv = vectorArg(qdd, n_, "qdd");
    Vector tau(n_);
#ifdef APFC_HAVE_URDF
    if (chain_model_ && chain_model_->options().parameterisation == rbd::Parameterisation::Full &&
        !chain_model_->options().friction) {
      // the recursive Newton-Euler algorithm itself (theta is the full inertial vector)
      rbd::rnea(chain_model_->chain(), *cdata_, th(theta), qv, qdv, qddv,
                chain_model_->gravityVector(), tau);
      return toNumpy(tau);
    }
#endif
    Matrix M(n_, n_);
    Vector h(n_);
    const auto t = th(theta);
    model_->mass(t, qv, *data_, M);
    model_->bias(t, qv, qdv, *data_, h);
    tau.noalias() = M * qddv + h;
    return toNumpy(tau);
  }
  py::array_t<double> regressor(const InArray& q, const InArray& qd, const InArray& qr_d,
                                const InArray& qr_dd) {
    Matrix Y(n_, l_);
    model_->regressor(vectorArg(q, n_, "q"), vectorArg(qd, n_, "qd"), vectorArg(qr_d, n_, "qr_d"),
                      vectorArg(qr_dd, n_, "qr_dd"), *data_, Y);
    return toNumpy(Y);
  }
  // Tip Jacobian (6 x n): linear velocity of the tip point, then angular velocity (base frame).
  py::array_t<double> jacobian(const InArray& q) {
    const auto qv = vectorArg(q, n_, "q");
    Matrix J = Matrix::Zero(6, n_);
#ifdef APFC_HAVE_URDF
    if (chain_model_) {
      rbd::tipJacobian(chain_model_->chain(), *cdata_, qv, J);
      return toNumpy(J);
    }
#endif
    if (!two_link_) throw py::value_error("jacobian: this model has no kinematics");
    const TwoLinkParams& p = two_link_->params();
    const double s1 = std::sin(qv[0]), c1 = std::cos(qv[0]);
    const double s12 = std::sin(qv[0] + qv[1]), c12 = std::cos(qv[0] + qv[1]);
    J(0, 0) = -p.l1 * s1 - p.l2 * s12;
    J(0, 1) = -p.l2 * s12;
    J(1, 0) = p.l1 * c1 + p.l2 * c12;
    J(1, 1) = p.l2 * c12;
    J(5, 0) = J(5, 1) = 1.0;  // both joints turn about the plane's normal z
    return toNumpy(J);
  }
  // Tip point (3) in the base frame.
  py::array_t<double> tipPosition(const InArray& q) {
    const auto qv = vectorArg(q, n_, "q");
    Vector p = Vector::Zero(3);
#ifdef APFC_HAVE_URDF
    if (chain_model_) {
      p = rbd::forwardKinematics(chain_model_->chain(), *cdata_, qv).p;
      return toNumpy(p);
    }
#endif
    if (!two_link_) throw py::value_error("tip_position: this model has no kinematics");
    const TwoLinkParams& tp = two_link_->params();
    p[0] = tp.l1 * std::cos(qv[0]) + tp.l2 * std::cos(qv[0] + qv[1]);
    p[1] = tp.l1 * std::sin(qv[0]) + tp.l2 * std::sin(qv[0] + qv[1]);
    return toNumpy(p);
  }
  py::array_t<double> parameters() const { return toNumpy(model_->parameters()); }
  std::vector<std::string> parameterNames() const { return model_->parameterNames(); }

 private:
  // theta, or the model's nominal parameters for None
  Vector th(const py::object& theta) const {
    if (theta.is_none()) return model_->parameters();
    return vectorArg(arrayArg(theta, "theta"), l_, "theta");
  }

  std::shared_ptr<const RobotModel> model_;
  std::unique_ptr<RobotData> data_;
  int n_ = 0, l_ = 0;
  const TwoLinkModel* two_link_ = nullptr;
#ifdef APFC_HAVE_URDF
  const rbd::ChainRobotModel* chain_model_ = nullptr;
  std::unique_ptr<rbd::ChainData> cdata_;
#endif
};

PyModel fromUrdf(const py::object& file, const py::object& base, const py::object& tip,
                 const std::vector<double>& gravity, const std::string& parameterization) {
#ifdef APFC_HAVE_URDF
  const std::string path = pathArg(file);
  if (gravity.size() != 3) throw py::value_error("gravity: expected gx, gy, gz");
  if (parameterization != "full" && parameterization != "base")
    throw py::value_error("parameterization: expected 'full' or 'base', got '" + parameterization +
                          "'");
  std::shared_ptr<const rbd::Chain> chain;
  const std::string b = base.is_none() ? "" : base.cast<std::string>();
  const std::string t = tip.is_none() ? "" : tip.cast<std::string>();
  try {
    chain = std::make_shared<const rbd::Chain>(urdf::loadChainFromUrdf(path, b, t));
  } catch (const std::exception& e) {
    throw py::value_error(utf8Message(e.what()));  // "<file>: <element>: <what was expected>"
  }
  rbd::ChainRobotModelOptions mo;
  mo.parameterisation =
      parameterization == "full" ? rbd::Parameterisation::Full : rbd::Parameterisation::Base;
  const Eigen::Vector3d g(gravity[0], gravity[1], gravity[2]);
  try {
    return PyModel(std::make_shared<const rbd::ChainRobotModel>(chain, g, mo));
  } catch (const std::exception& e) {
    throw std::runtime_error(utf8Message(path + ": base parameters: " + e.what()));
  }
#else
  (void)file, (void)base, (void)tip, (void)gravity, (void)parameterization;
  throw py::value_error("Model.from_urdf: this build has no URDF support");
#endif
}

PyModel twoLink(double m1, double m2, double l1, double l2, const py::object& lc1,
                const py::object& lc2, const py::object& I1, const py::object& I2, double g,
                const std::string& parameterization) {
  TwoLinkParams p;
  p.m1 = m1, p.m2 = m2, p.l1 = l1, p.l2 = l2, p.g = g;
  p.lc1 = lc1.is_none() ? l1 / 2 : lc1.cast<double>();
  p.lc2 = lc2.is_none() ? l2 / 2 : lc2.cast<double>();
  p.I1 = I1.is_none() ? m1 * l1 * l1 / 12 : I1.cast<double>();  // uniform rods by default
  p.I2 = I2.is_none() ? m2 * l2 * l2 / 12 : I2.cast<double>();
  for (double v : {m1, m2, l1, l2})
    if (!(v > 0.0) || !std::isfinite(v))
      throw py::value_error("two_link: expected masses and lengths > 0");
  if (!(p.I1 >= 0.0) || !(p.I2 >= 0.0)) throw py::value_error("two_link: expected inertias >= 0");
  if (parameterization != "masses" && parameterization != "base")
    throw py::value_error("parameterization: expected 'masses' or 'base', got '" +
                          parameterization + "'");
  return PyModel(std::make_shared<const TwoLinkModel>(p, parameterization == "masses"
                                                             ? TwoLinkParameterization::Masses
                                                             : TwoLinkParameterization::Base));
}

}  // namespace

void bindModel(py::module_& m) {
  using py::arg;
  const auto none = py::none();
  py::class_<PyModel>(m, "Model", R"doc(
Rigid-robot dynamics, linear in the parameters theta (paper section III, eq. 15):
tau = M(q) qdd + C(q, qd) qd + G(q) = Y(q, qd, qd, qdd) theta.
Every method takes and returns numpy arrays; theta=None means the nominal parameters.
)doc")
      .def_static("from_urdf", &fromUrdf, arg("path"), arg("base") = none, arg("tip") = none,
                  arg("gravity") = std::vector<double>{0.0, 0.0, -9.81},
                  arg("parameterization") = "full", R"doc(
The serial chain of a URDF from link `base` (default: the root) to link `tip` (default: the
single leaf), gravity (3) in the base frame. parameterization: 'full' (10 inertial parameters per
body) or 'base' (the identifiable base parameters). Raises ValueError with the loader's message.
)doc")
      .def_static("two_link", &twoLink, arg("m1") = 1.0, arg("m2") = 1.0, arg("l1") = 1.0,
                  arg("l2") = 1.0, arg("lc1") = none, arg("lc2") = none, arg("I1") = none,
                  arg("I2") = none, arg("g") = 0.0, arg("parameterization") = "masses", R"doc(
The paper's planar two-link arm (eq. 60). lc defaults to l/2, I to m l^2 / 12 (uniform rods);
g is gravity along -y of the plane. parameterization: 'masses' (theta = [m1, m2]) or 'base'.
)doc")
      .def_property_readonly("nq", &PyModel::nq, "Number of joints n.")
      .def_property_readonly("num_parameters", &PyModel::numParameters, "Length l of theta.")
      .def_property_readonly("parameters", &PyModel::parameters, "Nominal theta (l).")
      .def_property_readonly("parameter_names", &PyModel::parameterNames, "A name per theta entry.")
      .def("mass", &PyModel::mass, arg("q"), arg("theta") = none, "Inertia matrix M(q) (n x n).")
      .def("coriolis", &PyModel::coriolis, arg("q"), arg("qd"), arg("theta") = none,
           "Coriolis matrix C(q, qd) (n x n), Mdot - 2C skew-symmetric.")
      .def("gravity", &PyModel::gravity, arg("q"), arg("theta") = none, "Gravity torque G(q) (n).")
      .def("rnea", &PyModel::rnea, arg("q"), arg("qd"), arg("qdd"), arg("theta") = none,
           "Inverse dynamics tau = M qdd + C qd + G (n); recursive Newton-Euler for URDF chains.")
      .def("regressor", &PyModel::regressor, arg("q"), arg("qd"), arg("qr_d"), arg("qr_dd"),
           "Slotine-Li regressor Y (n x l): Y theta = M qr_dd + C(q, qd) qr_d + G.")
      .def("jacobian", &PyModel::jacobian, arg("q"),
           "Tip Jacobian (6 x n): linear velocity of the tip point, then angular velocity.")
      .def("tip_position", &PyModel::tipPosition, arg("q"), "Tip point (3) in the base frame.");

  // the scenario's robot (true parameters), sharing the scenario
  m.def(
      "_scenario_model",
      [](const ScenarioPtr& sc) {
        if (!sc) throw py::value_error("model: expected a Scenario, got None");
        return PyModel(std::shared_ptr<const RobotModel>(sc, sc->model.get()));
      },
      arg("scenario"));
}

}  // namespace apfc::python
