// The building blocks of a contact task on the analytic two-link arm and the iiwa14 chain: the
// free-space Slotine-Li law (tracking converges, theta_hat identifies under the excitation), the
// free momentum observer (the residual follows an external torque with its lag), the detector's
// threshold rule and hysteresis, the Fourier excitation (rest at both ends, amplitudes, the chosen
// condition number), and the payload's parameter shift against a merged body.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "apfc/constraint/worktable.hpp"
#include "apfc/control/free_space_controller.hpp"
#include "apfc/estimation/contact_detector.hpp"
#include "apfc/estimation/free_momentum_observer.hpp"
#include "apfc/model/payload.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/two_link.hpp"
#include "apfc/trajectory/fourier_excitation.hpp"
#include "apfc/urdf/urdf_loader.hpp"

namespace apfc {
namespace {

TwoLinkModel arm(double g) {
  TwoLinkParams p;
  p.g = g;
  return TwoLinkModel(p, TwoLinkParameterization::Base);
}

// free arm: M qdd = tau + tau_ext - C qd - G, RK-free semi-implicit Euler at dt
struct FreeArm {
  const RobotModel& m;
  Vector theta, q, qd;
  std::unique_ptr<RobotData> d = m.createData();
  void step(const Vector& tau, double dt) {
    Matrix M(2, 2);
    Vector h(2);
    m.mass(theta, q, *d, M);
    m.bias(theta, q, qd, *d, h);
    qd += dt * M.llt().solve(tau - h);
    q += dt * qd;
  }
};

FourierExcitationDesign excitationDesign(const RobotModel& m, Vector q0) {
  FourierExcitationParams p;
  p.q0 = std::move(q0);
  p.amplitude = Vector::Constant(2, 0.6);
  p.period = 4.0;
  return designFourierExcitation(m, p);
}

TEST(FourierExcitation, StartsAndEndsAtRestWithinItsAmplitude) {
  const TwoLinkModel m = arm(9.81);
  Vector q0(2);
  q0 << -0.5, 0.8;
  const auto d = excitationDesign(m, q0);
  FourierExcitation ex(q0, d.a, d.b, 4.0, 2, 1.0);
  Reference ref(2, 0, 0);
  for (double t : {1.0, 5.0, 9.0}) {
    ex.evaluate(t, ref);
    EXPECT_LT((ref.q - q0).norm(), 1e-12) << t;
    EXPECT_LT(ref.qd.norm(), 1e-12) << t;
  }
  double peak = 0.0, fd = 0.0;
  Reference a(2, 0, 0), b(2, 0, 0);
  for (double t = 1.005; t < 9.0; t += 0.01) {
    ex.evaluate(t, ref);
    peak = std::max(peak, (ref.q - q0).cwiseAbs().maxCoeff());
    ex.evaluate(t - 1e-6, a);
    ex.evaluate(t + 1e-6, b);
    fd = std::max(fd,
                  ((b.q - a.q) / 2e-6 - ref.qd).norm() + ((b.qd - a.qd) / 2e-6 - ref.qdd).norm());
  }
  EXPECT_LE(peak, 0.6 + 1e-9);
  EXPECT_GT(peak, 0.55);
  EXPECT_LT(fd, 1e-5);
  // the rule: the chosen candidate is the best of the admissible ones; with gravity all 5 base
  // parameters are identifiable, without it the two gravity columns drop out
  EXPECT_EQ(d.rank, 5);
  EXPECT_EQ(d.identifiable.size(), 5u);
  EXPECT_LE(d.condition, d.worst_condition);
  EXPECT_TRUE(std::isfinite(d.condition));
  const auto d0 = excitationDesign(arm(0.0), q0);
  EXPECT_EQ(d0.identifiable.size(), 3u);
  std::cout << "[ info ] two-link excitation (K = 3, 4 s, amplitude 0.6 rad, 40 candidates): cond "
            << d.condition << " (worst " << d.worst_condition << "), g = 0: cond " << d0.condition
            << " over " << d0.identifiable.size() << " columns\n";
  // deterministic
  const auto again = excitationDesign(m, q0);
  EXPECT_EQ(again.a, d.a);
  EXPECT_EQ(again.condition, d.condition);
}

TEST(FreeSpaceController, TracksAndIdentifiesUnderExcitation) {
  const TwoLinkModel m = arm(9.81);
  Vector q0(2);
  q0 << -0.5, 0.8;
  const auto d = excitationDesign(m, q0);
  FourierExcitation ex(q0, d.a, d.b, 4.0, 5, 0.0);
  FreeSpaceControllerParams p;
  p.K_v = Vector::Constant(2, 20.0);
  p.Lambda = Vector::Constant(2, 10.0);
  p.Gamma = Vector::Constant(5, 0.5);
  p.theta_hat0 = 0.7 * m.parameters();
  FreeSpaceController c(m, p);
  FreeArm plant{m, m.parameters(), q0, Vector::Zero(2)};
  Vector z(5), zd(5), tau(2);
  c.initialState(0.0, z);
  Reference ref(2, 0, 0);
  const double h = 1e-3;
  double e_first = 0.0, e_last = 0.0;
  const double err0 = (z - m.parameters()).norm() / m.parameters().norm();
  for (int k = 0; k < 20000; ++k) {
    const double t = k * h;
    ex.evaluate(t, ref);
    ASSERT_EQ(c.evaluate(t, plant.q, plant.qd, ref, z, tau, zd), Status::Ok);
    c.advance(h, zd, z);
    const double e = (plant.q - ref.q).norm();
    if (t < 4.0) e_first = std::max(e_first, e);
    if (t >= 16.0) e_last = std::max(e_last, e);
    for (int j = 0; j < 10; ++j) plant.step(tau, h / 10);
  }
  const double err = (z - m.parameters()).norm() / m.parameters().norm();
  std::cout << "[ info ] free-space law, 20 s of excitation: max |q - q_d| " << e_first
            << " (first lap), " << e_last << " (last 4 s); theta_hat error " << err0 << " -> "
            << err << "\n";
  EXPECT_LT(e_last, 0.2 * e_first);
  EXPECT_LT(err, 0.25 * err0);
}

TEST(FreeMomentumObserver, ResidualFollowsAnExternalTorque) {
  const TwoLinkModel m = arm(9.81);
  Vector q0(2);
  q0 << -0.5, 0.8;
  PlanarWorktable table({1.0, 1.0}, 0.0);
  auto cd = table.createData();
  FreeMomentumObserver obs(m, 200.0);
  FreeArm plant{m, m.parameters(), q0, Vector::Zero(2)};
  obs.reset(m.parameters(), plant.q, plant.qd);
  Matrix J(1, 2);
  Vector tau(2), h(2);
  auto data = m.createData();
  const double dt = 1e-3;
  double before = 0.0, after = 0.0, at_lag = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    // a slow motion under gravity compensation and a PD hold, and 5 N on the table normal from
    // t = 1 s
    m.gravity(m.parameters(), plant.q, *data, h);
    tau = h + 50.0 * (q0 - plant.q) - 10.0 * plant.qd + Vector::Constant(2, 0.3 * std::sin(k * dt));
    table.jacobian(plant.q, *cd, J);
    const double lambda = k * dt > 1.0 ? 5.0 : 0.0;
    const Vector tau_ext = -J.transpose() * lambda;
    for (int j = 0; j < 10; ++j) plant.step(tau + tau_ext, dt / 10);
    obs.step(m.parameters(), plant.q, plant.qd, tau, dt);
    table.jacobian(plant.q, *cd, J);
    const double est = ContactDetector::normalForce(obs.residual(), J);
    const double t = k * dt;
    if (t < 1.0) before = std::max(before, std::abs(est));
    if (t >= 1.1) after = std::max(after, std::abs(est - 5.0));
    if (std::abs(t - 1.005) < 1e-9) at_lag = est;
  }
  std::cout << "[ info ] free observer K_O = 200: |lambda_hat| " << before
            << " N before the push, error " << after << " N after 0.1 s, " << at_lag
            << " N at 1/K_O\n";
  EXPECT_LT(before, 0.02);
  EXPECT_LT(after, 0.05);
  EXPECT_NEAR(at_lag, 5.0 * (1.0 - std::exp(-1.0)), 0.5);
}

TEST(ContactDetector, ThresholdRuleAndHysteresis) {
  ContactDetector det;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.7, 0.1);
  det.beginCalibration();
  for (int i = 0; i < 5000; ++i) det.addCalibrationSample(noise(rng));
  ASSERT_TRUE(det.calibrate());
  EXPECT_NEAR(det.bias(), 0.7, 0.01);
  EXPECT_NEAR(det.noiseStd(), 0.1, 0.005);
  EXPECT_NEAR(det.onThreshold(), 6.0 * det.noiseStd(), 1e-12);
  EXPECT_NEAR(det.offThreshold(), 3.0 * det.noiseStd(), 1e-12);
  int events = 0;
  for (int i = 0; i < 100000; ++i)
    events += det.update(i * 1e-3, noise(rng)) != ContactDetector::Event::None;
  EXPECT_EQ(events, 0);
  // rising force: contact the first sample above bias + on; release only below bias + off
  EXPECT_EQ(det.update(1.0, 0.7 + 0.5), ContactDetector::Event::None);
  EXPECT_EQ(det.update(1.001, 0.7 + 0.61), ContactDetector::Event::Contact);
  EXPECT_EQ(det.update(1.002, 0.7 + 0.35), ContactDetector::Event::None);
  EXPECT_EQ(det.update(1.003, 0.7 + 0.29), ContactDetector::Event::Release);
  EXPECT_DOUBLE_EQ(det.lastContactTime(), 1.001);
  EXPECT_DOUBLE_EQ(det.lastReleaseTime(), 1.003);
  ContactDetectorParams bad;
  bad.k_on = 2.0;
  EXPECT_THROW(ContactDetector{bad}, std::invalid_argument);
}

TEST(Payload, TwoLinkShiftEqualsTheMergedLink) {
  const TwoLinkModel m = arm(9.81);
  Payload p;
  p.mass = 0.4;
  p.com = Eigen::Vector3d(0.03, 0.0, 0.01);
  p.inertia = Eigen::Vector3d(1e-3, 2e-3, 2.5e-3).asDiagonal();
  // link 2 + payload as one link: mass, centre on the axis, inertia about the centre
  TwoLinkParams q;
  q.g = 9.81;
  const double x = 1.0 + 0.03, m2 = 1.0 + 0.4;
  q.m2 = m2;
  q.lc2 = (0.5 + 0.4 * x) / m2;
  q.I2 = 1.0 / 12.0 + 1.0 * std::pow(0.5 - q.lc2, 2) + 2.5e-3 + 0.4 * std::pow(x - q.lc2, 2);
  const TwoLinkModel merged(q, TwoLinkParameterization::Base);
  const Vector shifted = m.parameters() + payloadShift(m, p);
  EXPECT_LT((shifted - merged.parameters()).norm(), 1e-12);
  p.com.y() = 0.01;
  EXPECT_THROW(payloadShift(m, p), std::invalid_argument);
  EXPECT_THROW(payloadShift(TwoLinkModel(q, TwoLinkParameterization::Masses), Payload{}),
               std::invalid_argument);
}

TEST(Payload, ChainShiftEqualsTheMergedBody) {
  auto chain = std::make_shared<rbd::Chain>(
      urdf::loadChainFromUrdf(std::string(APFC_SOURCE_DIR) + "/models/iiwa14.urdf"));
  const Eigen::Vector3d g(0, 0, -9.81);
  Payload p;
  p.mass = 2.0;
  p.com = Eigen::Vector3d(0.01, -0.02, 0.04);
  p.inertia << 4e-3, 1e-4, 0, 1e-4, 5e-3, 0, 0, 0, 3e-3;
  // the same chain with the payload welded to its last body
  std::vector<rbd::Body> bodies = chain->bodies();
  rbd::Body b;
  b.mass = p.mass;
  b.com = p.com;
  b.inertia = p.inertia;
  bodies.back() = rbd::mergeBodies(bodies.back(), rbd::transformBody(b, chain->tipOffset()));
  auto heavy = std::make_shared<rbd::Chain>(chain->joints(), bodies, chain->tipOffset());
  for (auto kind : {rbd::Parameterisation::Full, rbd::Parameterisation::Base}) {
    rbd::ChainRobotModelOptions o;
    o.parameterisation = kind;
    const rbd::ChainRobotModel a(chain, g, o), h(heavy, g, o);
    const Vector theta = a.parameters() + payloadShift(a, p);
    auto da = a.createData();
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    double worst = 0.0;
    for (int k = 0; k < 10; ++k) {
      Vector q(7), qd(7);
      for (int i = 0; i < 7; ++i) q[i] = u(rng), qd[i] = u(rng);
      Matrix Ma(7, 7), Mh(7, 7);
      Vector ha(7), hh(7);
      a.mass(theta, q, *da, Ma);
      h.mass(h.parameters(), q, *da, Mh);
      a.bias(theta, q, qd, *da, ha);
      h.bias(h.parameters(), q, qd, *da, hh);
      worst = std::max(worst, (Ma - Mh).norm() / Mh.norm() + (ha - hh).norm() / hh.norm());
    }
    EXPECT_LT(worst, 1e-12);
  }
}

}  // namespace
}  // namespace apfc
