// Every file shipped under scenarios/ is valid: scenarios read with the scenario reader,
// calibration targets files (a [calibration] table) with the calibration reader, design
// study files (a [study] table) with the study reader, which reads every grid point of its
// scenario -- so a key renamed in the reader cannot silently break a shipped scenario.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "claydem/io/scenario_reader.h"
#include "claydem/io/study_reader.h"

namespace {

namespace fs = std::filesystem;

TEST(ScenarioFiles, EveryShippedFileIsValid) {
  int scenarios = 0, calibrations = 0, studies = 0;
  for (const auto& e :
       fs::recursive_directory_iterator(fs::path(CLAYDEM_SOURCE_DIR) / "scenarios")) {
    if (e.path().extension() != ".toml") continue;
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    try {
      if (ss.str().find("\n[study]") != std::string::npos) {
        const auto st = claydem::io::read_study_file(e.path().string());
        EXPECT_GT(st.runs(), 0u) << e.path();
        ++studies;
      } else if (ss.str().find("\n[calibration]") != std::string::npos) {
        const auto c = claydem::io::read_calibration_file(e.path().string());
        EXPECT_FALSE(c.targets.empty()) << e.path();
        ++calibrations;
      } else {
        claydem::io::read_scenario_file(e.path().string());
        ++scenarios;
      }
    } catch (const std::exception& x) {
      ADD_FAILURE() << e.path() << ": " << x.what();
    }
  }
  EXPECT_GE(scenarios, 10);
  EXPECT_GE(calibrations, 3);
  EXPECT_GE(studies, 1);
}

}  // namespace
