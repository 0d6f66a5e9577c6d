// Calibration targets files: a valid one reads, on a [lab] scenario and on a stage scenario
// (a back-analysis); each malformed one (tests/data/calibration/bad/) is refused with the
// file, line, key and value named, the keys of one mode in the other included.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "claydem/calibrate/run_calibration.h"
#include "claydem/io/scenario_reader.h"

namespace {

namespace fs = std::filesystem;
const fs::path kDir = fs::path(CLAYDEM_SOURCE_DIR) / "tests" / "data" / "calibration";

TEST(CalibrationReader, ReadsTargetsFreeParametersAndTheLabScenario) {
  const auto c = claydem::io::read_calibration_file((kDir / "clay_small_targets.toml").string());
  ASSERT_EQ(c.targets.size(), 2u);
  EXPECT_EQ(c.targets[0].quantity, "young_modulus_MPa");
  EXPECT_DOUBLE_EQ(c.targets[1].value, 10.0);
  EXPECT_DOUBLE_EQ(c.targets[1].tolerance, 0.05);
  ASSERT_EQ(c.free.size(), 2u);
  EXPECT_EQ(c.free[1].parameter, "an");
  EXPECT_DOUBLE_EQ(c.free[0].lo, 3e6);
  EXPECT_TRUE(c.scenario.lab.enabled);
  EXPECT_GE(c.pair, 0);
  EXPECT_EQ(c.max_evaluations, 12);
  EXPECT_EQ(c.check_seeds, std::vector<uint64_t>{2});
  EXPECT_TRUE(c.seeds.empty());  // the scenario's own sample
}

TEST(CalibrationReader, ReadsAStageScenarioBackAnalysis) {
  const auto c =
      claydem::io::read_calibration_file((kDir / "stage" / "demo_stage_targets.toml").string());
  EXPECT_TRUE(c.stage);
  EXPECT_FALSE(c.scenario.lab.enabled);
  EXPECT_EQ(c.seeds, (std::vector<uint64_t>{1, 2}));
  EXPECT_FALSE(c.own_seed);
  EXPECT_EQ(c.sets, std::vector<std::string>{"stage.settle.max_steps=600"});
  EXPECT_TRUE(c.check_seeds.empty());
  EXPECT_EQ(c.max_evaluations, 10);
  // the scenario carries the fixed sets
  ASSERT_EQ(c.scenario.stages.size(), 2u);
  EXPECT_EQ(c.scenario.stages[0].max_steps, 600);
  ASSERT_EQ(c.targets.size(), 2u);
  EXPECT_EQ(c.targets[0].quantity, "walls.1.displacement_m.1");
  EXPECT_DOUBLE_EQ(c.targets[0].scale, 0.0);
  EXPECT_DOUBLE_EQ(c.targets[1].value, 0.0);
  EXPECT_DOUBLE_EQ(c.targets[1].scale, 10.0);
  EXPECT_DOUBLE_EQ(c.targets[1].weight, 0.5);
  ASSERT_EQ(c.free.size(), 1u);
  EXPECT_EQ(c.free[0].parameter, "stage.lift.max_time_s");
  EXPECT_DOUBLE_EQ(c.free[0].start, 0.004);
  EXPECT_EQ(c.free[0].line, 20);
}

struct Bad {
  const char* file;
  const char* key;
  const char* value;
};

class CalibrationReaderBad : public ::testing::TestWithParam<Bad> {};

TEST_P(CalibrationReaderBad, NamesFileLineKeyAndValue) {
  const Bad& b = GetParam();
  const std::string path = (kDir / "bad" / b.file).string();
  try {
    claydem::io::read_calibration_file(path);
    FAIL() << b.file << " was accepted";
  } catch (const claydem::scenario::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path + ":"), std::string::npos) << m;
    EXPECT_NE(m.find(b.key), std::string::npos) << m;
    EXPECT_NE(m.find(b.value), std::string::npos) << m;
  }
}

// The Table 1 clay's calibration (rolling resistance, free kn, a_n, mu, six samples): E
// is steered by kn, Rt by a_n and, the rotations held, Rc by the contact friction; the
// same targets without rolling resistance leave Rc to the search.
TEST(CalibrationReader, TheTable1ClayFileReadsWithItsSamplesAndStructure) {
  const fs::path f =
      fs::path(CLAYDEM_SOURCE_DIR) / "scenarios" / "calibration" / "clay_table1_full.toml";
  auto c = claydem::io::read_calibration_file(f.string());
  EXPECT_EQ(c.seeds, (std::vector<uint64_t>{11, 12, 13, 14, 15, 16}));
  EXPECT_EQ(c.check_seeds, (std::vector<uint64_t>{2, 3, 4}));
  auto proportional = [](const std::vector<claydem::calibrate::Target>& ts) {
    std::map<std::string, std::string> m;
    for (const auto& t : ts) m[t.name] = t.proportional_to;
    return m;
  };
  auto m = proportional(claydem::calibrate::lab_targets(c));
  EXPECT_EQ(m["young_modulus_MPa"], "kn");
  EXPECT_EQ(m["tensile_strength_kPa"], "an");
  EXPECT_EQ(m["peak_stress_kPa"], "mu");
  c.scenario.pairs[c.pair].terms.rolling.friction = 0.0;  // point bonds: Rc is not mu's
  m = proportional(claydem::calibrate::lab_targets(c));
  EXPECT_EQ(m["peak_stress_kPa"], "");
  EXPECT_EQ(m["young_modulus_MPa"], "kn");
}

// The scenario's refusal is given at the [[free]] table's line.
TEST(CalibrationReader, ABadFreeAddressNamesItsLine) {
  const std::string path = (kDir / "bad" / "stage_hi_out_of_range.toml").string();
  try {
    claydem::io::read_calibration_file(path);
    FAIL() << "accepted";
  } catch (const claydem::scenario::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":11: free[1]", 0), 0u) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, CalibrationReaderBad,
    ::testing::Values(Bad{"unknown_quantity.toml", "target[0].quantity", "stiffness"},
                      Bad{"not_measured.toml", "target[0].quantity", "friction_angle_deg"},
                      Bad{"bad_bounds.toml", "free[0].hi", "1000000"},
                      Bad{"unknown_parameter.toml", "free[0].parameter", "density"},
                      Bad{"zero_target.toml", "target[0].value", "= 0"},
                      Bad{"missing_scenario.toml", "calibration.scenario", "does_not_exist"},
                      // the keys of one mode refused in the other
                      Bad{"stage_material.toml", "calibration.material", "[lab] scenario only"},
                      Bad{"stage_check_seeds.toml", "calibration.check_seeds", "[2, 3]"},
                      Bad{"lab_seeds.toml", "calibration.seeds", "also a check seed"},
                      Bad{"lab_set.toml", "calibration.set", "stage scenario only"},
                      Bad{"lab_scale.toml", "target[0].scale", "0.5"},
                      Bad{"lab_start.toml", "free[0].start", "2000000"},
                      // a stage scenario's own rules
                      Bad{"stage_no_start.toml", "free[0].start", "[0.001, 0.01]"},
                      Bad{"stage_start_outside.toml", "free[0].start", "= 9"},
                      Bad{"stage_zero_value.toml", "target[0].value", "give scale"},
                      Bad{"stage_lo_zero.toml", "free[0].lo", "logarithm"},
                      Bad{"stage_bad_quantity.toml", "target[0].quantity", "final load"},
                      Bad{"stage_set_free.toml", "free[0].parameter", "max_time_s=0.002"},
                      // the scenario read at the start and at both corners of the bounds
                      Bad{"stage_bad_address.toml", "free[0] parameter = \"stage.lift.max_tim_s\"",
                          "unknown key"},
                      Bad{"stage_hi_out_of_range.toml",
                          "free[1] parameter = \"simulation.timestep_safety\", hi 5.0",
                          "out of range"}),
    [](const ::testing::TestParamInfo<Bad>& i) {
      std::string n = fs::path(i.param.file).stem().string();
      return n;
    });

}  // namespace
