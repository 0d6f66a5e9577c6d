// `claydem study` end to end on the demo scenario cut short (tests/data/study/demo_grid.toml:
// 2 x 2 grid points x 2 seeds, about 0.1 s a run): study.csv holds every run; a second
// invocation reuses every run and writes the same numbers; the runs give the same outputs
// and state hashes with 1 and 2 threads and under mpirun -np 2; a run that blows up is
// recorded as failed and the command exits 1; a bad axis exits 2 before any run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "browser.h"
#include "command_run.h"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using claydem_test::slurp;

const fs::path kStudy = fs::path(CLAYDEM_SOURCE_DIR) / "tests" / "data" / "study";

fs::path temp(const std::string& tag) {
  const fs::path p =
      fs::temp_directory_path() / ("claydem_study_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

int study(const std::string& file, const fs::path& out, const std::string& extra,
          const std::string& prefix = "") {
  const std::string cmd = prefix + std::string(CLAYDEM_BINARY) + " study " + file + " --out " +
                          out.string() + " " + extra + " > /dev/null 2> " + out.string() + ".err";
  return std::system(cmd.c_str());
}

std::vector<std::vector<std::string>> csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(slurp(p));
  for (std::string line; std::getline(in, line);) {
    rows.emplace_back();
    std::istringstream f(line);
    for (std::string cell; std::getline(f, cell, ',');) rows.back().push_back(cell);
    if (!line.empty() && line.back() == ',') rows.back().push_back("");
  }
  return rows;
}

// The columns of study.csv that a run's results give (all but status and wall time).
std::vector<std::vector<std::string>> results(const fs::path& out) {
  auto rows = csv(out / "study.csv");
  const auto& h = rows.at(0);
  std::vector<size_t> keep;
  for (size_t c = 0; c < h.size(); ++c)
    if (h[c] != "status" && h[c] != "wall_s") keep.push_back(c);
  std::vector<std::vector<std::string>> r;
  for (const auto& row : rows) {
    r.emplace_back();
    for (size_t c : keep) r.back().push_back(c < row.size() ? row[c] : "?");
  }
  return r;
}

std::string state_hash(const fs::path& run) {
  return json::parse(slurp(run / "summary.json"))["state_hash"].get<std::string>();
}

TEST(StudyCommand, RunsTheGridReusesItAndDoesNotDependOnThreads) {
  const std::string file = (kStudy / "demo_grid.toml").string();
  const fs::path two = temp("two"), one = temp("one");
  ASSERT_EQ(study(file, two, "--threads 2"), 0) << slurp(two.string() + ".err");
  const auto rows = csv(two / "study.csv");
  ASSERT_EQ(rows.size(), 9u);  // header + 8 runs
  EXPECT_EQ(rows[0][0], "stage.settle.max_steps");
  EXPECT_EQ(rows[0][2], "seed");
  const json s1 = json::parse(slurp(two / "summary.json"));
  EXPECT_EQ(s1["runs"], 8);
  EXPECT_EQ(s1["runs_ran"], 8);
  EXPECT_EQ(s1["runs_failed"], 0);
  for (size_t k = 1; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k][3], "ran");
    // steps = settle.max_steps + lift.max_steps (both stages cut short); 0 cracks
    EXPECT_EQ(std::stod(rows[k][4]), std::stod(rows[k][0]) + std::stod(rows[k][1])) << k;
    EXPECT_EQ(rows[k][8], "");                // state_hash is a string: an empty cell
    EXPECT_EQ(std::stod(rows[k][9]), 600.0);  // particles
    EXPECT_TRUE(fs::exists(two / rows[k][10] / "summary.json")) << rows[k][10];
  }
  EXPECT_EQ(rows[1][10], "runs/settle.max_steps-600_lift.max_steps-200_seed-1");
  // the study's report: its own charts drawn, a link to each run's report
  claydem_test::expect_report_renders(two, false);
  EXPECT_NE(slurp(two / "report.html").find("href=\"" + rows[1][10] + "/report.html\""),
            std::string::npos);
  EXPECT_GT(fs::file_size(two / "chart_walls.1.force_N.1.png"), 1000u);
  EXPECT_FALSE(fs::exists(two / "chart_steps.png"));  // not charted
  const auto mean = csv(two / "study_mean.csv");
  ASSERT_EQ(mean.size(), 5u);
  EXPECT_EQ(mean[0][3], "steps_mean");
  EXPECT_EQ(mean[1][3], "800");
  EXPECT_EQ(mean[1][4], "0");  // sd over the two seeds
  EXPECT_TRUE(fs::exists(two / "report.txt"));

  // the same command again: every run reused, the same numbers
  const auto first = results(two);
  ASSERT_EQ(study(file, two, "--threads 2 --quiet"), 0) << slurp(two.string() + ".err");
  const json s2 = json::parse(slurp(two / "summary.json"));
  EXPECT_EQ(s2["runs_reused"], 8);
  EXPECT_EQ(s2["runs_ran"], 0);
  EXPECT_EQ(results(two), first);

  // one run's folder gone: the seven others reused, that one run alone on both threads (not
  // on one beside the reused ones), the same state
  const std::string hash1 = state_hash(two / rows[1][10]);
  fs::remove_all(two / rows[1][10]);
  ASSERT_EQ(study(file, two, "--threads 2 --quiet"), 0) << slurp(two.string() + ".err");
  const json s3 = json::parse(slurp(two / "summary.json"));
  EXPECT_EQ(s3["runs_reused"], 7);
  EXPECT_EQ(s3["runs_ran"], 1);
  EXPECT_EQ(json::parse(slurp(two / rows[1][10] / "summary.json"))["threads"], 2);
  EXPECT_EQ(state_hash(two / rows[1][10]), hash1);
  EXPECT_EQ(results(two), first);

  // one thread: the same outputs and the same state of every run
  ASSERT_EQ(study(file, one, "--threads 1 --quiet"), 0) << slurp(one.string() + ".err");
  EXPECT_EQ(json::parse(slurp(one / "summary.json"))["runs_ran"], 8);
  EXPECT_EQ(results(one), first);
  for (size_t k = 1; k < rows.size(); ++k)
    EXPECT_EQ(state_hash(one / rows[k][10]), state_hash(two / rows[k][10])) << rows[k][10];

  // two MPI ranks: run k on rank k mod 2, the same outputs
  if (std::system("command -v mpirun > /dev/null 2>&1") == 0) {
    const fs::path mpi = temp("mpi");
    ASSERT_EQ(study(file, mpi, "--threads 1 --quiet",
                    "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 "
                    "--oversubscribe "),
              0)
        << slurp(mpi.string() + ".err");
    EXPECT_EQ(json::parse(slurp(mpi / "summary.json"))["ranks"], 2);
    EXPECT_EQ(results(mpi), first);
    fs::remove_all(mpi);
    fs::remove(mpi.string() + ".err");
  }
  for (const auto& p : {two, one}) {
    fs::remove_all(p);
    fs::remove(p.string() + ".err");
  }
}

// A run is reused only for the scenario's text it ran: the study's scenario edited, even by
// a comment, every run is run again; unedited, every run is reused.
TEST(StudyCommand, AnEditedScenarioIsRunAgain) {
  const fs::path dir = temp("edited");
  fs::create_directories(dir);
  fs::copy_file(fs::path(CLAYDEM_SOURCE_DIR) / "scenarios" / "demo.toml", dir / "demo.toml");
  std::string grid = slurp(kStudy / "demo_grid.toml");
  const std::string from = "../../../scenarios/demo.toml";
  ASSERT_NE(grid.find(from), std::string::npos);
  grid.replace(grid.find(from), from.size(), "demo.toml");
  std::ofstream(dir / "grid.toml") << grid;
  const fs::path out = dir / "out";
  const std::string file = (dir / "grid.toml").string();
  ASSERT_EQ(study(file, out, "--threads 2 --quiet"), 0) << slurp(out.string() + ".err");
  EXPECT_EQ(json::parse(slurp(out / "summary.json"))["runs_ran"], 8);
  ASSERT_EQ(study(file, out, "--threads 2 --quiet"), 0) << slurp(out.string() + ".err");
  EXPECT_EQ(json::parse(slurp(out / "summary.json"))["runs_reused"], 8);
  std::ofstream(dir / "demo.toml", std::ios::app) << "# edited\n";
  ASSERT_EQ(study(file, out, "--threads 2 --quiet"), 0) << slurp(out.string() + ".err");
  const json s = json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(s["runs_ran"], 8);
  EXPECT_EQ(s["runs_reused"], 0);
  ASSERT_EQ(study(file, out, "--threads 2 --quiet"), 0) << slurp(out.string() + ".err");
  EXPECT_EQ(json::parse(slurp(out / "summary.json"))["runs_reused"], 8);
  fs::remove_all(dir);
}

TEST(StudyCommand, AFailedRunIsRecordedTheOthersGoOnAndTheStatusIsOne) {
  const fs::path out = temp("fail");
  fs::create_directories(out);
  const fs::path file = out.string() + ".toml";
  std::ofstream(file) << "[study]\nscenario = \""
                      << (fs::path(CLAYDEM_SOURCE_DIR) / "scenarios" / "demo.toml").string()
                      << "\"\noutputs = [\"steps\"]\n"
                         "[[study.axis]]\nkey = \"simulation.timestep_s\"\n"
                         "values = [3e-5, 1e-3]\n"  // 1 ms: the demo blows up
                         "[[study.axis]]\nkey = \"stage.settle.max_steps\"\nvalues = [600]\n"
                         "[[study.axis]]\nkey = \"stage.lift.max_steps\"\nvalues = [100]\n";
  EXPECT_EQ(WEXITSTATUS(study(file.string(), out, "--threads 1")), 1);
  EXPECT_NE(slurp(out.string() + ".err").find("1 of 2 runs failed"), std::string::npos)
      << slurp(out.string() + ".err");
  const auto rows = csv(out / "study.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][4], "ran");
  EXPECT_EQ(rows[1][5], "700");
  EXPECT_EQ(rows[2][4], "failed");
  EXPECT_EQ(rows[2][5], "");
  EXPECT_NE(rows[2].back().find("blew up"), std::string::npos) << rows[2].back();
  EXPECT_EQ(json::parse(slurp(out / "summary.json"))["runs_failed"], 1);
  fs::remove_all(out);
  fs::remove(file);
  fs::remove(out.string() + ".err");
}

TEST(StudyCommand, ABadAxisExitsTwoBeforeAnyRun) {
  const fs::path out = temp("bad");
  EXPECT_EQ(WEXITSTATUS(study((kStudy / "bad" / "bad_address.toml").string(), out, "")), 2);
  EXPECT_NE(slurp(out.string() + ".err").find("bad_address.toml:4: study.axis[0]"),
            std::string::npos)
      << slurp(out.string() + ".err");
  EXPECT_FALSE(fs::exists(out));
  fs::remove(out.string() + ".err");
}

}  // namespace
