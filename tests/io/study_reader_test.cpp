// Design study files (io/study_reader.h): a valid one reads into its grid; each malformed
// one (tests/data/study/bad/) is refused with the file, the line, the key or axis and the
// value named -- a bad --set address or a value the scenario refuses included, before any
// run. The grid's order and run names' parts (scenario/study.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "claydem/io/study_reader.h"
#include "claydem/scenario/input_error.h"

namespace {

namespace fs = std::filesystem;
const fs::path kDir = fs::path(CLAYDEM_SOURCE_DIR) / "tests" / "data" / "study";

TEST(StudyReader, ReadsTheAxesSeedsOutputsAndTheGrid) {
  const auto st = claydem::io::read_study_file((kDir / "demo_grid.toml").string());
  EXPECT_EQ(fs::path(st.scenario).filename(), "demo.toml");
  EXPECT_EQ(st.seeds, (std::vector<uint64_t>{1, 2}));
  EXPECT_FALSE(st.own_seed);
  ASSERT_EQ(st.outputs.size(), 6u);
  EXPECT_EQ(st.outputs[2], "walls.1.force_N.1");
  EXPECT_EQ(st.chart, std::vector<std::string>{"walls.1.force_N.1"});
  ASSERT_EQ(st.axes.size(), 2u);
  EXPECT_EQ(st.axes[0].key, "stage.settle.max_steps");
  EXPECT_EQ(st.axes[0].text, (std::vector<std::string>{"600", "800"}));  // integers stay so
  EXPECT_EQ(st.axes[1].values, (std::vector<double>{200, 400}));
  // the labels: the shortest tails that tell the axes apart
  EXPECT_EQ(st.axes[0].label, "settle.max_steps");
  EXPECT_EQ(st.axes[1].label, "lift.max_steps");
  EXPECT_EQ(st.points(), 4u);
  EXPECT_EQ(st.runs(), 8u);
  // axis 0 slowest
  EXPECT_EQ(st.overrides(1),
            (std::vector<std::string>{"stage.settle.max_steps=600", "stage.lift.max_steps=400"}));
  EXPECT_EQ(st.point(2), (std::vector<size_t>{1, 0}));
}

struct Bad {
  const char* file;
  const char* key;    // the key or axis the message names
  const char* value;  // and the value, or the problem
};

class StudyReaderBad : public ::testing::TestWithParam<Bad> {};

TEST_P(StudyReaderBad, NamesFileLineKeyAndValue) {
  const Bad& b = GetParam();
  const std::string path = (kDir / "bad" / b.file).string();
  try {
    claydem::io::read_study_file(path);
    FAIL() << b.file << " was accepted";
  } catch (const claydem::scenario::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path + ":"), std::string::npos) << m;
    EXPECT_EQ(m.find(path + ":0:"), std::string::npos) << m;  // a real line
    EXPECT_NE(m.find(b.key), std::string::npos) << m;
    EXPECT_NE(m.find(b.value), std::string::npos) << m;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, StudyReaderBad,
    ::testing::Values(
        Bad{"unknown_key.toml", "unknown key 'study.colour'", "allowed keys: scenario"},
        Bad{"empty_values.toml", "study.axis[0].values", "non-empty array of numbers"},
        // the scenario's own message, behind the study file's axis line
        Bad{"bad_address.toml", "study.axis[0] key = \"stage.lift.max_stepz\"",
            "unknown key 'stage[1].max_stepz'"},
        Bad{"value_out_of_range.toml", "study.axis[1] key = \"simulation.timestep_safety\"",
            "value 1.5: the scenario refuses it"},
        Bad{"four_axes.toml", "study.axis[3]", "allowed one to three axes"},
        Bad{"chart_not_an_output.toml", "study.chart", "not one of the outputs"},
        Bad{"value_twice.toml", "study.axis[0].values", "value 200 given twice"},
        Bad{"seed_axis.toml", "study.axis[0].key", "seeds = [...]"},
        Bad{"no_axis.toml", "[[study.axis]]", "one to three"},
        Bad{"lab_scenario.toml", "study.scenario", "a [lab] scenario"},
        // a summary key the scenario's runs do not write: the nearest ones
        Bad{"unknown_output.toml", "study.outputs", "did you mean 'final_load_kPa'"}),
    [](const ::testing::TestParamInfo<Bad>& i) { return fs::path(i.param.file).stem().string(); });

TEST(StudyReader, OutOfRangeLineIsTheAxisTable) {
  const std::string path = (kDir / "bad" / "value_out_of_range.toml").string();
  try {
    claydem::io::read_study_file(path);
    FAIL();
  } catch (const claydem::scenario::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":7: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("allowed (0, 1]"), std::string::npos) << e.what();
  }
}

}  // namespace
