// Golden state hashes: every shipped quick scenario, run whole with 1 and 2 threads, ends in
// the state whose hash tests/golden/state_hashes.csv records. A change that is not meant to
// move the physics must leave every row as it is; a change that is meant to move it
// regenerates the table (bash scripts/regenerate_golden.sh) in a commit of its own that says
// why the bits moved.
//
// The table: one row per (case, field): the case's claydem command (run from the checkout,
// with --threads and --out added), the JSON pointer of a state hash in its summary.json, and
// the hash. A command "peers PROBLEM STEPS" runs claydem_peers_bench on the peers' problem
// (its data folder CLAYDEM_PEERS_DIR; the case is skipped, saying so, where it is absent).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command_run.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kTable = fs::path(CLAYDEM_SOURCE_DIR) / "tests" / "golden" / "state_hashes.csv";

struct Row {
  std::string command, field, hash;
};
struct Case {
  std::string name, command;
  std::vector<Row> rows;
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name << " (" << c.command << ")";
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  return out;
}

// The table's cases in their order (rows of one case are consecutive or not: grouped here).
std::vector<Case> read_table() {
  std::ifstream in(kTable);
  std::vector<Case> cases;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("case,", 0) == 0) continue;
    const auto f = split(line);
    if (f.size() != 4)
      throw std::runtime_error(kTable.string() + ": a row without 4 fields: " + line);
    Case* c = nullptr;
    for (auto& k : cases)
      if (k.name == f[0]) c = &k;
    if (!c) {
      cases.push_back({f[0], f[1], {}});
      c = &cases.back();
    }
    c->rows.push_back({f[1], f[2], f[3]});
  }
  return cases;
}

// The case's summary (or the peers bench's JSON) for `threads`; empty with `skip` set when
// the peers' data is not there.
json run_case(const Case& c, int threads, std::string& skip) {
  const std::string tag = "golden_" + c.name + "_t" + std::to_string(threads);
  if (c.command.rfind("peers ", 0) == 0) {
    std::stringstream ss(c.command.substr(6));
    std::string problem, steps;
    ss >> problem >> steps;
    const std::string data = CLAYDEM_PEERS_DIR;
    if (!fs::exists(fs::path(data) / "p3_N10000.xyr")) {
      skip = "the peers' problems are not in " + data + " (CMake's CLAYDEM_PEERS_DIR)";
      return {};
    }
    const fs::path out =
        fs::temp_directory_path() / ("claydem_" + tag + "_" + std::to_string(::getpid()) + ".json");
    const std::string cmd = std::string(CLAYDEM_PEERS_BENCH) + " --problem " + problem +
                            " --steps " + steps + " --threads " + std::to_string(threads) +
                            " --data " + data + " --json " + out.string() + " > /dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream in(out);
    json j = in ? json::parse(in) : json();
    fs::remove(out);
    return j;
  }
  // scenario paths in the table are relative to the checkout
  std::string args = c.command;
  const size_t sp = args.find(' ');
  args = args.substr(0, sp + 1) + std::string(CLAYDEM_SOURCE_DIR) + "/" + args.substr(sp + 1);
  const auto r =
      claydem_test::run_claydem(args + " --quiet --threads " + std::to_string(threads), tag);
  EXPECT_EQ(r.status, 0) << c.command << ": " << r.err;
  fs::remove_all(r.dir);
  return r.summary;
}

std::string value_at(const json& j, const std::string& field) {
  const json::json_pointer ptr(field);
  if (!j.contains(ptr)) return "(missing)";
  return j.at(ptr).is_string() ? j.at(ptr).get<std::string>() : j.at(ptr).dump();
}

// Regeneration: the measured hashes of `c` replace its rows in the table (run serially).
void regenerate(const Case& c, const json& j) {
  std::ifstream in(kTable);
  std::stringstream out;
  std::string line;
  while (std::getline(in, line)) {
    const auto f = split(line);
    if (!line.empty() && line[0] != '#' && f.size() == 4 && f[0] == c.name)
      out << f[0] << "," << f[1] << "," << f[2] << "," << value_at(j, f[2]) << "\n";
    else
      out << line << "\n";
  }
  in.close();
  std::ofstream(kTable) << out.str();
}

class Golden : public ::testing::TestWithParam<Case> {};

TEST_P(Golden, SameStateHashForOneAndTwoThreads) {
  const Case& c = GetParam();
  const bool regen = std::getenv("CLAYDEM_GOLDEN_REGENERATE") != nullptr;
  json first;
  for (int threads : {1, 2}) {
    std::string skip;
    const json j = run_case(c, threads, skip);
    if (!skip.empty()) GTEST_SKIP() << skip;
    ASSERT_FALSE(j.is_null()) << c.command << " wrote no results";
    if (j.contains("threads")) {
      EXPECT_EQ(j["threads"].get<int>(), threads) << c.name;
    }
    for (const Row& r : c.rows) {
      const std::string expected = regen && threads == 2 ? value_at(first, r.field) : r.hash;
      if (regen && threads == 1) continue;
      EXPECT_EQ(value_at(j, r.field), expected)
          << c.name << " (" << c.command << ") " << r.field << " with " << threads
          << " thread(s); if the physics was meant to move: bash scripts/regenerate_golden.sh";
    }
    if (regen && threads == 1) {
      regenerate(c, j);
      first = j;
    }
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(Shipped, Golden, ::testing::ValuesIn(read_table()), case_name);

}  // namespace
