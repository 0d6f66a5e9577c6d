// Cell grid against brute force; history carried over rebuilds and reorders.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>
#include <set>
#include <tuple>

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

// The in-place merge against a plain merge into fresh arrays, on random sorted lists: the old
// list with history and some bonded pairs, the new one overlapping it, each also empty, equal
// to the other, or disjoint from it. Catches an overwrite before a read (the in-place
// passes' hazard), a lost bonded pair, a history given to the wrong pair.
TEST(Neighbours, InPlaceMergeMatchesAFreshMerge) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 400; ++trial) {
    const int range = 2 + static_cast<int>(rng() % 40);
    const int mode = trial % 5;  // 0-1 random, 2 new empty, 3 old empty, 4 new = old
    auto draw = [&](double density) {
      std::set<std::pair<int32_t, int32_t>> s;
      for (int a = 0; a < range; ++a)
        for (int b = a + 1; b < range; ++b)
          if (std::uniform_real_distribution<double>(0, 1)(rng) < density) s.insert({a, b});
      return s;
    };
    const auto old_set = mode == 3 ? std::set<std::pair<int32_t, int32_t>>{} : draw(0.3);
    const auto new_set = mode == 2   ? std::set<std::pair<int32_t, int32_t>>{}
                         : mode == 4 ? old_set
                                     : draw(0.3);
    contact::ContactList list;
    for (const auto& [a, b] : old_set) {
      list.i.push_back(a);
      list.j.push_back(b);
      list.fs.push_back(0.001 * (list.i.size() + 7));
      list.fn.push_back(-0.5 * list.i.size());
      list.flags.push_back(static_cast<uint8_t>((rng() % 3 == 0 ? contact::kBonded : 0) |
                                                (rng() % 2 ? contact::kTouching : 0)));
    }
    list.resize_outputs(list.i.size());
    std::vector<int32_t> ni, nj;
    for (const auto& [a, b] : new_set) {
      ni.push_back(a);
      nj.push_back(b);
    }
    // the reference: every new pair (with the old history where present), then every bonded
    // old pair absent from the new list, all sorted by (i, j)
    std::vector<std::tuple<int32_t, int32_t, double, double, uint8_t>> want;
    for (size_t n = 0; n < ni.size(); ++n) {
      double fs = 0.0, fn = 0.0;
      uint8_t fl = 0;
      for (size_t o = 0; o < list.i.size(); ++o)
        if (list.i[o] == ni[n] && list.j[o] == nj[n]) {
          fs = list.fs[o];
          fn = list.fn[o];
          fl = list.flags[o];
        }
      want.emplace_back(ni[n], nj[n], fs, fn, fl);
    }
    for (size_t o = 0; o < list.i.size(); ++o)
      if ((list.flags[o] & contact::kBonded) && !new_set.count({list.i[o], list.j[o]}))
        want.emplace_back(list.i[o], list.j[o], list.fs[o], list.fn[o], list.flags[o]);
    std::sort(want.begin(), want.end());
    contact::merge_pairs(list, ni, nj);
    ASSERT_EQ(list.size(), want.size()) << "trial " << trial;
    ASSERT_EQ(list.force.size(), want.size());
    for (size_t k = 0; k < want.size(); ++k) {
      EXPECT_EQ(list.i[k], std::get<0>(want[k])) << "trial " << trial << " entry " << k;
      EXPECT_EQ(list.j[k], std::get<1>(want[k])) << "trial " << trial << " entry " << k;
      EXPECT_EQ(list.fs[k], std::get<2>(want[k])) << "trial " << trial << " entry " << k;
      EXPECT_EQ(list.fn[k], std::get<3>(want[k])) << "trial " << trial << " entry " << k;
      EXPECT_EQ(list.flags[k], std::get<4>(want[k])) << "trial " << trial << " entry " << k;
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
