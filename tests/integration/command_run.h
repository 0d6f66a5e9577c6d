// Helpers of the end-to-end tests: run the claydem command into a fresh temporary results
// folder and read back its exit status, stderr and summary.json.
#pragma once
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace claydem_test {

struct CommandRun {
  int status;
  nlohmann::json summary;  // empty when no summary.json was written
  std::filesystem::path dir;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `claydem <args> --out <temp>/claydem_<tag>_<pid>`, stdout discarded.
inline CommandRun run_claydem(const std::string& args, const std::string& tag) {
  namespace fs = std::filesystem;
  const fs::path out =
      fs::temp_directory_path() / ("claydem_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const fs::path err = out.string() + ".err";
  const std::string cmd = std::string(CLAYDEM_BINARY) + " " + args + " --out " + out.string() +
                          " > /dev/null 2> " + err.string();
  CommandRun r{std::system(cmd.c_str()), {}, out, slurp(err)};
  fs::remove(err);
  std::ifstream in(out / "summary.json");
  if (in) r.summary = nlohmann::json::parse(in);
  return r;
}

// `claydem plot DIR` after deleting `figures` from DIR: every figure comes back, byte for
// byte the one the run drew (the run draws its figures from its files the same way).
inline void expect_plot_redraws(const std::filesystem::path& dir,
                                const std::vector<std::string>& figures) {
  std::vector<std::string> before;
  for (const auto& f : figures) {
    before.push_back(slurp(dir / f));
    EXPECT_GT(before.back().size(), 1000u) << f;
    std::filesystem::remove(dir / f);
  }
  const std::string cmd = std::string(CLAYDEM_BINARY) + " plot " + dir.string() + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  for (size_t k = 0; k < figures.size(); ++k)
    EXPECT_TRUE(slurp(dir / figures[k]) == before[k]) << figures[k] << " redrawn differently";
}

}  // namespace claydem_test

namespace claydem_test {

// `claydem keys --summary SCENARIO` (the keys a study or a back-analysis may name, checked
// before any run) lists exactly the top-level keys of the summary that SCENARIO's run wrote
// (vtk_frames only with --vtk-every).
inline void expect_summary_keys_listed(const nlohmann::json& summary, const std::string& scenario,
                                       const std::string& sets = "") {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("claydem_keys_" + std::to_string(::getpid()));
  const std::string cmd = std::string(CLAYDEM_BINARY) + " keys --summary " + scenario + " " + sets +
                          " > " + out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::istringstream in(slurp(out));
  fs::remove(out);
  std::vector<std::string> listed;
  for (std::string line; std::getline(in, line);) listed.push_back(line.substr(0, line.find(' ')));
  for (auto it = summary.begin(); it != summary.end(); ++it)
    EXPECT_NE(std::find(listed.begin(), listed.end(), it.key()), listed.end())
        << it.key() << " is in the summary, not in claydem keys --summary";
  for (const auto& k : listed)
    if (k != "vtk_frames") {
      EXPECT_TRUE(summary.contains(k)) << k << " listed, not in the summary";
    }
}

}  // namespace claydem_test
