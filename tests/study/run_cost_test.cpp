// claydem::study::estimated_work: a run's work against the closed form of its scaling,
// particles x duration / grain size (particles as D^-2 at a fixed thickness, the stable
// timestep as D: the D^-3 of docs/validation.md, "Grain size"); time_left against its own
// closed form.
#include "claydem/study/run_cost.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "claydem/io/scenario_reader.h"

namespace {

using claydem::study::estimated_work;

const std::string kCover = std::string(CLAYDEM_SOURCE_DIR) + "/scenarios/cover_plate_sized.toml";

double work(const std::vector<std::string>& sets) {
  return estimated_work(claydem::io::read_scenario_file(kCover, 1, sets));
}

TEST(RunCost, HalfTheGrainSizeIsEightTimesTheWork) {
  const double w1 = work({});
  EXPECT_GT(w1, 0.0);
  // counts are rounded per layer: within a few parts in 10^4
  EXPECT_NEAR(work({"cover.grain_scale=0.5"}) / w1, 8.0, 8.0 * 1e-3);
  EXPECT_NEAR(work({"cover.grain_scale=1.41"}) / w1, 1.0 / (1.41 * 1.41 * 1.41), 1e-3);
}

TEST(RunCost, ThicknessAndMovementScaleItLinearly) {
  const claydem::scenario::Scenario sc = claydem::io::read_scenario_file(kCover, 1, {});
  ASSERT_EQ(sc.cover.layers.size(), 2u);
  const double sand = 2.0 * static_cast<double>(sc.cover.layers[0].count);  // two-disc clusters
  const double clay = static_cast<double>(sc.cover.layers[1].count);
  const double w1 = work({});
  // twice the sand: twice its discs, the grain sizes unchanged
  EXPECT_NEAR(work({"cover.layer.sand.thickness_m=0.6"}) / w1, (2.0 * sand + clay) / (sand + clay),
              1e-3);
  // a longer lift (within the skirts): the movement's duration, the ramp included once
  const double dur = sc.cover.movement_end / sc.cover.speed + sc.cover.ramp;
  const double dur2 = 0.28 / sc.cover.speed + sc.cover.ramp;
  EXPECT_NEAR(work({"cover.movement_m=0.28"}) / w1, dur2 / dur, 1e-9);
}

TEST(RunCost, ScenariosWithoutAMovingBaseWeighOne) {
  const std::string demo = std::string(CLAYDEM_SOURCE_DIR) + "/scenarios/demo.toml";
  EXPECT_EQ(estimated_work(claydem::io::read_scenario_file(demo, 1, {})), 1.0);
}

}  // namespace

// The time left against its closed form: at a pace of 10 s per unit of work, a run of work 3
// not started (30 s), one of work 2 that has run 5 s (15 s more) and one of work 1 that has
// run past its estimate (0 s, not below): 45 s shared by the two under way side by side.
TEST(RunCost, TheTimeLeftCreditsTheRunsUnderWay) {
  using claydem::study::RunClock;
  using claydem::study::time_left;
  EXPECT_DOUBLE_EQ(time_left({{3.0, -1.0}, {2.0, 5.0}, {1.0, 12.0}}, 10.0), 45.0 / 2.0);
  // one run at a time: the sum; a run just begun counts whole
  EXPECT_DOUBLE_EQ(time_left({{3.0, -1.0}, {2.0, 0.0}}, 10.0), 50.0);
  EXPECT_DOUBLE_EQ(time_left({{2.0, 19.0}}, 10.0), 1.0);
  EXPECT_DOUBLE_EQ(time_left({}, 10.0), 0.0);
}
