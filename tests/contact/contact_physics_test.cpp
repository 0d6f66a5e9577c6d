// Analytic checks of the linear contact: impacts, restitution, resting overlap,
// sliding to rolling.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_util.h"

namespace claydem {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(ContactPhysics, HeadOnImpactUndamped) {
  // Two equal discs, approach speed v each side; contact stiffness Kn = kn/2 (series).
  const double kn = 2e7, r = 0.01, rho = 2000.0, v = 0.5;
  auto s = test::make_sim(kn, kn, 0.5, rho);
  s.particles.add_disc(-r - 1e-6, 0.0, r, rho, 0);
  s.particles.add_disc(r + 1e-6, 0.0, r, rho, 0);
  s.particles.vx = {v, -v};
  const double m = rho * kPi * r * r, mstar = 0.5 * m, Kn = 0.5 * kn;
  const double omega = std::sqrt(Kn / mstar), duration = kPi / omega;
  s.settings.dt = duration / 20000.0;
  s.settings.skin = 1e-3;
  double peak = 0.0, t_first = -1.0, t_last = -1.0;
  for (int k = 0; k < 60000; ++k) {
    s.step();
    const double overlap = 2 * r - (s.particles.x[1] - s.particles.x[0]);
    if (overlap > 0.0) {
      if (t_first < 0.0) t_first = s.time;
      t_last = s.time;
      peak = std::max(peak, overlap);
    }
  }
  const double e = (s.particles.vx[1] - s.particles.vx[0]) / (2 * v);
  EXPECT_NEAR(e, 1.0, 1e-6);
  EXPECT_NEAR((t_last - t_first) / duration, 1.0, 5e-3);
  EXPECT_NEAR(peak / (2 * v / omega), 1.0, 5e-3);  // relative approach speed 2v
}

TEST(ContactPhysics, RestingOverlapOnWall) {
  const double kn = 1e7, r = 0.01, rho = 2000.0;
  auto s = test::make_sim(kn, kn, 0.5, rho);
  s.settings.gravity = {0.0, -9.81};
  s.settings.local_damping = 0.7;
  s.walls.push_back(test::line_wall({0, 0}, {0, 1}));
  s.particles.add_disc(0.0, r, r, rho, 0);
  const double m = rho * kPi * r * r, Kn = 0.5 * kn;
  s.settings.dt = s.estimate_timestep(0.2);
  s.run(20000);
  const double overlap = r - s.particles.y[0];
  EXPECT_NEAR(overlap / (m * 9.81 / Kn), 1.0, 1e-6);
}

TEST(ContactPhysics, LocalDampingRestitution) {
  for (double alpha : {0.1, 0.3, 0.7}) {
    const double kn = 1e7, r = 0.01, rho = 2000.0, v = 0.2;
    auto s = test::make_sim(kn, kn, 0.0, rho);
    s.settings.local_damping = alpha;
    s.walls.push_back(test::line_wall({0, 0}, {0, 1}));
    s.particles.add_disc(0.0, r + 1e-6, r, rho, 0);
    s.particles.vy[0] = -v;
    const double m = rho * kPi * r * r, omega = std::sqrt(0.5 * kn / m);
    s.settings.dt = kPi / omega / 20000.0;
    for (int k = 0; k < 60000; ++k) s.step();
    EXPECT_NEAR(s.particles.vy[0] / v, std::sqrt((1 - alpha) / (1 + alpha)), 1e-3)
        << "alpha " << alpha;
  }
}

TEST(ContactPhysics, SlidingToRolling) {
  const double kn = 1e8, r = 0.01, rho = 2000.0, v0 = 1.0, mu = 0.3, g = 9.81;
  auto s = test::make_sim(kn, kn, mu, rho);
  s.settings.gravity = {0.0, -g};
  s.walls.push_back(test::line_wall({0, 0}, {0, 1}));
  const double m = rho * kPi * r * r, Kn = 0.5 * kn;
  s.particles.add_disc(0.0, r - m * g / Kn, r, rho, 0);  // at its resting overlap
  s.particles.vx[0] = v0;
  s.settings.dt = s.estimate_timestep(0.1);
  const double t_roll = v0 / (3 * mu * g);
  double t_stick = -1.0, v_stick = 0.0;
  while (s.time < 2.0 * t_roll) {
    s.step();
    const double slip = s.particles.vx[0] + s.particles.omega[0] * r;
    if (t_stick < 0.0 && std::abs(slip) < 1e-3 * v0) {
      t_stick = s.time;
      v_stick = s.particles.vx[0];
    }
  }
  ASSERT_GT(t_stick, 0.0);
  EXPECT_NEAR(t_stick / t_roll, 1.0, 0.01);
  EXPECT_NEAR(v_stick / (2.0 * v0 / 3.0), 1.0, 0.01);
}

}  // namespace
}  // namespace claydem
