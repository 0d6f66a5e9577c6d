// Cell grid against brute force; history carried over rebuilds and reorders.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "claydem/contact/neighbours.h"
#include "test_util.h"

namespace claydem {
namespace {

core::Particles random_packing(int n, uint64_t seed, double box) {
  core::Particles p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < n; ++k)
    p.add_disc(box * u(rng), box * u(rng), 0.005 + 0.01 * u(rng), 2000.0, 0);
  // a few clusters: pairs of consecutive discs share a body
  for (int k = 0; k + 1 < n / 10; k += 2) p.body[k] = p.body[k + 1] = k / 2;
  return p;
}

TEST(Neighbours, GridMatchesBruteForce) {
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    for (uint64_t seed : {1u, 2u, 3u}) {
      const auto p = random_packing(3000, seed, 1.0);
      contact::NeighbourFinder f;
      std::vector<int32_t> gi, gj, bi, bj;
      f.build(p, 0.004, gi, gj);
      contact::brute_force_pairs(p, 0.004, bi, bj);
      ASSERT_GT(bi.size(), 1000u);
      EXPECT_EQ(gi, bi);
      EXPECT_EQ(gj, bj);
    }
  }
}

TEST(Neighbours, StrayParticleKeepsGridSmallAndCorrect) {
  auto p = random_packing(500, 7, 0.5);
  p.x[3] = 1e6;  // far away: the grid must not allocate ~1e16 cells
  contact::NeighbourFinder f;
  std::vector<int32_t> gi, gj, bi, bj;
  f.build(p, 0.004, gi, gj);
  contact::brute_force_pairs(p, 0.004, bi, bj);
  EXPECT_EQ(gi, bi);
  EXPECT_EQ(gj, bj);
}

TEST(Neighbours, HistorySurvivesRebuildAndReorder) {
  // A sheared bonded block: reorder every rebuild, then compare with no reordering.
  auto build = [](int reorder_every) {
    auto s = test::make_sim(1e7, 1e7, 0.5);
    s.laws[0].rule = contact::BondRule::kLaw2;
    s.laws[0].an = 1e6;
    s.laws[0].as = 1e6;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int row = 0; row < 10; ++row)
      for (int col = 0; col < 10; ++col)
        s.particles.add_disc(0.02 * col + (row % 2) * 0.01, 0.0173205 * row, 0.01, 2000.0, 0);
    for (size_t k = 0; k < s.particles.size(); ++k) s.particles.vx[k] = 0.5 * u(rng);
    s.settings.skin = 1e-4;  // many rebuilds
    s.settings.reorder_every = reorder_every;
    s.settings.dt = s.estimate_timestep(0.2);
    s.install_bonds(0, 0, 1e-6);
    s.run(3000);
    return s;
  };
  auto a = build(1), b = build(0);
  EXPECT_GT(a.rebuilds, 5);
  // compare by stable id
  std::vector<double> xa(a.particles.size()), xb(b.particles.size());
  for (size_t k = 0; k < a.particles.size(); ++k) {
    xa[a.particles.id[k]] = a.particles.x[k];
    xb[b.particles.id[k]] = b.particles.x[k];
  }
  for (size_t k = 0; k < xa.size(); ++k) EXPECT_NEAR(xa[k], xb[k], 1e-12) << k;
  EXPECT_EQ(a.bonds_intact(), b.bonds_intact());
}

}  // namespace
}  // namespace claydem
