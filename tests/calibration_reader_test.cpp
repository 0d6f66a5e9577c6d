// Calibration targets files: a valid one reads; each malformed one (tests/data/
// calibration/bad/) is refused with the file, line, key and value named.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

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
  } catch (const claydem::spec::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path + ":"), std::string::npos) << m;
    EXPECT_NE(m.find(b.key), std::string::npos) << m;
    EXPECT_NE(m.find(b.value), std::string::npos) << m;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, CalibrationReaderBad,
    ::testing::Values(Bad{"unknown_quantity.toml", "target[0].quantity", "stiffness"},
                      Bad{"not_measured.toml", "target[0].quantity", "friction_angle_deg"},
                      Bad{"bad_bounds.toml", "free[0].hi", "1000000"},
                      Bad{"unknown_parameter.toml", "free[0].parameter", "density"},
                      Bad{"zero_target.toml", "target[0].value", "= 0"},
                      Bad{"missing_scenario.toml", "calibration.scenario", "does_not_exist"}),
    [](const ::testing::TestParamInfo<Bad>& i) {
      std::string n = fs::path(i.param.file).stem().string();
      return n;
    });

}  // namespace
