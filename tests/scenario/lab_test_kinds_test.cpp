// The laboratory's test kinds (scenario/lab_test_kinds.h): every kind reads by its name, the
// figures a calibration may target are the union of what the kinds measure, and a series
// run side by side starts its longest test first.
#include <gtest/gtest.h>

#include <set>

#include "claydem/io/scenario_reader.h"
#include "claydem/scenario/lab_test_kinds.h"

namespace claydem {
namespace {

TEST(LabTestKinds, EveryKindReadsByItsName) {
  std::set<scenario::LabTest> seen;
  for (const scenario::LabTestKind& k : scenario::kLabTestKinds) {
    ASSERT_EQ(scenario::find_lab_test(k.name), &k);
    EXPECT_EQ(&scenario::lab_test_kind(k.test), &k);
    seen.insert(k.test);
  }
  EXPECT_EQ(seen.size(), 4u);
  EXPECT_EQ(scenario::find_lab_test("shear"), nullptr);
  // only the biaxial test runs once per confining pressure
  for (const scenario::LabTestKind& k : scenario::kLabTestKinds)
    EXPECT_EQ(k.per_pressure, k.test == scenario::LabTest::kBiaxial) << k.name;
}

TEST(LabTestKinds, FiguresAreWhatTheKindsMeasure) {
  const auto f = scenario::lab_figures();
  const std::set<std::string_view> got(f.begin(), f.end());
  const std::set<std::string_view> want = {"young_modulus_MPa",
                                           "poisson_ratio",
                                           "peak_stress_kPa",
                                           "cohesion_kPa",
                                           "friction_angle_deg",
                                           "tensile_strength_kPa",
                                           "brazilian_tensile_strength_kPa"};
  EXPECT_EQ(got, want);
  EXPECT_EQ(f.size(), want.size());  // each once
}

TEST(LabTestKinds, DurationRanksOrderTheSeries) {
  std::set<int> ranks;
  for (const scenario::LabTestKind& k : scenario::kLabTestKinds) ranks.insert(k.duration_rank);
  EXPECT_EQ(ranks.size(), 4u);  // a strict order
  EXPECT_EQ(scenario::lab_test_kind(scenario::LabTest::kBiaxial).duration_rank, 0);
  EXPECT_LT(scenario::lab_test_kind(scenario::LabTest::kBrazilian).duration_rank,
            scenario::lab_test_kind(scenario::LabTest::kTension).duration_rank);
}

}  // namespace
}  // namespace claydem
