// The quasi-static watch of a moving-base run (field/quasi_static.h) against Newton's
// second law: particles resting on a floor put their whole weight on it (departure 0),
// a falling one puts none (departure 1), and the weight is the sum of the bodies' masses
// rho pi r^2 per metre times g, a cluster counted once.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "claydem/field/quasi_static.h"
#include "claydem/run/stage_loop.h"
#include "test_util.h"

namespace claydem {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(QuasiStatic, TheWeightIsTheBodiesMassTimesG) {
  auto s = test::make_sim(1e7, 1e7, 0.3, 2000.0);
  s.settings.gravity = {0.0, -9.81};
  s.particles.add_disc(0.0, 0.5, 0.01, 2000.0, 0);
  s.particles.add_disc(0.1, 0.5, 0.02, 2000.0, 0);
  s.add_cluster({{{0.3, 0.5}, 0.01}, {{0.32, 0.5}, 0.01}}, 2000.0, 0);  // touching discs
  s.rebuild();
  const double m = 2000.0 * kPi * (0.01 * 0.01 + 0.02 * 0.02 + 2 * 0.01 * 0.01);
  EXPECT_NEAR(field::particles_weight(s), m * 9.81, 1e-12 * m * 9.81);
}

// A row of discs on a floor, settled: the floor carries the weight.
step::Simulation discs_on_a_floor() {
  auto s = test::make_sim(1e7, 1e7, 0.3, 2000.0);
  s.settings.gravity = {0.0, -9.81};
  s.settings.local_damping = 0.7;
  for (int k = 0; k < 5; ++k) s.particles.add_disc(0.05 * k, 0.0101, 0.01, 2000.0, 0);
  s.walls.push_back(test::line_wall({0.0, 0.0}, {0.0, 1.0}));
  s.rebuild();
  s.settings.dt = 0.2 * s.estimate_timestep(1.0);
  return s;
}

TEST(QuasiStatic, ARestingLoadIsCarriedWholeAndAFallingOneNot) {
  auto s = discs_on_a_floor();
  for (int k = 0; k < 20000; ++k) s.step();
  const double w = field::particles_weight(s);
  // Newton: at rest, the floor's reaction equals the weight
  EXPECT_NEAR(field::walls_reaction(s), w, 1e-6 * w);
  // the floor removed: free fall, nothing carries the weight
  s.walls.clear();
  s.rebuild();
  s.step();
  EXPECT_EQ(field::walls_reaction(s), 0.0);
}

TEST(QuasiStatic, TheWatchReadsTheMovementStageOnly) {
  scenario::Scenario sc;
  sc.cap_cover.enabled = true;
  sc.cap_cover.lift_stage = "move";
  sc.cap_cover.plate_wall = 0;
  scenario::StageSpec settle, move;
  settle.name = "settle";
  move.name = "move";
  move.history_every = 10;
  sc.stages = {settle, move};
  auto s = discs_on_a_floor();
  for (int k = 0; k < 20000; ++k) s.step();
  field::QuasiStaticWatch watch(sc);
  auto run_stage = [&](const std::string& name, int64_t steps) {
    run::StageLoop loop(s, name, "test", true);
    loop.observe(watch).stop_when([steps](const step::Simulation&, int64_t n) -> run::StopReason {
      return n >= steps ? run::StopReason(run::StopKind::kMaxSteps) : run::StopReason();
    });
    loop.budget(steps, 0.0, false);
    loop.run();
  };
  run_stage("settle", 100);
  EXPECT_EQ(watch.readings().rows, 0) << "no reading before the movement";
  run_stage("move", 100);  // at rest: the walls carry the weight
  EXPECT_EQ(watch.readings().rows, 10);
  EXPECT_LT(watch.readings().force_error_peak, 1e-6);
  // the floor falls away faster than the discs can follow: they lose their support
  s.walls[0].velocity = {0.0, -5.0};
  run_stage("move", 100);
  EXPECT_GT(watch.readings().force_error_peak, 0.99);
  // 100 dt x 5 m/s = 2.5 cm: the first window mixes the rows at rest with the first falling
  // ones; the second holds falling rows only, the first of the largest mean
  const double dt = s.settings.dt, w = field::QuasiStaticWatch::kWindow_m;
  ASSERT_GT(100 * 5.0 * dt, 2 * w);
  const auto [worst, at] = watch.readings().largest_window();
  EXPECT_GT(worst, 0.99);
  EXPECT_DOUBLE_EQ(at, 1.5 * w);
  EXPECT_LT(watch.readings().window_sum[0] / watch.readings().window_rows[0], 0.5);
}

}  // namespace
}  // namespace claydem
