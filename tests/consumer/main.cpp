// Uses the installed headers and library: builds the paper's arm and controller, runs 100 samples.
#include <apfc/constraint/worktable.hpp>
#include <apfc/control/paper_controller.hpp>
#include <apfc/model/two_link.hpp>
#include <cstdio>

int main() {
  apfc::TwoLinkModel model(apfc::TwoLinkParams{}, apfc::TwoLinkParameterization::Masses);
  apfc::PlanarWorktable table({1.0, 1.0}, 0.0);
  apfc::PaperControllerParams p;
  p.K_v = 30 * Eigen::MatrixXd::Identity(2, 2);
  p.P = 3 * Eigen::MatrixXd::Identity(2, 2);
  p.K_f = Eigen::MatrixXd::Identity(2, 2);
  p.Gamma1 = 10 * Eigen::MatrixXd::Identity(2, 2);
  p.Gamma3 = 10 * Eigen::MatrixXd::Identity(2, 2);
  p.B = Eigen::MatrixXd::Identity(2, 2);
  p.theta_hat0 = Eigen::VectorXd::Constant(2, 0.5);
  apfc::PaperController c(model, table, p);
  apfc::SampledController s(c, 1e-3);
  apfc::Reference ref(2, 1, 2);
  ref.lambda_d << 6.0;
  Eigen::VectorXd q(2), qd = Eigen::VectorXd::Zero(2), tau(2);
  q << 0.1, -0.2;
  for (int k = 0; k < 100; ++k)
    if (s.update(1e-3 * k, q, qd, ref, tau) != apfc::Status::Ok) return 1;
  std::printf("tau = [%g, %g]\n", tau[0], tau[1]);
  return tau.allFinite() ? 0 : 1;
}
