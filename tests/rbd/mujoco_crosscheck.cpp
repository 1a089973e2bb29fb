// Cross-check against MuJoCo 2.2.2 loading the same URDF with mj_loadXML. MuJoCo's URDF import
// fuses links on fixed joints into their parents (fusestatic is on for URDF), keeps the inertial
// data as given (balanceinertia off), sets armature 0 and maps <dynamics damping> to dof_damping,
// which enters qfrc_passive only, not qM or qfrc_bias. After mj_forward, mj_fullM(qM) is M and
// qfrc_bias is C qd + G (RNE at zero acceleration with opt.gravity). 100 seeded random states per
// model, to 1e-8 relative.
//
// MuJoCo stores each body's inertia diagonalised (body_inertia in the principal frame body_iquat);
// for a full, rotated tensor that decomposition is accurate to ~1e-7 relative only, which shows
// up at the 1e-9 level in M of the "mixed" model. A second comparison therefore rebuilds our chain
// with MuJoCo's stored bodies (mass, body_ipos, body_iquat, body_inertia): then the two agree to
// round-off, so the remaining difference is MuJoCo's inertia representation, not the dynamics.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

class MujocoCrossCheck : public ::testing::TestWithParam<std::string> {};

TEST_P(MujocoCrossCheck, MassAndBias) {
  const ModelCase model = loadCase(GetParam());
  const std::string file = GetParam() == "mixed" ? writeTempFile("mixed_mj.urdf", kMixedUrdf)
                                                 : modelPath(GetParam() + ".urdf");
  const Chain& chain = *model.chain;
  const int n = chain.nq();

  char error[1000] = "";
  mjModel* m = mj_loadXML(file.c_str(), nullptr, error, sizeof(error));
  ASSERT_NE(m, nullptr) << error;
  ASSERT_EQ(m->nv, n);
  ASSERT_EQ(m->nq, n);
  for (int j = 0; j < n; ++j) {
    EXPECT_EQ(std::string(mj_id2name(m, mjOBJ_JOINT, j)), chain.joint(j).name);
    EXPECT_EQ(m->dof_armature[j], 0.0);
  }
  for (int k = 0; k < 3; ++k) m->opt.gravity[k] = model.gravity(k);
  mjData* d = mj_makeData(m);

  // our chain with MuJoCo's stored body inertias (same body frames: joints at the body origins)
  std::vector<Body> mj_bodies = chain.bodies();
  for (int j = 0; j < n; ++j) {
    const int b = m->jnt_bodyid[j];
    const Eigen::Map<const Eigen::Vector3d> joint_pos(m->jnt_pos + 3 * j);
    ASSERT_EQ(joint_pos.norm(), 0.0);
    const Eigen::Matrix3d R = Eigen::Quaterniond(m->body_iquat[4 * b], m->body_iquat[4 * b + 1],
                                                 m->body_iquat[4 * b + 2], m->body_iquat[4 * b + 3])
                                  .toRotationMatrix();
    const Eigen::Vector3d principal(m->body_inertia[3 * b], m->body_inertia[3 * b + 1],
                                    m->body_inertia[3 * b + 2]);
    Body& body = mj_bodies[static_cast<std::size_t>(j)];
    body.mass = m->body_mass[b];
    body.com = Eigen::Map<const Eigen::Vector3d>(m->body_ipos + 3 * b);
    body.inertia = R * principal.asDiagonal() * R.transpose();
  }
  const Chain mj_chain(chain.joints(), mj_bodies, chain.tipOffset());
  ChainData mj_data(mj_chain);
  Eigen::MatrixXd M_sub(n, n);
  Eigen::VectorXd h_sub(n);
  double err_M_sub = 0.0, err_h_sub = 0.0;

  ChainData data(chain);
  StateSampler sample(chain, 92);
  const Vector& pi = chain.inertialParameters();
  Eigen::MatrixXd M(n, n);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M_mj(n, n);
  Eigen::VectorXd h(n);
  double err_M = 0.0, err_h = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    for (int j = 0; j < n; ++j) {
      d->qpos[m->jnt_qposadr[j]] = q(j);
      d->qvel[m->jnt_dofadr[j]] = qd(j);
    }
    mj_forward(m, d);
    mj_fullM(m, M_mj.data(), d->qM);
    const Eigen::Map<const Eigen::VectorXd> h_mj(d->qfrc_bias, n);

    crba(chain, data, pi, q, M);
    nonLinearEffects(chain, data, pi, q, qd, model.gravity, h);
    err_M = std::max(err_M, relativeError(M, M_mj));
    err_h = std::max(err_h, relativeError(h, h_mj));
    crba(mj_chain, mj_data, mj_chain.inertialParameters(), q, M_sub);
    nonLinearEffects(mj_chain, mj_data, mj_chain.inertialParameters(), q, qd, model.gravity, h_sub);
    err_M_sub = std::max(err_M_sub, relativeError(M_sub, M_mj));
    err_h_sub = std::max(err_h_sub, relativeError(h_sub, h_mj));
  }
  std::cout << "[ info ] " << GetParam()
            << " vs MuJoCo 2.2.2, max relative error over 100 states: M " << err_M << ", C qd + G "
            << err_h << "; with MuJoCo's stored inertias: M " << err_M_sub << ", C qd + G "
            << err_h_sub << "\n";
  EXPECT_LT(err_M, 1e-8);
  EXPECT_LT(err_h, 1e-8);
  EXPECT_LT(err_M_sub, 1e-12);
  EXPECT_LT(err_h_sub, 1e-12);
  mj_deleteData(d);
  mj_deleteModel(m);
}

INSTANTIATE_TEST_SUITE_P(Models, MujocoCrossCheck, ::testing::ValuesIn(modelNames()));

}  // namespace
}  // namespace apfc::rbd::test
