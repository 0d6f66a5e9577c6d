// A hexagonal lattice of equal discs under uniaxial compression: its modulus against the
// lattice's analytic value. With contact stiffnesses kn, ks and no particle rotation
// (symmetry), the triangular lattice has (L = 2R, area per disc sqrt(3)/2 L^2)
//   lambda = sqrt(3)/4 (kn - ks),  mu = sqrt(3)/4 (kn + ks),
//   E = 2 sqrt(3) kn (kn + ks) / (3 kn + ks),  nu = (kn - ks) / (3 kn + ks),
// so E = sqrt(3) kn and nu = 0 when ks = kn (2D, per unit thickness).
#include <gtest/gtest.h>

#include <cmath>

#include "claydem/generate/lattice.h"
#include "test_util.h"

namespace claydem {
namespace {

TEST(LatticeModulus, HexBlockGivesSqrt3Kn) {
  const double kn = 1e7, r = 0.01;  // particle stiffness: contact Kn = kn / 2
  const int nx = 60, ny = 21;       // wide: the free edge columns soften the block by ~1/nx
  auto s = test::make_sim(kn, kn, 10.0);
  s.materials.push_back({"wall", 1.0, 1e13, 1e13, 0.0});  // stiff, frictionless walls
  s.default_laws();
  s.settings.local_damping = 0.7;
  for (const auto& d : generate::hex_block({0.0, 0.0}, nx, ny, r))
    s.particles.add_disc(d.centre.x, d.centre.y, d.r, 2000.0, 0);
  const double H = std::sqrt(3.0) * r * (ny - 1) + 2 * r, W = 2 * r * nx + r;
  s.walls.push_back(test::line_wall({0, 0}, {0, 1}, 1));
  s.walls.push_back(test::line_wall({0, H}, {0, -1}, 1));
  s.walls.push_back(test::line_wall({0, 0}, {1, 0}, 1));
  s.walls.push_back(test::line_wall({W, 0}, {-1, 0}, 1));
  const double Kn = 0.5 * kn, E = std::sqrt(3.0) * Kn;
  const double sigma = E * 2e-4;        // strain ~ 2e-4
  const double F = sigma * 2 * r * nx;  // per lattice period 2R
  s.walls[1].control = core::WallControl::kServo;
  s.walls[1].servo_target_N = F;
  s.walls[1].servo_max_speed = 0.01;
  s.settings.dt = s.estimate_timestep(0.2);
  // strain between the 4th and the 4th-from-top rows, away from the walls
  const auto row_y = [&](int row) {
    double y = 0.0;
    for (size_t i = 0; i < s.particles.size(); ++i)
      if (s.particles.id[i] / nx == row) y += s.particles.y[i];
    return y / nx;
  };
  const double h0 = row_y(ny - 4) - row_y(3);
  s.run(20000);
  ASSERT_NEAR(-core::dot(s.walls[1].force, s.walls[1].normal) / F, 1.0, 1e-3);
  const double strain = (h0 - (row_y(ny - 4) - row_y(3))) / h0;
  EXPECT_NEAR(sigma / strain / E, 1.0, 0.02);
  // nu = 0: the side walls carry (almost) nothing
  EXPECT_LT(std::abs(s.walls[2].force.x), 0.01 * F);
}

}  // namespace
}  // namespace claydem
