// Walls: force and moment collected from the particles, servo control, segment ends;
// viscous normal damping restitution.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_util.h"

namespace claydem {
namespace {

constexpr double kPi = std::numbers::pi;

core::Wall segment(core::Vec2 a, core::Vec2 b) {
  return core::segment_wall("s", a, b, 0);
}

TEST(Walls, SegmentCollectsWeightAndMoment) {
  const double r = 0.01, rho = 2000.0, g = 9.81, a = 0.3;
  auto s = test::make_sim(1e7, 1e7, 0.5, rho);
  s.settings.gravity = {0.0, -g};
  s.settings.local_damping = 0.7;
  s.walls.push_back(segment({-1.0, 0.0}, {1.0, 0.0}));  // reference point: its midpoint
  s.particles.add_disc(a, r, r, rho, 0);
  s.settings.dt = s.estimate_timestep(0.2);
  s.run(20000);
  const double W = rho * kPi * r * r * g;
  EXPECT_NEAR(s.walls[0].force.y / -W, 1.0, 1e-6);
  EXPECT_NEAR(s.walls[0].force.x, 0.0, 1e-9 * W);
  EXPECT_NEAR(s.walls[0].moment / (-a * W), 1.0, 1e-4);
  EXPECT_EQ(s.walls[0].contacts, 1);
}

TEST(Walls, SegmentEndIsARoundedCorner) {
  // A disc falling just beyond a segment's end touches the end point and rolls off.
  const double r = 0.01, rho = 2000.0;
  auto s = test::make_sim(1e7, 1e7, 0.5, rho);
  s.settings.gravity = {0.0, -9.81};
  s.walls.push_back(segment({-1.0, 0.0}, {0.0, 0.0}));
  s.particles.add_disc(0.5 * r, 2 * r, r, rho, 0);
  s.settings.dt = s.estimate_timestep(0.2);
  bool touched = false;
  for (int k = 0; k < 20000; ++k) {
    s.step();
    touched |= s.walls[0].contacts > 0;
  }
  EXPECT_TRUE(touched);
  EXPECT_GT(s.particles.x[0], r);       // pushed away from the corner, to the right
  EXPECT_LT(s.particles.y[0], -5 * r);  // and fell past it
}

TEST(Walls, ServoHoldsTargetForce) {
  // A stack of discs between a floor and a servo-controlled lid: the lid settles where
  // the particles push on it with the target force.
  const double r = 0.01, rho = 2000.0, target = 2000.0;
  auto s = test::make_sim(1e7, 1e7, 0.3, rho);
  s.settings.local_damping = 0.7;
  for (int k = 0; k < 5; ++k) s.particles.add_disc(0.0, r + 2 * r * k, r, rho, 0);
  for (auto& f : s.particles.fixity) f = core::kFixVx | core::kFixSpin;
  s.walls.push_back(test::line_wall({0, 0}, {0, 1}));
  s.walls.push_back(test::line_wall({0, 10 * r + 0.002}, {0, -1}));
  s.walls[1].control = core::WallControl::kServo;
  s.walls[1].servo_target_N = target;
  s.walls[1].servo_max_speed = 0.05;
  s.settings.dt = s.estimate_timestep(0.2);
  s.run(40000);
  const double pushed = -core::dot(s.walls[1].force, s.walls[1].normal);
  EXPECT_NEAR(pushed / target, 1.0, 0.01);
  EXPECT_NEAR(-s.walls[0].force.y / target, 1.0, 0.01);  // transmitted to the floor
}

TEST(Walls, ViscousNormalDampingRestitution) {
  // Linear spring-dashpot, damping ratio beta. The applied force is clipped at zero (no
  // attraction), so the contact ends when k x + c x' = 0, before the overlap closes
  // (Schwager & Poeschel 2007): with g = beta w0, wd = w0 sqrt(1 - beta^2),
  //   t_end = (pi - atan(2 g wd / (w0^2 - 2 g^2))) / wd,
  //   e = -x'(t_end) / v0 = e^{-g t_end} (g sin(wd t_end) - wd cos(wd t_end)) / wd,
  // above the classical exp(-beta pi / sqrt(1 - beta^2)).
  for (double beta : {0.05, 0.2}) {
    const double kn = 2e7, r = 0.01, rho = 2000.0, v = 0.2;
    auto s = test::make_sim(kn, kn, 0.0, rho);
    s.laws[0].beta = beta;
    s.walls.push_back(test::line_wall({0, 0}, {0, 1}));
    s.particles.add_disc(0.0, r + 1e-6, r, rho, 0);
    s.particles.vy[0] = -v;
    const double m = rho * kPi * r * r, omega = std::sqrt(0.5 * kn / m);
    s.settings.dt = kPi / omega / 20000.0;
    for (int k = 0; k < 60000; ++k) s.step();
    const double e = s.particles.vy[0] / v;
    const double g = beta * omega, wd = omega * std::sqrt(1 - beta * beta);
    const double t_end = (kPi - std::atan(2 * g * wd / (omega * omega - 2 * g * g))) / wd;
    const double exact =
        std::exp(-g * t_end) * (g * std::sin(wd * t_end) - wd * std::cos(wd * t_end)) / wd;
    const double classical = std::exp(-beta * kPi / std::sqrt(1 - beta * beta));
    EXPECT_NEAR(e / exact, 1.0, 1e-3) << beta;
    EXPECT_GT(e, classical) << beta;
  }
}

}  // namespace
}  // namespace claydem
