// Forces applied to particles beyond their contacts (Simulation::set_applied_forces, the
// water in a barrier's cracks) against the closed form of a constant force on a free
// body: v = F t / m, x = x0 + F t^2 / (2 m) (the leapfrog is exact for a constant force up
// to its half-step start), and the work F . dx equal to the kinetic energy gained; on a
// cluster member the force moves the whole cluster; a checkpoint carries the forces and
// their work, so that a resumed run goes on with the same bits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "claydem/core/bytes.h"
#include "test_util.h"

namespace claydem {
namespace {

TEST(AppliedForce, AConstantForceOnAFreeDiscFollowsNewton) {
  auto s = test::make_sim(1e7, 1e7, 0.3, 2000.0);
  s.particles.add_disc(0.0, 0.0, 0.01, 2000.0, 0);
  s.particles.add_disc(1.0, 0.0, 0.01, 2000.0, 0);  // far away, no force on it
  s.rebuild();
  s.settings.dt = 1e-4;
  const double m = 2000.0 * std::numbers::pi * 1e-4, F = 3.0;
  std::vector<double> fx(2, 0.0), fy(2, 0.0);
  fx[static_cast<size_t>(s.particles.id[0])] = F;
  s.set_applied_forces(fx, fy);
  const int n = 1000;
  for (int k = 0; k < n; ++k) s.step();
  const double t = n * s.settings.dt, a = F / m;
  size_t i0 = s.particles.id[0] == 0 ? 0 : 1;
  EXPECT_NEAR(s.particles.vx[i0], a * t, 1e-9 * a * t);
  // leapfrog from v(-dt/2) = 0: x = a dt^2 n (n + 1) / 2
  EXPECT_NEAR(s.particles.x[i0], a * s.settings.dt * s.settings.dt * n * (n + 1) / 2.0, 1e-9);
  EXPECT_EQ(s.particles.vx[1 - i0], 0.0);
  const step::Energies e = s.energies();
  EXPECT_NEAR(e.applied_work, F * s.particles.x[i0], 1e-9 * F * s.particles.x[i0]);
  // the work went into kinetic energy (v synchronised at t: the half-step energy differs
  // by F^2 dt^2 / 8m relative)
  EXPECT_NEAR(e.kinetic, e.applied_work, 1e-2 * e.applied_work);
}

TEST(AppliedForce, OnAClusterMemberItMovesTheCluster) {
  auto s = test::make_sim(1e7, 1e7, 0.3, 2000.0);
  s.add_cluster({{{0.0, 0.0}, 0.01}, {{0.02, 0.0}, 0.01}}, 2000.0, 0);
  s.rebuild();
  s.settings.dt = 1e-4;
  std::vector<double> fx(2, 0.0), fy(2, 0.0);
  fy[0] = 2.0;  // on the first member only
  s.set_applied_forces(fx, fy);
  for (int k = 0; k < 100; ++k) s.step();
  const double M = 2000.0 * std::numbers::pi * 2e-4;
  EXPECT_NEAR(s.clusters.vy[0], 2.0 / M * 100 * 1e-4, 1e-9);
  // off the centroid it turns it: torque -0.01 m x 2 N/m about the centroid, inertia of two
  // discs m_d (r^2 / 2 + 0.01^2) each
  const double md = 2000.0 * std::numbers::pi * 1e-4, I = 2.0 * md * (0.5e-4 + 1e-4);
  // (to 1e-5: the arm shortens as the cluster turns)
  EXPECT_NEAR(s.clusters.omega[0], -0.02 * 100 * 1e-4 / I, 1e-5 * 0.02 * 100 * 1e-4 / I);
}

TEST(AppliedForce, ACheckpointCarriesTheForcesAndTheirWork) {
  auto make = [] {
    auto s = test::make_sim(1e7, 1e7, 0.3, 2000.0);
    s.settings.gravity = {0.0, -9.81};
    for (int k = 0; k < 4; ++k) s.particles.add_disc(0.021 * k, 0.0, 0.01, 2000.0, 0);
    s.rebuild();
    s.settings.dt = 1e-5;
    return s;
  };
  auto a = make();
  std::vector<double> fx = {1.0, -1.0, 0.5, 0.0}, fy = {0.0, 2.0, 0.0, -1.0};
  a.set_applied_forces(fx, fy);
  for (int k = 0; k < 200; ++k) a.step();
  core::ByteWriter w;
  a.save_state(w);
  auto b = make();
  core::ByteReader r(w.bytes());
  b.load_state(r);
  EXPECT_TRUE(b.has_applied_forces());
  for (int k = 0; k < 200; ++k) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_EQ(a.energies().applied_work, b.energies().applied_work);
  EXPECT_NE(a.energies().applied_work, 0.0);
  // cleared: no more work
  a.clear_applied_forces();
  const double before = a.energies().applied_work;
  a.step();
  EXPECT_EQ(a.energies().applied_work, before);
}

TEST(AppliedForce, ArraysThatDoNotCoverTheIdsAreRefused) {
  auto s = test::make_sim(1e7, 1e7, 0.3, 2000.0);
  s.particles.add_disc(0.0, 0.0, 0.01, 2000.0, 0);
  s.particles.add_disc(1.0, 0.0, 0.01, 2000.0, 0);
  s.rebuild();
  EXPECT_THROW(s.set_applied_forces({1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(s.set_applied_forces({1.0, 2.0}, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace claydem
