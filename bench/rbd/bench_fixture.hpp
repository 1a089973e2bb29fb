// The shared fixture of bench_rbd's sources: the iiwa14 from its URDF and planar nR chains, each
// with the same seeded random states for every routine and library timed on it.
#pragma once

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "apfc/model/rbd/chain.hpp"
#include "apfc/urdf/urdf_loader.hpp"

namespace apfc::rbd::bench {

constexpr int kStates = 16;  // states cycled through, the same for every library

// A chain and a fixed set of seeded random states.
struct Fixture {
  explicit Fixture(Chain c) : chain(std::move(c)), data(chain) {
    const int n = chain.nq();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int s = 0; s < kStates; ++s) {
      Eigen::VectorXd x(4 * n);
      for (int k = 0; k < 4 * n; ++k) x(k) = 2.0 * u(rng);
      q.push_back(x.segment(0, n));
      qd.push_back(x.segment(n, n));
      qr_d.push_back(x.segment(2 * n, n));
      qdd.push_back(x.segment(3 * n, n));
    }
    tau.resize(n);
    M.resize(n, n);
    C.resize(n, n);
    Y.resize(n, 10 * n);
  }
  Chain chain;
  ChainData data;
  std::vector<Eigen::VectorXd> q, qd, qr_d, qdd;
  Eigen::VectorXd tau;
  Eigen::MatrixXd M, C, Y;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
};

inline Fixture& iiwa() {
  static Fixture f(apfc::urdf::loadChainFromUrdf(APFC_MODELS_DIR "/iiwa14.urdf"));
  return f;
}

// Planar nR arm: joints about z, links of 0.5 m along x, uniform rods of 1 kg.
inline Chain planarChain(int n) {
  std::vector<apfc::rbd::Joint> joints(static_cast<std::size_t>(n));
  std::vector<apfc::rbd::Body> bodies(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& j = joints[static_cast<std::size_t>(i)];
    j.name = "joint" + std::to_string(i + 1);
    j.placement.p = Eigen::Vector3d(i == 0 ? 0.0 : 0.5, 0.0, 0.0);
    auto& b = bodies[static_cast<std::size_t>(i)];
    b.mass = 1.0;
    b.com = Eigen::Vector3d(0.25, 0.0, 0.0);
    b.inertia = Eigen::Vector3d(1e-4, 0.25 / 12.0, 0.25 / 12.0).asDiagonal();
  }
  apfc::rbd::Pose tip;
  tip.p = Eigen::Vector3d(0.5, 0.0, 0.0);
  return Chain(joints, bodies, tip);
}

inline Fixture& planar(int n) {
  static std::vector<std::unique_ptr<Fixture>> fixtures(17);
  auto& f = fixtures[static_cast<std::size_t>(n)];
  if (!f) f = std::make_unique<Fixture>(planarChain(n));
  return *f;
}
}  // namespace apfc::rbd::bench
