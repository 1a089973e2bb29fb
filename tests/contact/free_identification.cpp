// The least-squares identification in free motion (estimation/free_identification.hpp) on the
// analytic two-link arm: over an excitation the filtered momentum regressor recovers the true
// parameters from a 30 % wrong prior, with any applied torque, and refuses to solve without data.
#include "apfc/estimation/free_identification.hpp"

#include <gtest/gtest.h>

#include "apfc/model/two_link.hpp"
#include "apfc/trajectory/fourier_excitation.hpp"

namespace apfc {
namespace {

TEST(FreeIdentification, RecoversThetaOverAnExcitation) {
  TwoLinkParams tp;
  tp.g = 9.81;
  const TwoLinkModel m(tp, TwoLinkParameterization::Base);
  const Vector theta_true = 1.3 * m.parameters(), prior = m.parameters();
  Vector q0(2);
  q0 << -0.5, 0.8;
  FourierExcitationParams fp;
  fp.q0 = q0;
  fp.amplitude = Vector::Constant(2, 0.5);
  fp.period = 4.0;
  const FourierExcitationDesign d = designFourierExcitation(m, fp);
  FourierExcitation ex(q0, d.a, d.b, 4.0, 2, 0.0);
  FreeIdentification id(m, {});
  Vector th = prior;
  EXPECT_FALSE(id.solve(prior, th));  // no sample yet
  // the plant at theta_true (semi-implicit Euler at 0.1 ms), a PD law on the excitation at the
  // prior's gravity sampled at 1 kHz, the torque held over each sample
  auto data = m.createData();
  Vector q = q0, qd = Vector::Zero(2), tau(2), G(2), h(2);
  Matrix M(2, 2);
  Reference ref(2, 0, 0);
  const double dt = 1e-3;
  id.reset(0.0, q, qd);
  for (int k = 0; k < 8000; ++k) {
    const double t = k * dt;
    if (k > 0) id.step(t, q, qd, tau, dt);
    ex.evaluate(t, ref);
    m.gravity(prior, q, *data, G);
    tau = G + 400.0 * (ref.q - q) + 40.0 * (ref.qd - qd);
    for (int i = 0; i < 10; ++i) {
      m.mass(theta_true, q, *data, M);
      m.bias(theta_true, q, qd, *data, h);
      qd += 1e-4 * M.llt().solve(tau - h);
      q += 1e-4 * qd;
    }
  }
  ASSERT_TRUE(id.solve(prior, th));
  const double err = (th - theta_true).norm() / theta_true.norm();
  std::cout << "[ info ] theta error " << (prior - theta_true).norm() / theta_true.norm() << " -> "
            << err << ", condition number " << id.conditionNumber() << ", residual rms "
            << id.residualRms() << " N m over " << id.samples() << " samples\n";
  EXPECT_LT(err, 5e-3);
  EXPECT_GT(id.conditionNumber(), 1.0);
  EXPECT_LT(id.residualRms(), 1e-2);
  EXPECT_EQ(id.samples(), 8000 - 500);  // the samples from t = 0.5 s (the skip) on
  // reset clears the sums
  id.reset(0.0, q, qd);
  EXPECT_FALSE(id.solve(prior, th));
}

TEST(FreeIdentification, RejectsBadParameters) {
  const TwoLinkModel m(TwoLinkParams{}, TwoLinkParameterization::Base);
  FreeIdentificationParams p;
  p.filter_bandwidth = 0.0;
  EXPECT_THROW(FreeIdentification(m, p), std::invalid_argument);
  p = {};
  p.prior_weight = -1.0;
  EXPECT_THROW(FreeIdentification(m, p), std::invalid_argument);
}

}  // namespace
}  // namespace apfc
