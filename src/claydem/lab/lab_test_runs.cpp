// The laboratory's tests, one line each: a new test is a file of its own (lab/lab_test.h's
// TestRun), a line here and a line in scenario/lab_test_kinds.h.
#include <stdexcept>

#include "claydem/lab/lab_test.h"

namespace claydem::lab::lab_test {

namespace {
constexpr LabTestRun kRuns[] = {
    {scenario::LabTest::kBiaxial, &biaxial},
    {scenario::LabTest::kUnconfined, &unconfined},
    {scenario::LabTest::kTension, &tension},
    {scenario::LabTest::kBrazilian, &brazilian},
};
}  // namespace

std::span<const LabTestRun> lab_test_runs() {
  return kRuns;
}

TestRun lab_test_run(scenario::LabTest test) {
  for (const LabTestRun& r : kRuns)
    if (r.test == test) return r.run;
  throw std::logic_error("a lab test kind without a run");
}

}  // namespace claydem::lab::lab_test
