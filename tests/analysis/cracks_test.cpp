// analysis::find_cracks: failures linked closer than the link distance form cracks of at
// least min_bonds members; the first crack, its confirmation, the crossing of the layer and
// the depth ratio.
#include <gtest/gtest.h>

#include "claydem/analysis/cracks.h"

using claydem::analysis::Failure;
using claydem::analysis::find_cracks;

TEST(Cracks, LinkedFailuresFormACrackIsolatedOnesDoNot) {
  // layer [0, 1], mean diameter 0.2, link 0.25: a column x = 0 growing upwards from the
  // bottom (at displacements 1..5 mm), an isolated failure at x = 5 between them in time.
  std::vector<Failure> f = {{0.0, 0.05, 0.001, true}, {5.0, 0.5, 0.0015, false},
                            {0.0, 0.25, 0.002, true}, {0.0, 0.45, 0.003, true},
                            {0.0, 0.65, 0.004, true}, {0.0, 0.85, 0.005, true}};
  const auto c = find_cracks(f, 0.25, 3, 0.0, 1.0, 0.2);
  EXPECT_EQ(c.count, 1);
  EXPECT_EQ(c.first, 0);                       // the earliest failure of the crack
  EXPECT_DOUBLE_EQ(c.first_confirmed, 0.003);  // its third member
  EXPECT_EQ(c.crack_of[1], -1);                // the isolated failure
  for (int k : {0, 2, 3, 4, 5}) EXPECT_EQ(c.crack_of[k], 0) << k;
  EXPECT_DOUBLE_EQ(c.through, 0.005);    // within one diameter of both faces at the last one
  EXPECT_DOUBLE_EQ(c.depth_ratio, 1.0);  // 0.80 + 0.2 over 1.0
}

TEST(Cracks, ShallowCrackDepthAndNoCrossing) {
  std::vector<Failure> f = {{0.0, 0.9, 0.01, true}, {0.0, 0.8, 0.02, true}, {0.1, 0.7, 0.03, true}};
  const auto c = find_cracks(f, 0.15, 3, 0.0, 1.0, 0.1);
  EXPECT_EQ(c.count, 1);
  EXPECT_LT(c.through, 0.0);
  EXPECT_NEAR(c.depth_ratio, 0.3, 1e-12);                    // 0.2 + 0.1
  const auto none = find_cracks(f, 0.05, 3, 0.0, 1.0, 0.1);  // nothing linked
  EXPECT_EQ(none.count, 0);
  EXPECT_EQ(none.first, -1);
}
