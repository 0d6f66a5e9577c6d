// Energy conservation of an undamped elastic packing, and bitwise determinism across
// thread counts on a bonded packing.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "claydem/contact/pair_kernel.h"
#include "claydem/core/bytes.h"
#include "claydem/generate/lattice.h"
#include "test_util.h"

namespace claydem {
namespace {

// A jiggling hex block in a closed box of walls: no gravity, no damping.
step::Simulation elastic_box(double mu, int nx, int ny) {
  auto s = test::make_sim(1e7, 1e7, mu);
  const double r = 0.005;
  auto discs = generate::hex_block({0.0, 0.0}, nx, ny, r, 0.05, 11);
  for (const auto& d : discs) s.particles.add_disc(d.centre.x, d.centre.y, d.r, 2000.0, 0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 0.2);
  for (size_t k = 0; k < s.particles.size(); ++k) {
    s.particles.vx[k] = g(rng);
    s.particles.vy[k] = g(rng);
    s.particles.omega[k] = g(rng) / r;
  }
  const double W = 2 * r * nx + r, H = std::sqrt(3.0) * r * (ny - 1) + 2 * r;
  s.walls.push_back(test::line_wall({0, 0}, {0, 1}));
  s.walls.push_back(test::line_wall({0, H}, {0, -1}));
  s.walls.push_back(test::line_wall({0, 0}, {1, 0}));
  s.walls.push_back(test::line_wall({W, 0}, {-1, 0}));
  s.settings.skin = 0.5 * r;
  // leapfrog's energy error oscillates with amplitude ~ (omega dt)^2: a small step keeps
  // it well under the 0.1 % asserted below (it does not drift).
  s.settings.dt = s.estimate_timestep(0.05);
  return s;
}

TEST(Energy, UndampedFrictionlessPackingConserved) {
  auto s = elastic_box(0.0, 20, 20);
  s.run(1);
  const auto e0 = s.energies();
  const double E0 = e0.kinetic + e0.strain;
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    s.run(1000);
    const auto e = s.energies();
    worst = std::max(worst, std::abs(e.kinetic + e.strain - E0) / E0);
  }
  EXPECT_GT(s.contacts_touching(), 100);
  EXPECT_LT(worst, 1e-3);
}

TEST(Energy, UndampedFrictionalBalanceClosesWithSlipWork) {
  auto s = elastic_box(0.3, 20, 20);
  s.run(1);
  const auto e0 = s.energies();
  const double E0 = e0.kinetic + e0.strain + e0.friction;
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    s.run(1000);
    const auto e = s.energies();
    worst = std::max(worst, std::abs(e.kinetic + e.strain + e.friction - E0) / E0);
  }
  EXPECT_GT(s.energies().friction, 0.01 * E0);  // friction did dissipate
  EXPECT_LT(worst, 1e-2);
}

// The full balance K + U + P + dissipated - W(walls) on a packing falling under gravity
// onto a floor while a side wall pushes in: every term moves, the sum stays put.
struct Balance {
  double e0 = 0.0, p0 = 0.0, worst = 0.0;
  bool first = true;
  void check(const step::Simulation& s) {
    const auto e = s.energies();
    const double total = e.kinetic + e.strain + e.potential + e.damping + e.friction - e.wall_work;
    if (first) {
      e0 = total;
      p0 = e.potential;
      first = false;
      return;
    }
    const double scale = e.kinetic + e.strain + std::abs(e.potential - p0) + e.damping +
                         e.friction + std::abs(e.wall_work);
    worst = std::max(worst, std::abs(total - e0) / scale);
    last_scale = scale;
  }
  // One step to start, then `rows` checks `every` steps apart.
  void follow(step::Simulation& s, int rows, int every) {
    s.run(1);
    check(s);
    for (int k = 0; k < rows; ++k) {
      s.run(every);
      check(s);
    }
  }
  double last_scale = 0.0;  // the energy exchanged at the last check
};

step::Simulation falling_packing(double mu, double beta, double alpha) {
  auto s = elastic_box(mu, 20, 20);
  s.settings.gravity = {0.0, -9.81};
  s.settings.local_damping = alpha;
  s.laws[0].beta = beta;
  s.walls[1].p0.y += 0.05;             // lid lifted: the packing falls
  s.walls[3].velocity = {-0.05, 0.0};  // the right wall pushes in
  return s;
}

TEST(Energy, GravityAndMovingWallBalanceUndamped) {
  auto s = falling_packing(0.0, 0.0, 0.0);
  Balance b;
  b.follow(s, 100, 500);
  const auto e = s.energies();
  EXPECT_GT(std::abs(e.wall_work), 1e-3 * std::abs(e.strain));  // the wall did work
  EXPECT_EQ(e.damping, 0.0);
  EXPECT_LT(b.worst, 1e-3);
}

TEST(Energy, ViscousAndLocalDampingAreCountedInTheBalance) {
  for (const auto& [beta, alpha] :
       {std::pair{0.3, 0.0}, std::pair{0.0, 0.5}, std::pair{0.2, 0.7}}) {
    auto s = falling_packing(0.3, beta, alpha);
    Balance b;
    b.follow(s, 100, 500);
    const auto e = s.energies();
    // Damping took a large share of the energy (leaving it out would be an error of that
    // share); what the balance leaves unexplained is the leapfrog estimate of the viscous
    // work (velocities at half steps), 1 % at beta = 0.3, 0.2 % at 0.05.
    const double scale = b.last_scale;
    EXPECT_GT(e.damping / scale, 0.05) << "beta " << beta << " alpha " << alpha;
    EXPECT_LT(b.worst, 0.2 * e.damping / scale) << "beta " << beta << " alpha " << alpha;
    EXPECT_LT(b.worst, 2e-2) << "beta " << beta << " alpha " << alpha;
  }
}

// Bonds that break open take their springs' elastic energy with them: counted in
// bond_released, the undamped balance of a shaken bonded block closes.
TEST(Energy, BrokenBondsReleaseTheirSpringEnergy) {
  auto s = test::make_sim(1e7, 1e7, 0.0);
  s.laws[0].rule = contact::BondRule::kPfc;
  s.laws[0].an = 2e4;
  s.laws[0].as = 2e4;
  const double r = 0.005;
  for (const auto& d : generate::hex_block({0.0, 0.0}, 30, 20, r, 0.0, 4))
    s.particles.add_disc(d.centre.x, d.centre.y, d.r, 2000.0, 0);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  for (size_t k = 0; k < s.particles.size(); ++k) {
    s.particles.vx[k] = g(rng);
    s.particles.vy[k] = g(rng);
  }
  s.settings.skin = 0.2 * r;
  s.settings.dt = s.estimate_timestep(0.05);
  s.install_bonds(0, 0, 1e-9);
  s.run(1);
  const auto e0 = s.energies();
  const double E0 = e0.kinetic + e0.strain + e0.friction + e0.bond_released;
  double worst = 0.0, worst_without = 0.0;
  for (int k = 0; k < 40; ++k) {
    s.run(100);
    const auto e = s.energies();
    worst =
        std::max(worst, std::abs(e.kinetic + e.strain + e.friction + e.bond_released - E0) / E0);
    worst_without = std::max(worst_without, std::abs(e.kinetic + e.strain + e.friction - E0) / E0);
  }
  // measured: 1701 bonds broken, 1.7 J of 99 released; error 0.12 % with the term, 1.9 %
  // without it
  EXPECT_GT(s.broken_tensile, 100);
  EXPECT_LT(worst, 5e-3);
  EXPECT_GT(worst_without, 5.0 * worst);
}

// A hex block of nx x ny discs of radius r on a floor, under gravity with local damping
// 0.3, shaken sideways (random vx from `seed`): neighbour lists are rebuilt as it moves.
step::Simulation shaken_block(int nx, int ny, double r, int block_seed, int seed) {
  auto s = test::make_sim(1e7, 1e7, 0.3);
  s.settings.gravity = {0.0, -9.81};
  s.settings.local_damping = 0.3;
  for (const auto& d : generate::hex_block({0.0, 0.0}, nx, ny, r, 0.1, block_seed))
    s.particles.add_disc(d.centre.x, d.centre.y, d.r, 2000.0, 0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 0.5);
  for (size_t k = 0; k < s.particles.size(); ++k) s.particles.vx[k] = g(rng);
  s.walls.push_back(test::line_wall({0, 0}, {0, 1}));
  s.settings.skin = 0.2 * r;
  s.settings.dt = s.estimate_timestep(0.2);
  return s;
}

TEST(Determinism, BondedPackingSameHashForOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    const double r = 0.005;
    auto s = shaken_block(50, 40, r, 4, 9);
    s.laws[0].rule = contact::BondRule::kPfc;
    s.laws[0].an = 2e4;
    s.laws[0].as = 2e4;
    s.install_bonds(0, 0, 0.2 * r);
    s.run(1000);
    return std::make_tuple(s.state_hash(), s.broken_tensile + s.broken_shear, s.rebuilds);
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_GT(std::get<1>(one), 0);  // bonds did break: the event path ran
  EXPECT_GT(std::get<2>(one), 1);  // and neighbour lists were rebuilt
  EXPECT_EQ(std::get<0>(one), std::get<0>(two));
  EXPECT_EQ(std::get<1>(one), std::get<1>(two));
}

// Two-disc clusters among free discs, reordered by cell at every rebuild (so that some
// clusters' members lie far apart in the arrays, on both sides of a thread's share), on a
// floor and shaken: the same bits for 1 and 2 threads, the clusters stepped inside the
// integration's region or after it.
// 1200 two-disc clusters among 600 free discs on a floor, shaken (`seed`), reordered by
// cell at every rebuild, so that some clusters' members lie far apart in the arrays.
// three_disc: every other cluster has a third disc (clusters of 2 and 3 members side by side).
step::Simulation clusters_bed(uint64_t seed, bool three_disc = false) {
  auto s = test::make_sim(1e7, 1e7, 0.4);
  s.settings.gravity = {0.0, -9.81};
  s.settings.local_damping = 0.2;
  s.settings.reorder_every = 1;
  const double D = 0.004;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 0.3);
  for (int k = 0; k < 1800; ++k) {
    const double x = 0.0042 * (k % 60), y = 0.003 + 0.0042 * (k / 60);
    if (k % 3 == 0) {
      s.particles.add_disc(x, y, 0.45 * D, 2000.0, 0);
    } else {
      std::vector<core::DiscShape> discs = {{{x - 0.2 * D, y}, 0.3 * D},
                                            {{x + 0.2 * D, y}, 0.25 * D}};
      if (three_disc && k % 3 == 2) discs.push_back({{x + 0.2 * D, y + 0.3 * D}, 0.12 * D});
      s.add_cluster(discs, 2000.0, 0);
      s.clusters.vx.back() = g(rng);
      s.clusters.omega.back() = 10.0 * g(rng);
    }
  }
  s.walls.push_back(test::line_wall({0, 0}, {0, 1}));
  s.settings.skin = 0.0004;
  s.settings.dt = s.estimate_timestep(0.2);
  return s;
}

// The clusters on 1 and 2 threads: the same bits, with clusters stepped inside the
// integration's region (their members all in one thread's share) or after it. The two
// threads' boundary follows the clock: on a busy machine it can miss every cluster for a
// whole run (measured: 2 runs of 15 beside two busy processes), so the two-thread run is
// repeated, each time to the same bits, until one has stepped clusters across it.
TEST(Determinism, ClustersSameHashForOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    auto s = clusters_bed(3);
    s.run(800);
    return std::make_tuple(s.state_hash(), s.rebuilds, s.clusters_stepped_late());
  };
  const auto one = run(1);
  ASSERT_GT(std::get<1>(one), 3);  // reordered several times
  EXPECT_EQ(std::get<2>(one), 0);  // one thread: every cluster in its share
  int64_t late = 0;
  for (int attempt = 0; attempt < 6 && late == 0; ++attempt) {
    const auto two = run(2);
    late = std::get<2>(two);
    EXPECT_EQ(std::get<0>(one), std::get<0>(two)) << "attempt " << attempt;
    EXPECT_EQ(std::get<1>(one), std::get<1>(two)) << "attempt " << attempt;
  }
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_GT(late, 0);  // two threads: some clusters across the boundary, in one run at least
}

// The clusters stepped eight at a time (AVX-512, where the processor has it), four-lane
// kernels, or scalar code: the same bits, with clusters of two and three members in a batch.
TEST(Determinism, ClustersSameBitsWithEveryVectorWidth) {
  auto run = [](int lanes) {
    contact::set_vector_lanes(lanes);
    auto s = clusters_bed(5, true);
    s.run(600);
    contact::set_vector_kernels(true);
    return s.state_hash();
  };
  omp_set_num_threads(2);
  const uint64_t scalar = run(0), four = run(4), eight = run(8);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(four, scalar);
  EXPECT_EQ(eight, scalar);
}

// A clustered state loaded into a simulation that has as many clusters, elsewhere in its
// arrays (another seed, never reordered), continues as the original does: nothing derived
// from the old arrays (the clusters' member spans) survives the load.
TEST(Determinism, ClusteredStateLoadedOverAnotherContinuesTheSame) {
  omp_set_num_threads(2);
  auto a = clusters_bed(3);
  a.run(300);
  auto b = clusters_bed(4);
  b.settings.reorder_every = 0;  // its clusters' members stay in creation order
  b.run(500);
  ASSERT_EQ(a.clusters.size(), b.clusters.size());
  core::ByteWriter w;
  a.save_state(w);
  const std::string bytes = w.take();
  core::ByteReader r(bytes);
  b.load_state(r);
  a.run(500);
  b.run(500);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(a.state_hash(), b.state_hash());
}

// A simulation copied after a 2-thread neighbour build (over 4096 particles, so the
// build ran on both threads) and then stepped inside another parallel region (its
// passes on a 1-thread team, as the lab's tests side by side run) gives the same bits as
// stepped alone. Before the fix, the copy's finder kept the second thread's pairs of the
// earlier build and concatenated them to every later one.
TEST(Determinism, CopyStepsTheSameInsideAnOuterParallelRegion) {
  omp_set_num_threads(2);
  auto s = shaken_block(80, 64, 0.002, 5, 5);
  ASSERT_GT(s.particles.size(), 4096u);
  s.run(200);  // built on 2 threads
  step::Simulation alone = s;
  alone.run(600);
  std::vector<step::Simulation> copies(2, s);
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);
#pragma omp parallel for num_threads(2)
  for (int k = 0; k < 2; ++k) copies[k].run(600);
  omp_set_max_active_levels(levels);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_GT(alone.rebuilds, s.rebuilds);  // neighbour lists were rebuilt meanwhile
  for (const auto& c : copies) {
    EXPECT_EQ(c.state_hash(), alone.state_hash());
    EXPECT_EQ(c.rebuilds, alone.rebuilds);
  }
}

}  // namespace
}  // namespace claydem
