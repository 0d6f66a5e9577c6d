// The movement modes of a cover's base (scenario/base_movement.h): every mode reads by its
// name, the profiled ones are the trough and the heave, the rising ones the plate and the
// heave, and a summary's "movement" gives back the mode's columns.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "claydem/scenario/base_movement.h"

namespace claydem {
namespace {

using scenario::BaseMovement;

TEST(MovementModes, EveryModeReadsByItsName) {
  std::set<BaseMovement> seen;
  for (const scenario::MovementMode& k : scenario::kMovementModes) {
    ASSERT_EQ(scenario::find_movement_mode(k.names.mode), &k);
    EXPECT_EQ(&scenario::movement_mode(k.movement), &k);
    EXPECT_STREQ(scenario::movement_names(std::string(k.names.mode)).column, k.names.column);
    seen.insert(k.movement);
  }
  EXPECT_EQ(seen.size(), 4u);
  EXPECT_EQ(scenario::find_movement_mode("sinkhole"), nullptr);
  // a summary without "movement" (written before there were covers) is a plate's
  EXPECT_STREQ(scenario::movement_names(std::string()).mode, "plate");
  EXPECT_EQ(scenario::movement_mode_list(), "\"plate\", \"trapdoor\", \"trough\", \"heave\"");
}

TEST(MovementModes, ProfiledAndRising) {
  EXPECT_TRUE(scenario::movement_mode(BaseMovement::kTrough).profiled);
  EXPECT_TRUE(scenario::movement_mode(BaseMovement::kHeave).profiled);
  EXPECT_FALSE(scenario::movement_mode(BaseMovement::kPlate).profiled);
  EXPECT_FALSE(scenario::movement_mode(BaseMovement::kTrapdoor).profiled);
  EXPECT_TRUE(scenario::base_rises(BaseMovement::kPlate));
  EXPECT_TRUE(scenario::base_rises(BaseMovement::kHeave));
  EXPECT_FALSE(scenario::base_rises(BaseMovement::kTrapdoor));
  EXPECT_FALSE(scenario::base_rises(BaseMovement::kTrough));
}

}  // namespace
}  // namespace claydem
