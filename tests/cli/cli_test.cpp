// End-to-end tests of the claydem command (CLAYDEM_BINARY).
//
// Bad input (the corpus tests/data/bad/): `claydem run FILE --out DIR` must exit with
// status 2, print a message naming the file, the line ('file:LINE:'), the key, the value
// and, for range errors, the allowed range, and leave no output folder at all: neither
// DIR nor DIR.partial-* (nor DIR.old-*).
//
// Good input: the demo scenario runs and writes its result files, the broken-bond counts
// of summary.json agree with events.csv, the state hash does not depend on the thread
// count, `claydem check` accepts a good file, and docs/scenario_reference.md is the output
// of `claydem keys`.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include "claydem/io/output_dir.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kSource = CLAYDEM_SOURCE_DIR;
const fs::path kBad = kSource / "tests" / "data" / "bad";
const fs::path kGood = kSource / "tests" / "data" / "good";

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A fresh, empty temporary folder, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() /
            ("claydem_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct Result {
  int status = -1;  // exit status, or -1 when the program did not exit normally
  std::string out, err;
};

// Runs `claydem ARGS` with stdout and stderr captured into files of `tmp` (with
// CLAYDEM_VECTOR_PATH set to `vector_path` when given).
Result claydem(const std::string& args, const TempDir& tmp, const std::string& vector_path = "") {
  const fs::path out = tmp.path() / "stdout.txt", err = tmp.path() / "stderr.txt";
  const std::string env = vector_path.empty() ? "" : "CLAYDEM_VECTOR_PATH=" + vector_path + " ";
  const std::string cmd = env + quote(CLAYDEM_BINARY) + " " + args + " >" + quote(out.string()) +
                          " 2>" + quote(err.string()) + " </dev/null";
  const int rc = std::system(cmd.c_str());
  Result r;
  r.status = (rc != -1 && WIFEXITED(rc)) ? WEXITSTATUS(rc) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string regex_escape(const std::string& s) {
  static const std::string special = R"(\^$.|?*+()[]{})";
  std::string o;
  for (char c : s) {
    if (special.find(c) != std::string::npos) o += '\\';
    o += c;
  }
  return o;
}

// "a|b": true if `text` contains a or b.
bool contains_any(const std::string& text, const std::string& alternatives) {
  size_t start = 0;
  for (;;) {
    const size_t bar = alternatives.find('|', start);
    const std::string alt = alternatives.substr(start, bar - start);
    if (!alt.empty() && text.find(alt) != std::string::npos) return true;
    if (bar == std::string::npos) return false;
    start = bar + 1;
  }
}

// Everything next to `out` whose name starts with "<name of out>." (staging or old
// folders of OutputDir: "<out>.partial-<pid>", "<out>.old-<pid>"), and `out` itself.
std::vector<std::string> output_leftovers(const fs::path& out) {
  std::vector<std::string> found;
  if (fs::exists(out)) found.push_back(out.string());
  const std::string prefix = out.filename().string() + ".";
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) found.push_back(e.path().string());
  return found;
}

// ---------------------------------------------------------------------------------------
// The bad-input corpus.

struct BadCase {
  const char* file;                 // under tests/data/bad/
  const char* key;                  // key (or section) the message must name; nullptr: none applies
  bool range;                       // a range error: the message must say "allowed ..."
  std::vector<std::string> expect;  // further substrings ("a|b": either)
  const char* csv = nullptr;        // the CSV file the error is in, if any
  bool has_line = true;             // false only where no line exists (the file does not exist)
  bool by_check = true;             // false: found only when the model is built (claydem run), not
                         // by claydem check (which reads and validates, generating nothing)
};

// clang-format off
const std::vector<BadCase> kBadCases = {
  // wrong types
  {"wrong_type_number.toml", "material[0].kn_N_per_m", false, {"\"1.0e7\"", "number"}},
  {"wrong_type_integer.toml", "simulation.seed", false, {"1.5", "integer"}},
  {"wrong_type_string.toml", "material[0].name", false, {"= 7", "string"}},
  {"wrong_type_vec2.toml", "simulation.gravity_m_per_s2", false, {"-9.81"}},
  {"simulation_not_table.toml", "simulation", false, {"= 1"}},
  {"material_not_array.toml", "material", false, {"[[material]]"}},
  // unknown keys
  {"unknown_key_top.toml", "titel", false, {"title"}},
  {"unknown_key_section.toml", "material[0].friction", false, {"mu"}},
  {"unknown_key_simulation.toml", "simulation.sed", false, {"seed"}},
  {"unknown_section.toml", "walls", false, {"allowed keys"}},
  // missing sections and keys
  {"missing_material.toml", "[[material]]", false, {}},
  {"missing_stage.toml", "[[stage]]", false, {}},
  {"missing_key.toml", "material[0].mu", false, {"missing"}},
  {"empty.toml", "[[material]]", false, {}},
  {"no_particles.toml", nullptr, false, {"no particles"}},
  // values out of range
  {"negative_stiffness.toml", "material[0].kn_N_per_m", true, {"-10000000|-1e+07|-1.0e7"}},
  {"zero_radius.toml", "disc[0].r_m", true, {"= 0"}},
  {"negative_density.toml", "material[0].density_kg_per_m3", true, {"-2000"}},
  {"jitter_ge_1.toml", "hex_block[0].jitter", true, {"= 1", "[0, 1)"}},
  {"history_every_zero.toml", "stage[0].history_every", true, {"= 0"}},
  {"cap_cover_negative_conductivity.toml", "cap_cover.clay_conductivity_m_per_s", true, {"-1e-09"}},
  {"cap_cover_threshold_below_clay.toml", "cap_cover.tightness_threshold_m_per_s", true, {"5e-10", "above clay_conductivity_m_per_s"}},
  {"cap_cover_aperture_cap_too_wide.toml", "cap_cover.hydraulic_aperture_max_m", true, {"0.01", "(0, 0.001]"}},
  {"cap_cover_reference_curve_in_cm.toml", "cap_cover.reference_curves", true, {"reference_curve_in_cm.csv:4", "= 25", "[-10, 10]"}},
  {"cap_cover_reference_curve_labels.toml", "cap_cover.reference_curve_labels", false, {"2 labels for 1"}},
  {"max_steps_negative.toml", "stage[0].max_steps", true, {"-5"}},
  {"damping_mean_time_negative.toml", "stage[0].damping_mean_time_s", true, {"-0.1", "[0, 1000]"}},
  {"nan_number.toml", "material[0].mu", true, {"nan"}},
  {"inf_number.toml", "material[0].kn_N_per_m", true, {"inf"}},
  // 1e400: a TOML parse error, or inf and then a range error; either names the value.
  {"huge_number.toml", nullptr, false, {"1.0e400|= inf"}},
  {"huge_integer.toml", nullptr, false, {"99999999999999999999"}},
  {"integer_beyond_double.toml", "material[0].density_kg_per_m3", true, {"780033333333333333"}},
  // names and duplicates
  {"unknown_material.toml", "disc[0].material", false, {"sand", "clay"}},
  {"duplicate_material.toml", "material[1].name", false, {"clay", "duplicate"}},
  {"duplicate_pair.toml", "pair[1].materials", false, {"\"clay\"", "line 9"}},
  {"duplicate_pair_swapped.toml", "pair[1].materials", false, {"\"steel\"", "line 16"}},
  {"duplicate_toml_key.toml", "mu", false, {}},
  // pair laws
  {"unknown_bond_rule.toml", "pair[0].bond_rule", false, {"law4", "allowed", "law2"}},
  {"an_without_bond_rule.toml", "pair[0].an_N_per_m", false, {"100000|1e+05", "bond_rule"}},
  {"softening_with_flat_joint.toml", "pair[0].softening_ratio", false, {"flat joint"}},
  {"confinement_with_flat_joint.toml", "pair[0].bond_confinement_gain", false, {"flat joint"}},
  {"water_without_analysis.toml", "water", false, {"[cover] or a [cap_cover]"}},
  {"water_head_negative.toml", "water.head_m", true, {"-0.3"}},
  {"water_pressure_unknown.toml", "water.pressure", false, {"\"darcy\"", "seepage"}},
  // walls
  {"segment_zero_length.toml", "wall[0].p1_m", false, {"0.5", "zero length"}},
  {"line_zero_normal.toml", "wall[0].normal", false, {"= [0", "zero normal"}},
  {"wall_unknown_type.toml", "wall[0].type", false, {"circle", "segment"}},
  // stages
  {"stage_no_stop.toml", "max_steps", false, {"max_time_s"}},
  {"stage_wall_unknown.toml", "stage[0].wall[0].name", false, {"flor"}},
  {"servo_no_max_speed.toml", "servo_max_speed_m_per_s", false, {"100"}},
  {"stage_wall_both.toml", "velocity_m_per_s", false, {"servo_force_N"}},
  // overlapping discs: the second definition, with its line
  {"overlap.toml", "disc[1]", true, {"overlap"}},
  // walls that do not close the sample (gravity and nothing under a particle)
  {"falls_forever.toml", "disc[0]", false, {"meets no wall", "gravity_m_per_s2", "(1, 0.02)"}},
  {"erdf_falls.toml", "erdf[0]", false, {"meet no wall", "[[wall]]"}},
  // ERDF recipes out of range
  {"erdf_porosity_above_1.toml", "erdf[0].porosity", true, {"1.2", "(0, 1)"}},
  {"erdf_porosity_zero.toml", "erdf[0].porosity", true, {"= 0", "(0, 1)"}},
  {"erdf_dmax_below_dmin.toml", "erdf[0].diameter_ratio", true, {"0.5", "[1, 100]"}},
  {"erdf_tolerance_negative.toml", "erdf[0].porosity_tolerance", true, {"-1e-05|-1.0e-5", "[0, 0.01]"}},
  {"erdf_tolerance_above_porosity.toml", "erdf[0].porosity_tolerance", false,
   {"0.008", "below the target porosity (porosity = 0.005)"}},
  {"erdf_safety_zero.toml", "erdf[0].timestep_safety", true, {"= 0", "(0, 1]"}},
  {"erdf_stable_ratio_above_1.toml", "erdf[0].stable_ratio", true, {"= 2", "(0, 1]"}},
  {"erdf_stabilise_negative.toml", "erdf[0].stabilise_steps", true, {"-100", "[0, 1e+10]"}},
  // particles CSV
  {"csv_not_number.toml", "particles_csv[0].file", false, {"abc"}, "csv_not_number.csv"},
  {"csv_missing_field.toml", "particles_csv[0].file", false, {"0.1,0.0,0.01"},
   "csv_missing_field.csv"},
  {"csv_extra_field.toml", "particles_csv[0].file", false, {"clay,7"}, "csv_extra_field.csv"},
  {"csv_negative_radius.toml", "particles_csv[0].file", false, {"-0.01"},
   "csv_negative_radius.csv"},
  {"csv_unknown_material.toml", "particles_csv[0].file", false, {"sand"},
   "csv_unknown_material.csv"},
  {"csv_wrong_header.toml", "particles_csv[0].file", false, {"x,y,radius,material"},
   "csv_wrong_header.csv"},
  {"csv_empty.toml", "particles_csv[0].file", false, {"header"}, "csv_empty.csv"},
  {"csv_nan.toml", "particles_csv[0].file", false, {"nan"}, "csv_nan.csv"},
  // coordinates far beyond the [[disc]] range [-1e9, 1e9]
  {"csv_huge_coordinate.toml", "particles_csv[0].file", true, {"1e15"},
   "csv_huge_coordinate.csv"},
  {"csv_overlap.toml", "particles_csv[0]", true, {"overlap"}, "csv_overlap.csv"},
  {"csv_missing_file.toml", "particles_csv[0].file", false, {"does_not_exist.csv"}},
  // laboratory
  {"lab_negative_pressure.toml", "lab.confining_pressures_kPa", true, {"-20"}},
  {"lab_unknown_test.toml", "lab.tests", false, {"triaxial", "biaxial"}},
  {"lab_biaxial_no_pressure.toml", "lab.tests", false, {"confining_pressures_kPa"}},
  {"lab_with_stage.toml", "[[stage]]", false, {"[lab]"}},
  {"lab_brazilian_not_square.toml", "lab.tests", false, {"square", "0.05 x 0.1"}},
  {"lab_unknown_platen.toml", "lab.platen_material", false, {"steel", "clay, platen"}},
  {"lab_gravity.toml", "simulation.gravity_m_per_s2", false, {"-9.81", "without gravity"}},
  {"lab_unreachable_porosity.toml", "erdf[0].porosity", false, {"0.05", "reach"}, nullptr,
   true, false},
  // not TOML at all
  {"plain_text.toml", nullptr, false, {"TOML"}},
  {"binary_garbage.toml", nullptr, false, {"TOML"}},
  {"binary_no_nul.toml", nullptr, false, {"TOML"}},
  // a file that does not exist: no line to name
  {"does_not_exist.toml", nullptr, false, {"cannot open"}, nullptr, false},
};
// clang-format on

// Files of tests/data/bad/ that are not bad-input cases of the table.
const std::set<std::string> kNotInputCases = {"blowup_tiny_density.toml",
                                              "blowup_large_timestep.toml",
                                              "blowup_soft_contact.toml", "blowup_thrown_out.toml"};

// Test names show the file, not the bytes of the struct.
void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.file;
}

class CliBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(CliBadInput, RunExits2WithFileLineKeyAndLeavesNoOutput) {
  const BadCase& c = GetParam();
  const fs::path scenario = kBad / c.file;
  if (c.has_line) {
    ASSERT_TRUE(fs::exists(scenario)) << scenario;
  }
  TempDir tmp;
  const fs::path out = tmp.path() / "results";
  const Result r = claydem(
      "run " + quote(scenario.string()) + " --out " + quote(out.string()) + " --quiet", tmp);
  const std::string& m = r.err;
  SCOPED_TRACE("stderr: " + m);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(m.find(c.file), std::string::npos) << "message does not name the file " << c.file;
  if (c.csv) {
    EXPECT_NE(m.find(c.csv), std::string::npos) << "message does not name the CSV " << c.csv;
  }
  if (c.has_line) {
    std::string names = regex_escape(c.file);
    if (c.csv) names += "|" + regex_escape(c.csv);
    EXPECT_TRUE(std::regex_search(m, std::regex("(" + names + "):[0-9]+:")))
        << "message has no 'file:LINE:'";
  }
  if (c.key) {
    EXPECT_NE(m.find(c.key), std::string::npos) << "message does not name " << c.key;
  }
  if (c.range) {
    EXPECT_NE(m.find("allowed"), std::string::npos) << "message gives no allowed range";
  }
  for (const auto& e : c.expect) {
    EXPECT_TRUE(contains_any(m, e)) << "message lacks '" << e << "'";
  }
  const auto left = output_leftovers(out);
  EXPECT_TRUE(left.empty()) << "output left behind: " << left.front();
}

TEST_P(CliBadInput, CheckExits2) {
  const BadCase& c = GetParam();
  TempDir tmp;
  const Result r = claydem("check " + quote((kBad / c.file).string()), tmp);
  if (!c.by_check) {
    EXPECT_EQ(r.status, 0) << "stderr: " << r.err;
    return;
  }
  EXPECT_EQ(r.status, 2) << "stderr: " << r.err;
  EXPECT_NE(r.err.find(c.file), std::string::npos) << "stderr: " << r.err;
}

std::string case_name(const ::testing::TestParamInfo<BadCase>& info) {
  std::string n = fs::path(info.param.file).stem().string();
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Cli, CliBadInput, ::testing::ValuesIn(kBadCases), case_name);

// Every scenario of the corpus is a case of the table, so none is silently skipped.
TEST(CliCorpus, EveryBadFileIsInTheTable) {
  std::set<std::string> listed;
  for (const auto& c : kBadCases) listed.insert(c.file);
  for (const auto& e : fs::directory_iterator(kBad)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".toml" && !kNotInputCases.count(name)) {
      EXPECT_TRUE(listed.count(name)) << name << " is not in kBadCases";
    }
  }
}

// A bad input must not touch an existing results folder either.
TEST(CliBadInputOutDir, ExistingOutputFolderIsLeftAlone) {
  TempDir tmp;
  const fs::path out = tmp.path() / "results";
  fs::create_directories(out);
  std::ofstream(out / "summary.json") << "{\"old\": true}\n";
  const Result r = claydem("run " + quote((kBad / "negative_density.toml").string()) + " --out " +
                               quote(out.string()) + " --quiet",
                           tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(slurp(out / "summary.json"), "{\"old\": true}\n");
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++n;
  EXPECT_EQ(n, 1u);
  for (const auto& e : fs::directory_iterator(tmp.path())) {
    EXPECT_EQ(e.path().filename().string().rfind("results.", 0), std::string::npos) << e.path();
  }
}

// The partial history and events a blown-up run keeps (in its staging folder) hold no
// "nan" or "inf": the checks run before every history row.
void expect_no_non_finite_output(const fs::path& dir) {
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".csv") continue;
    ++files;
    std::string text = slurp(e.path());
    for (char& ch : text) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    EXPECT_EQ(text.find("nan"), std::string::npos) << e.path();
    EXPECT_EQ(text.find("inf"), std::string::npos) << e.path();
  }
  EXPECT_GT(files, 0) << "the partial history was kept";
}

// A run that blows up (non-finite positions at the first step) is exit status 2 too
// (app/main.cpp: "2 bad input or a run that blew up"), with a message naming the file.
TEST(CliBlowUp, Exits2NamingTheFile) {
  TempDir tmp;
  const fs::path out = tmp.path() / "results";
  const Result r = claydem("run " + quote((kBad / "blowup_tiny_density.toml").string()) +
                               " --out " + quote(out.string()) + " --quiet",
                           tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("blowup_tiny_density.toml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "a failed run must not leave a results folder";
  expect_no_non_finite_output(tmp.path());
}

// A timestep three times the stable one: the packing gains energy from nothing. The energy
// check stops it within a few hundred steps, long before positions become non-finite,
// naming the step, the energy created and the timestep against its stable estimate.
TEST(CliBlowUp, EnergyCreatedIsCaughtEarlyAndNamesTheTimestep) {
  TempDir tmp;
  const fs::path out = tmp.path() / "results";
  const Result r = claydem("run " + quote((kBad / "blowup_large_timestep.toml").string()) +
                               " --out " + quote(out.string()) + " --quiet",
                           tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  for (const char* s : {"blowup_large_timestep.toml", "energy is created", "at step",
                        "timestep 0.00015 s", "stable estimate"})
    EXPECT_NE(r.err.find(s), std::string::npos) << s << " in: " << r.err;
  const size_t at = r.err.find("at step ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(std::stoll(r.err.substr(at + 8)), 2000) << "caught early";
  EXPECT_FALSE(fs::exists(out)) << "a failed run must not leave a results folder";
  expect_no_non_finite_output(tmp.path());
}

// The likely cause a blow-up message gives follows the symptom: soft springs (a stable
// timestep, yet an overlap beyond half a radius, here against a wall) blame the stiffness;
// a particle leaving the model with a stable timestep blames the velocity or force.
TEST(CliBlowUp, TheLikelyCauseFollowsTheSymptom) {
  struct Case {
    const char* file;
    std::vector<std::string> expect, not_expect;
  };
  for (const Case& c :
       {Case{"blowup_soft_contact.toml",
             {"overlaps wall 'floor'", "stiffness is too low", "overlap = force / kn"},
             {"timestep 0"}},
        Case{"blowup_thrown_out.toml",
             {"particle 0 was thrown out", "m/s", "velocity or a force too large",
              "within its stable estimate"},
             {"too large for the stiffness"}}}) {
    TempDir tmp;
    const fs::path out = tmp.path() / "results";
    const Result r = claydem(
        "run " + quote((kBad / c.file).string()) + " --out " + quote(out.string()) + " --quiet",
        tmp);
    EXPECT_EQ(r.status, 2) << c.file << ": " << r.err;
    EXPECT_NE(r.err.find(c.file), std::string::npos) << r.err;
    for (const auto& e : c.expect)
      EXPECT_NE(r.err.find(e), std::string::npos) << e << " in " << r.err;
    for (const auto& e : c.not_expect)
      EXPECT_EQ(r.err.find(e), std::string::npos) << e << " in " << r.err;
    EXPECT_FALSE(fs::exists(out));
    expect_no_non_finite_output(tmp.path());
  }
}

// A full disk (here: a file size limit, `ulimit -f`, with SIGXFSZ ignored so that writes
// fail with EFBIG as they would with ENOSPC) is an error naming the file, and leaves no
// results folder that looks complete.
TEST(CliFullDisk, WriteFailureIsAnErrorAndNoResultsFolderAppears) {
  TempDir tmp;
  const fs::path out = tmp.path() / "results";
  const fs::path err = tmp.path() / "stderr.txt";
  const std::string cmd = "sh -c 'ulimit -f 20; trap \"\" XFSZ; exec " +
                          std::string(CLAYDEM_BINARY) + " run " +
                          (fs::path(CLAYDEM_SOURCE_DIR) / "scenarios" / "demo.toml").string() +
                          " --quiet --out " + out.string() + "' 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_NE(WEXITSTATUS(rc), 0);
  const std::string m = slurp(err);
  EXPECT_NE(m.find("cannot write"), std::string::npos) << m;
  EXPECT_NE(m.find("disk full"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(out)) << "no results folder after a failed write";
  for (const auto& e : fs::recursive_directory_iterator(tmp.path()))
    EXPECT_NE(e.path().filename(), "summary.json") << e.path();
}

// A staging folder that exists already under this process's name (a resumed run that got
// the pid of the stopped one, as in a container) is never removed: the new staging folder
// takes another name.
TEST(OutputDir, AnExistingStagingFolderIsLeftAlone) {
  TempDir tmp;
  const fs::path target = tmp.path() / "results";
  const fs::path taken = target.string() + ".partial-" + std::to_string(::getpid());
  fs::create_directories(taken);
  std::ofstream(taken / "checkpoint.bin") << "keep me";
  claydem::io::OutputDir dir(target.string());
  EXPECT_TRUE(fs::exists(taken / "checkpoint.bin"));
  const fs::path staging = fs::path(dir.path("x")).parent_path();
  EXPECT_NE(staging, taken);
  EXPECT_EQ(staging.filename().string().rfind("results.partial-", 0), 0u);
  std::ofstream(dir.path("summary.json")) << "{}";
  dir.commit();
  EXPECT_TRUE(fs::exists(target / "summary.json"));
  EXPECT_EQ(slurp(taken / "checkpoint.bin"), "keep me");
}

// `claydem plot` on a folder that is not a results folder: exit 2, naming it.
TEST(CliPlot, NotAResultsFolderIsBadInput) {
  TempDir tmp;
  const Result r = claydem("plot " + quote((tmp.path() / "nothing_here").string()), tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("nothing_here/summary.json"), std::string::npos) << r.err;
}

// ---------------------------------------------------------------------------------------
// Good input.

int data_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  int n = -1;  // the header
  while (std::getline(in, line))
    if (!line.empty()) ++n;
  return std::max(n, 0);
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// Progress into a file (a saved log): plain lines, each stage's budget done in steps of 5 %,
// none overwritten in place, none over 300 characters.
TEST(CliRun, ProgressIntoAFileIsShortPlainLines) {
  TempDir tmp;
  const Result r = claydem("run " + quote((kSource / "scenarios" / "demo.toml").string()) +
                               " --out " + quote((tmp.path() / "demo").string()),
                           tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  std::istringstream in(r.err);
  std::string line;
  int lines = 0, with_fraction = 0;
  while (std::getline(in, line)) {
    ++lines;
    EXPECT_LE(line.size(), 300u) << line;
    with_fraction += line.find(" %") != std::string::npos;
  }
  EXPECT_GE(lines, 5) << r.err;
  EXPECT_GE(with_fraction, 3) << r.err;
}

TEST(CliRun, DemoWritesAllResultsAndEventsMatchSummary) {
  TempDir tmp;
  const fs::path out = tmp.path() / "demo";
  const Result r = claydem("run " + quote((kSource / "scenarios" / "demo.toml").string()) +
                               " --out " + quote(out.string()) + " --quiet",
                           tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f :
       {"summary.json", "history.csv", "events.csv", "particles_final.csv", "final.png"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 0u) << f;
  }
  std::vector<std::string> stray;
  for (const auto& e : fs::directory_iterator(tmp.path()))
    if (e.path().filename().string().rfind("demo.", 0) == 0) stray.push_back(e.path().string());
  EXPECT_TRUE(stray.empty()) << "staging folder left: " << stray.front();
  const nlohmann::json s = read_json(out / "summary.json");
  const int64_t broken =
      s.at("broken_bonds_tensile").get<int64_t>() + s.at("broken_bonds_shear").get<int64_t>();
  EXPECT_EQ(broken, data_rows(out / "events.csv"));
  EXPECT_GT(s.at("bonds_intact").get<int64_t>(), 0);
  EXPECT_EQ(slurp(out / "final.png").substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // the energy balance closes: the bonds installed across a gap (1e-4 m here) are booked
  // as installation work (without that booking the error was 2.7e-3)
  EXPECT_LT(s.at("energies_J").at("balance_error_relative").get<double>(), 2e-4);
}

// --set: one value per occurrence, before or after the scenario file; a bad override is bad
// input (exit status 2, the argument and the allowed range named, no output folder).
TEST(CliSet, OverridesTakeOneValueEachAndABadOneIsBadInput) {
  TempDir tmp;
  const std::string demo = quote((kSource / "scenarios" / "demo.toml").string());
  Result r = claydem(
      "check --set simulation.seed=4 " + demo + " --set simulation.timestep_safety=0.3", tmp);
  EXPECT_EQ(r.status, 0) << r.err;
  const fs::path out = tmp.path() / "bad_set";
  r = claydem("run --set simulation.timestep_safety=2 " + demo + " --out " + quote(out.string()) +
                  " --quiet",
              tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--set simulation.timestep_safety=2: key 'simulation.timestep_safety' = 2"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("allowed (0, 1]"), std::string::npos) << r.err;
  for (const auto& e : fs::directory_iterator(tmp.path()))
    EXPECT_NE(e.path().filename().string().rfind("bad_set", 0), 0u) << e.path();
  r = claydem("run " + demo + " --set stage.nope.max_steps=1 --out " + quote(out.string()), tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("no [[stage]] entry 'nope' (entries: settle, lift)"), std::string::npos)
      << r.err;
}

TEST(CliCheck, GoodFilesAreValid) {
  TempDir tmp;
  for (const fs::path& p : {kGood / "minimal.toml", kSource / "scenarios" / "demo.toml"}) {
    const Result r = claydem("check " + quote(p.string()), tmp);
    EXPECT_EQ(r.status, 0) << p << ": " << r.err;
    EXPECT_NE(r.out.find("valid"), std::string::npos) << r.out;
  }
  const Result r = claydem("check " + quote((kGood / "minimal.toml").string()), tmp);
  EXPECT_NE(r.out.find("3 discs"), std::string::npos) << r.out;
}

// `claydem check` knows a study and a calibration file by their sections and validates each
// whole: a shipped study is valid; a calibration whose target the scenario's summaries do
// not have exits 2 naming the file, the target's line, the key and the nearest ones.
TEST(CliCheck, StudyAndCalibrationFilesAreValidatedWhole) {
  TempDir tmp;
  const Result st = claydem(
      "check " +
          quote((kSource / "scenarios" / "studies" / "cap_cover_geometry_counts.toml").string()),
      tmp);
  EXPECT_EQ(st.status, 0) << st.err;
  EXPECT_NE(st.out.find("valid (study of"), std::string::npos) << st.out;
  const fs::path cal = tmp.path() / "bad_target.toml";
  std::ofstream(cal) << "[calibration]\nscenario = \""
                     << (kSource / "scenarios" / "cap_cover_small.toml").string()
                     << "\"\nmax_evaluations = 3\n\n[[target]]\nquantity = \"final_load_kpa\"\n"
                        "value = 40.0\n\n[[free]]\nparameter = \"stage.lift.max_time_s\"\n"
                        "lo = 0.5\nhi = 2.0\nstart = 1.0\n";
  const Result r = claydem("check " + quote(cal.string()), tmp);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.err.find(cal.string() + ":6:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("target[0].quantity"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean 'final_load_kPa'"), std::string::npos) << r.err;
  // the same file, run: refused before any evaluation (no results folder)
  const Result run = claydem(
      "calibrate " + quote(cal.string()) + " --out " + quote((tmp.path() / "cal").string()), tmp);
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "cal"));
}

// Messages that help: a value far outside its unit's physical range is a warning naming
// the unit; a --set into a [cover] the scenario does not have names the scenarios that have
// one (and those exist, with a [cover]).
TEST(CliMessages, UnitWarningAndTheScenariosOfAMissingSection) {
  TempDir tmp;
  const std::string demo = quote((kSource / "scenarios" / "demo.toml").string());
  const Result w = claydem("check " + demo + " --set material.0.density_kg_per_m3=2.0", tmp);
  EXPECT_EQ(w.status, 0) << w.err;
  EXPECT_NE(w.err.find("warning"), std::string::npos) << w.err;
  EXPECT_NE(w.err.find("density_kg_per_m3' = 2"), std::string::npos) << w.err;
  EXPECT_NE(w.err.find("kg/m3"), std::string::npos) << w.err;
  EXPECT_TRUE(claydem("check " + demo, tmp).err.empty());  // none for a clay's 2000 kg/m3
  const Result c = claydem("check " + demo + " --set cover.movement_m=0.1", tmp);
  EXPECT_EQ(c.status, 2);
  EXPECT_NE(c.err.find("this scenario has no [cover]"), std::string::npos) << c.err;
  for (const char* f : {"cover_plate.toml", "cover_trough.toml", "cover_plate_small.toml",
                        "cover_trough_small.toml"}) {
    EXPECT_NE(c.err.find(f), std::string::npos) << f;
    EXPECT_NE(slurp(kSource / "scenarios" / f).find("\n[cover]"), std::string::npos) << f;
  }
}

// With no --out, a run's folder names the seed and the overrides, so another seed does not
// replace seed 1's results; a run into a folder that holds results says so.
// --vector-path and CLAYDEM_VECTOR_PATH choose the contact kernels' vector path: the same
// bits on each (the pair kernels' own test compares them contact by contact), the one that
// ran named in summary.json; a bad name is refused with the allowed ones, status 2.
TEST(CliRun, EveryVectorPathGivesTheSameBits) {
  TempDir tmp;
  const std::string demo = quote((kSource / "scenarios" / "demo.toml").string());
  std::string hash;
  for (const char* path : {"scalar", "avx2", "avx512"}) {
    const fs::path out = tmp.path() / path;
    const Result r = claydem(
        "run " + demo + " --out " + quote(out.string()) + " --quiet --vector-path " + path, tmp);
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json s = read_json(out / "summary.json");
    const std::string ran = s.at("vector_path").get<std::string>();
    if (std::string(path) == "scalar") EXPECT_EQ(ran, "scalar");
    EXPECT_TRUE(ran == path || ran == "scalar" || ran == "avx2") << path << " ran as " << ran;
    if (hash.empty()) hash = s.at("state_hash").get<std::string>();
    EXPECT_EQ(s.at("state_hash").get<std::string>(), hash) << path;
  }
  const Result bad = claydem("run " + demo + " --vector-path sse2", tmp);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("sse2"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("avx512"), std::string::npos) << bad.err;
  const fs::path out = tmp.path() / "env";
  const Result bad_env =
      claydem("run " + demo + " --out " + quote(out.string()) + " --quiet", tmp, "neon");
  EXPECT_EQ(bad_env.status, 2);
  EXPECT_NE(bad_env.err.find("CLAYDEM_VECTOR_PATH = \"neon\""), std::string::npos) << bad_env.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing written";
}

TEST(CliRun, TheDefaultFolderNamesTheSeedAndOverridesAndAReplacementIsSaid) {
  TempDir tmp;
  const std::string demo = quote((kSource / "scenarios" / "demo.toml").string());
  const std::string base = "cd " + quote(tmp.path().string()) + " && " + quote(CLAYDEM_BINARY);
  auto run = [&](const std::string& args) {
    return std::system((base + " run " + demo + " --quiet " + args + " 2> " +
                        quote((tmp.path() / "err.txt").string()))
                           .c_str());
  };
  ASSERT_EQ(run("--set stage.settle.max_steps=50 --set stage.lift.max_steps=50"), 0);
  const fs::path one =
      tmp.path() / "results" / "demo_stage.settle.max_steps-50_stage.lift.max_steps-50";
  EXPECT_TRUE(fs::exists(one / "summary.json")) << one;
  ASSERT_EQ(run("--set stage.settle.max_steps=50 --set stage.lift.max_steps=50 --seed 2"), 0);
  EXPECT_TRUE(fs::exists(one.string() + "_seed-2/summary.json"));
  EXPECT_TRUE(fs::exists(one / "summary.json"));  // seed 1's are still there
  EXPECT_EQ(slurp(tmp.path() / "err.txt").find("holds the results"), std::string::npos);
  ASSERT_EQ(run("--set stage.settle.max_steps=50 --set stage.lift.max_steps=50 --seed 2"), 0);
  const std::string err = slurp(tmp.path() / "err.txt");
  EXPECT_NE(err.find("holds the results of an earlier run of"), std::string::npos) << err;
  EXPECT_NE(err.find("seed 2"), std::string::npos) << err;
}

TEST(CliKeys, ReferenceDocIsTheOutputOfKeys) {
  const fs::path doc = kSource / "docs" / "scenario_reference.md";
  if (!fs::exists(doc)) GTEST_SKIP() << doc << " does not exist yet";
  TempDir tmp;
  const Result r = claydem("keys", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(doc), r.out)
      << "docs/scenario_reference.md is stale: regenerate it with `claydem keys > "
         "docs/scenario_reference.md`";
}

}  // namespace
