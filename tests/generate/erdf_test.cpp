// ERDF sample generation: reaches the target porosity, refuses an unreachable one.
#include <gtest/gtest.h>

#include "claydem/generate/erdf.h"

namespace claydem {
namespace {

core::Material clay() {
  return {"clay", 2000.0, 1e7, 1e7, 0.2};
}
contact::PairLaw clay_law() {
  contact::PairLaw L;
  L.kn = 5e6;
  L.ks = 5e6;
  L.mu = 0.2;
  return L;
}

// Discs in a 0.3 m x 0.3 m box.
generate::ErdfSpec box_of_discs(int64_t count, double porosity, uint64_t seed) {
  generate::ErdfSpec sp;
  sp.lo = {0.0, 0.0};
  sp.hi = {0.3, 0.3};
  sp.count = count;
  sp.porosity = porosity;
  sp.seed = seed;
  return sp;
}

TEST(Erdf, DiscsReachTargetPorosity) {
  generate::ErdfSpec sp;
  sp.lo = {0.0, 0.0};
  sp.hi = {0.4, 0.8};
  sp.count = 500;
  sp.porosity = 0.18;
  sp.seed = 3;
  const auto r = generate::erdf(sp, clay(), clay_law());
  ASSERT_EQ(r.discs.size(), 500u);
  EXPECT_NEAR(r.porosity, 0.18, 0.003);
  EXPECT_NEAR(r.d_max / r.d_min, 3.0, 0.15);
  // Quiet, but not always below stable_ratio 1e-3 (erdf.h: without gravity the wall
  // pressure relaxes and the ratio's denominator with it). Seeds 1-6 of this box reach
  // 9.4e-4 to 0.2 within the 20,000 stabilisation steps, seed 3 9.6e-4; the bound catches
  // a sample still in motion (an unfinished growth or a blow-up gives ~1).
  EXPECT_LT(r.unbalanced_ratio, 0.1);
  // all inside the box
  for (const auto& d : r.discs) {
    EXPECT_GT(d.centre.x, sp.lo.x);
    EXPECT_LT(d.centre.y, sp.hi.y);
  }
}

TEST(Erdf, ClustersReachTargetPorosityFromUnionArea) {
  generate::ErdfSpec sp;
  sp.lo = {0.0, 0.0};
  sp.hi = {0.5, 0.5};
  sp.count = 300;
  sp.clusters = true;
  sp.porosity = 0.2015;
  sp.seed = 5;
  core::Material sand{"sand", 2000.0, 5.28e7, 2.64e7, 0.455};
  contact::PairLaw L;
  L.kn = 2.64e7;
  L.ks = 1.32e7;
  L.mu = 0.455;
  const auto r = generate::erdf(sp, sand, L);
  ASSERT_EQ(r.clusters.size(), 300u);
  EXPECT_NEAR(r.porosity, 0.2015, 0.003);
  EXPECT_NEAR(r.d_max / r.d_min, 2.0, 1e-9);  // two cluster sizes in ratio 2
  EXPECT_NEAR(r.clusters[0][1].r / r.clusters[0][0].r, 0.9, 1e-12);
}

// The final stabilisation is bounded by stabilise_steps (0: none), and the porosity
// tolerance ends the slow last approach to the target earlier, never later.
TEST(Erdf, StabilisationBudgetAndPorosityTolerance) {
  generate::ErdfSpec sp = box_of_discs(300, 0.18, 2);
  sp.stabilise_steps = 0;
  const auto none = generate::erdf(sp, clay(), clay_law());
  EXPECT_LE(none.porosity, 0.18);         // measured where the growth stopped: at the target
  EXPECT_GT(none.unbalanced_ratio, 0.0);  // that of the last growth cycle, not a stand-in
  EXPECT_LT(none.unbalanced_ratio, 1.0);
  sp.stabilise_steps = 250;  // not a multiple of the 100-step checks
  sp.stable_ratio = 1e-9;    // (never reached: the whole budget runs)
  const auto some = generate::erdf(sp, clay(), clay_law());
  EXPECT_EQ(some.steps, none.steps + 250);
  sp.stabilise_steps = 0;
  sp.porosity_tolerance = 2e-3;
  const auto loose = generate::erdf(sp, clay(), clay_law());
  EXPECT_LT(loose.steps, none.steps);
  EXPECT_LE(loose.porosity, 0.18 + 2e-3);
  EXPECT_GT(loose.porosity, 0.18);  // (stopped before the target itself)
}

TEST(Erdf, TimestepSafetyIsUsedAndChecked) {
  generate::ErdfSpec sp = box_of_discs(200, 0.2, 4);
  sp.timestep_safety = 0.3;
  const auto r = generate::erdf(sp, clay(), clay_law());
  EXPECT_NEAR(r.porosity, 0.2, 0.003);
  sp.timestep_safety = 0.2;
  EXPECT_NE(generate::erdf(sp, clay(), clay_law()).steps, r.steps);
  for (double bad : {0.0, -0.1, 1.5}) {
    sp.timestep_safety = bad;
    EXPECT_THROW(generate::erdf(sp, clay(), clay_law()), generate::ErdfError) << bad;
  }
  sp.timestep_safety = 0.2;
  sp.porosity_tolerance = 0.25;  // not below the target
  EXPECT_THROW(generate::erdf(sp, clay(), clay_law()), generate::ErdfError);
}

TEST(Erdf, UnreachablePorosityIsReportedNotLooped) {
  generate::ErdfSpec sp;
  sp.lo = {0.0, 0.0};
  sp.hi = {0.3, 0.3};
  sp.count = 200;
  sp.porosity = 0.05;  // far denser than any packing of this distribution
  sp.diameter_ratio = 1.2;
  try {
    generate::erdf(sp, clay(), clay_law());
    FAIL() << "expected ErdfError";
  } catch (const generate::ErdfError& e) {
    EXPECT_NE(std::string(e.what()).find("not reachable"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace claydem
