// Energy conservation of an undamped elastic packing, and bitwise determinism across
// thread counts on a bonded packing.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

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

TEST(Determinism, BondedPackingSameHashForOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    auto s = test::make_sim(1e7, 1e7, 0.3);
    s.laws[0].rule = contact::BondRule::kPfc;
    s.laws[0].an = 2e4;
    s.laws[0].as = 2e4;
    s.settings.gravity = {0.0, -9.81};
    s.settings.local_damping = 0.3;
    const double r = 0.005;
    for (const auto& d : generate::hex_block({0.0, 0.0}, 50, 40, r, 0.1, 4))
      s.particles.add_disc(d.centre.x, d.centre.y, d.r, 2000.0, 0);
    std::mt19937_64 rng(9);
    std::normal_distribution<double> g(0.0, 0.5);
    for (size_t k = 0; k < s.particles.size(); ++k) s.particles.vx[k] = g(rng);
    s.walls.push_back(test::line_wall({0, 0}, {0, 1}));
    s.settings.skin = 0.2 * r;
    s.settings.dt = s.estimate_timestep(0.2);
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

}  // namespace
}  // namespace claydem
