// The laboratory's tests as one table (lab/lab_test_runs.cpp): every kind the scenario
// declares (scenario/lab_test_kinds.h) has exactly one run, and each runs under its own
// kind's name.
#include <gtest/gtest.h>

#include <set>

#include "claydem/lab/lab_test.h"
#include "claydem/scenario/lab_test_kinds.h"

namespace claydem {
namespace {

TEST(LabTestRuns, EveryDeclaredKindHasOneRun) {
  std::set<scenario::LabTest> runs;
  std::set<lab::lab_test::TestRun> fns;
  for (const auto& r : lab::lab_test::lab_test_runs()) {
    EXPECT_TRUE(runs.insert(r.test).second) << "a kind listed twice";
    EXPECT_TRUE(fns.insert(r.run).second) << "two kinds share a run";
    EXPECT_NE(r.run, nullptr);
  }
  for (const auto& k : scenario::kLabTestKinds) {
    EXPECT_TRUE(runs.count(k.test)) << k.name << " has no run";
  }
  EXPECT_EQ(runs.size(), std::size(scenario::kLabTestKinds));
  EXPECT_EQ(lab::lab_test::lab_test_run(scenario::LabTest::kBiaxial), &lab::lab_test::biaxial);
  EXPECT_EQ(lab::lab_test::lab_test_run(scenario::LabTest::kBrazilian), &lab::lab_test::brazilian);
}

}  // namespace
}  // namespace claydem
