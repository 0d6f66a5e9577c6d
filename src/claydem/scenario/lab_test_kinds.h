// claydem::scenario lab test kinds -- the virtual laboratory's tests as they describe
// themselves (lab/laboratory.h runs them): each one's name in [lab] tests, the macro
// figures it measures (what a calibration may target), whether it runs once per confining
// pressure, and its place in the longest-first order of a series run side by side. The
// scenario reader, the calibration reader and the laboratory read this table.
#pragma once
#include <algorithm>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "claydem/scenario/scenario.h"

namespace claydem::scenario {

struct LabTestKind {
  LabTest test;
  std::string_view name;
  std::span<const std::string_view> measures;  // summary.json figures it gives
  bool per_pressure;  // one test per confining pressure (confining_pressures_kPa)
  int duration_rank;  // 0: the longest to run
};

namespace lab_test_decl {
inline constexpr std::string_view kCompression[] = {"young_modulus_MPa", "poisson_ratio",
                                                    "peak_stress_kPa"};
inline constexpr std::string_view kBiaxial[] = {
    "young_modulus_MPa", "poisson_ratio", "peak_stress_kPa", "cohesion_kPa", "friction_angle_deg"};
inline constexpr std::string_view kTension[] = {"tensile_strength_kPa"};
inline constexpr std::string_view kBrazilian[] = {"tensile_strength_kPa",
                                                  "brazilian_tensile_strength_kPa"};
}  // namespace lab_test_decl

// In the order of the reference's list (and of a series' results).
inline constexpr LabTestKind kLabTestKinds[] = {
    {LabTest::kBiaxial, "biaxial", lab_test_decl::kBiaxial, true, 0},
    {LabTest::kUnconfined, "unconfined", lab_test_decl::kCompression, false, 1},
    {LabTest::kTension, "tension", lab_test_decl::kTension, false, 3},
    {LabTest::kBrazilian, "brazilian", lab_test_decl::kBrazilian, false, 2},
};

inline const LabTestKind& lab_test_kind(LabTest t) {
  for (const LabTestKind& k : kLabTestKinds)
    if (k.test == t) return k;
  return kLabTestKinds[0];
}
inline const LabTestKind* find_lab_test(std::string_view name) {
  for (const LabTestKind& k : kLabTestKinds)
    if (k.name == name) return &k;
  return nullptr;
}
// Every figure some test measures, in the order of the tests' lists.
inline std::vector<std::string_view> lab_figures() {
  std::vector<std::string_view> f;
  for (const LabTestKind& k : kLabTestKinds)
    for (std::string_view m : k.measures)
      if (std::find(f.begin(), f.end(), m) == f.end()) f.push_back(m);
  return f;
}

}  // namespace claydem::scenario
