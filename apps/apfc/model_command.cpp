#include "model_command.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <utility>

#ifdef APFC_HAVE_URDF
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/kinematics.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "apfc/urdf/urdf_loader.hpp"
#endif

namespace apfc::cli {

namespace {

nlohmann::json matrixJson(const Eigen::MatrixXd& A) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < A.rows(); ++i) {
    std::vector<double> row(static_cast<size_t>(A.cols()));
    for (int j = 0; j < A.cols(); ++j) row[static_cast<size_t>(j)] = A(i, j);
    rows.push_back(row);
  }
  return rows;
}

std::vector<double> vec(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// "" when every value is finite, else the message naming the option and the entry.
std::string nonFinite(const std::vector<double>& v, const char* name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      return std::string("apfc: model: ") + name + ": entry " + std::to_string(i + 1) +
             " is not a finite number";
  return "";
}

}  // namespace

CLI::App* addModelCommand(CLI::App& app, ModelRequest& req) {
  auto* model = app.add_subcommand(
      "model",
      "Print a URDF chain's M, C, C qd, G, RNEA torque, tip Jacobian and regressor at "
      "one state as JSON (to check a URDF against another tool)");
  model->add_option("--urdf", req.urdf, "URDF file")->required();
  model->add_option("--base", req.base, "Base link (default: the URDF's root link)");
  model->add_option("--tip", req.tip, "Tip link (default: the single leaf)");
  model->add_option("--gravity", req.gravity, "Gravity gx,gy,gz in the base frame [m/s^2]")
      ->delimiter(',')
      ->expected(3);
  model->add_option("--q", req.q, "Joint positions q1,...,qn [rad or m]")
      ->delimiter(',')
      ->required();
  model->add_option("--qd", req.qd, "Joint velocities (default 0)")->delimiter(',');
  model->add_option("--qdd", req.qdd, "Joint accelerations: adds tau_rnea")->delimiter(',');
  return model;
}

int modelCommand(const ModelRequest& req) {
  for (const auto& [v, name] : {std::pair{&req.gravity, "--gravity"}, std::pair{&req.q, "--q"},
                                std::pair{&req.qd, "--qd"}, std::pair{&req.qdd, "--qdd"}}) {
    const std::string err = nonFinite(*v, name);
    if (!err.empty()) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 2;
    }
  }
#ifdef APFC_HAVE_URDF
  std::shared_ptr<const rbd::Chain> chain;
  try {
    chain =
        std::make_shared<const rbd::Chain>(urdf::loadChainFromUrdf(req.urdf, req.base, req.tip));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apfc: %s\n", e.what());
    return 2;
  }
  const int n = chain->nq();
  auto sized = [&](const std::vector<double>& v, const char* name, bool required) {
    if (v.empty() && !required) return Eigen::VectorXd(Eigen::VectorXd::Zero(n));
    if (static_cast<int>(v.size()) != n) {
      std::fprintf(stderr,
                   "apfc: model: %s: expected %d comma-separated values (the chain %s -> %s has %d "
                   "joints), got %zu\n",
                   name, n, chain->baseName().c_str(), chain->tipName().c_str(), n, v.size());
      return Eigen::VectorXd();
    }
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), n));
  };
  if (req.gravity.size() != 3) {
    std::fprintf(stderr, "apfc: model: --gravity: expected gx,gy,gz\n");
    return 2;
  }
  const Eigen::VectorXd q = sized(req.q, "--q", true), qd = sized(req.qd, "--qd", false);
  if (q.size() != n || qd.size() != n) return 2;
  Eigen::VectorXd qdd;
  if (!req.qdd.empty()) {
    qdd = sized(req.qdd, "--qdd", true);
    if (qdd.size() != n) return 2;
  }
  const Eigen::Vector3d g(req.gravity[0], req.gravity[1], req.gravity[2]);
  rbd::ChainRobotModel model(chain, g, {});
  auto data = model.createData();
  const Eigen::VectorXd& theta = model.parameters();
  Eigen::MatrixXd M(n, n), C(n, n), Y(n, model.numParameters()), J(6, n);
  Eigen::VectorXd G(n), h(n);
  model.mass(theta, q, *data, M);
  model.coriolis(theta, q, qd, *data, C);
  model.gravity(theta, q, *data, G);
  model.bias(theta, q, qd, *data, h);
  const Eigen::VectorXd qdd_or_zero =
      qdd.size() == n ? qdd : Eigen::VectorXd(Eigen::VectorXd::Zero(n));
  model.regressor(q, qd, qd, qdd_or_zero, *data, Y);
  rbd::ChainData cd(*chain);
  rbd::tipJacobian(*chain, cd, q, J);
  nlohmann::json out;
  out["urdf"] = req.urdf;
  out["base"] = chain->baseName();
  out["tip"] = chain->tipName();
  out["n"] = n;
  out["gravity"] = req.gravity;
  out["q"] = vec(q);
  out["qd"] = vec(qd);
  out["M"] = matrixJson(M);
  out["C"] = matrixJson(C);
  out["Cqd"] = vec(C * qd);
  out["G"] = vec(G);
  if (qdd.size() == n) {
    Eigen::VectorXd tau(n);
    rbd::rnea(*chain, cd, chain->inertialParameters(), q, qd, qdd, g, tau);
    out["qdd"] = vec(qdd);
    out["tau_rnea"] = vec(tau);
  }
  out["J_tip"] = matrixJson(J);
  out["J_tip_rows"] = "linear velocity (3) then angular velocity (3), base frame";
  out["regressor"] = matrixJson(Y);
  out["regressor_arguments"] =
      "Y(q, qd, qr_d = qd, qr_dd = qdd or 0): Y parameters = M qdd + C qd + G";
  out["parameters"] = vec(theta);
  out["parameter_names"] = model.parameterNames();
  std::cout << out.dump(2) << "\n";
  return 0;
#else
  (void)req;
  std::fprintf(stderr, "apfc: model: this build has no URDF support\n");
  return 2;
#endif
}

}  // namespace apfc::cli
