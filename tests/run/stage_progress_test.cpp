// run::StageProgress: the fraction of a stage's budget done, the time left at the pace so
// far, and lines that stay short whatever the observers add.
#include <gtest/gtest.h>

#include "claydem/run/stage_progress.h"

using claydem::run::StageProgress;

TEST(StageProgress, FractionOfTheBudgetAndTimeLeft) {
  const auto t0 = StageProgress::Clock::now();
  const StageProgress steps("settle", 1000, 0.0, true, 0, 0.0, t0);
  EXPECT_DOUBLE_EQ(steps.fraction(250, 9.0), 0.25);
  EXPECT_DOUBLE_EQ(steps.fraction(2000, 0.0), 1.0);
  // both budgets: whichever is nearer its end
  const StageProgress both("lift", 1000, 2.0, false, 0, 0.0, t0);
  EXPECT_DOUBLE_EQ(both.fraction(250, 1.5), 0.75);
  const StageProgress none("lab", 0, 0.0, true, 0, 0.0, t0);
  EXPECT_LT(none.fraction(250, 1.5), 0.0);
  // a quarter done in 10 s: 30 s left; a stage that may stop earlier says "at most"
  const std::string a = steps.text(250, 250, 0.1, 10.0, 1000, 3, "");
  EXPECT_NE(a.find("at most 25 %, 30 s left"), std::string::npos) << a;
  const std::string b = both.text(500, 500, 1.0, 60.0, 1000, 3, "plate displacement 12.5 cm");
  EXPECT_NE(b.find("  50 %, 60 s left"), std::string::npos) << b;
  EXPECT_EQ(b.find("at most"), std::string::npos) << b;
  EXPECT_NE(b.find("plate displacement 12.5 cm"), std::string::npos) << b;
  // resumed half-way: the pace is that of this part (a quarter more in 30 s: 30 s left)
  const StageProgress resumed("lift", 1000, 0.0, false, 500, 1.0, t0);
  const std::string c = resumed.text(750, 250, 1.5, 30.0, 1000, 0, "");
  EXPECT_NE(c.find("75 %, 30 s left"), std::string::npos) << c;
  // never longer than 300 characters
  EXPECT_LE(both.text(500, 500, 1.0, 60.0, 1000, 3, std::string(1000, 'x')).size(), 300u);
  // no budget: no fraction, no time left
  EXPECT_EQ(none.text(250, 250, 0.1, 10.0, 1000, 0, "").find('%'), std::string::npos);
}
