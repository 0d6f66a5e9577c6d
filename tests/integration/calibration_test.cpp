// claydem calibrate end to end on the reduced clay (tests/data/calibration/): the
// calibrated parameters reproduce E and Rt within tolerance on the calibration sample,
// the outputs are complete, a resumed calibration repeats no lab run and ends with the
// same parameters, and targets the model cannot meet together are reported as such.
#include <gtest/gtest.h>

#include <unistd.h>
#include "browser.h"
#include "command_run.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kCal = fs::path(CLAYDEM_SOURCE_DIR) / "tests" / "data" / "calibration";

using claydem_test::slurp;
using CalRun = claydem_test::CommandRun;

CalRun calibrate(const fs::path& targets, const std::string& tag, const std::string& extra = "") {
  return claydem_test::run_claydem("calibrate " + targets.string() + " --threads 2 " + extra,
                                   "cal_" + tag);
}

// A variant of clay_small_targets.toml in the temporary folder: its scenario by absolute
// path, each (text, replacement) edit applied once, `append` added at the end.
fs::path variant_targets(const std::string& tag,
                         const std::vector<std::pair<std::string, std::string>>& edits,
                         const std::string& append = "") {
  std::string text = slurp(kCal / "clay_small_targets.toml");
  auto replace = [&](const std::string& a, const std::string& b) {
    const size_t k = text.find(a);
    if (k == std::string::npos) {
      ADD_FAILURE() << "clay_small_targets.toml has no '" << a << "'";
      return;
    }
    text.replace(k, a.size(), b);
  };
  replace("scenario = \"clay_small_lab.toml\"",
          "scenario = \"" + (kCal / "clay_small_lab.toml").string() + "\"");
  for (const auto& [a, b] : edits) replace(a, b);
  const fs::path f = fs::temp_directory_path() /
                     ("claydem_cal_" + tag + "_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(f) << text << append;
  return f;
}

TEST(Calibration, ReducedClayEAndRtFromKnAndAn) {
  const CalRun r = calibrate(kCal / "clay_small_targets.toml", "ert");
  ASSERT_EQ(r.status, 0) << r.err;
  const json& s = r.summary;
  EXPECT_TRUE(s["all_targets_met"].get<bool>());
  for (const auto& t : s["targets"]) {
    EXPECT_TRUE(t["met"].get<bool>()) << t["quantity"];
    EXPECT_LE(std::abs(t["relative_error"].get<double>()), t["tolerance"].get<double>());
    EXPECT_EQ(t["fresh_samples"].size(), 1u);
  }
  // the structure phase does most of the work: a handful of evaluations
  EXPECT_LE(s["evaluations"].get<int>(), 6);
  for (const char* f : {"calibrated.toml", "evaluations.csv", "report.txt", "convergence.png",
                        "sensitivity_young_modulus_MPa.png", "check_seed_2/unconfined/history.csv",
                        "evaluations/eval_000/tension/history.csv"})
    EXPECT_TRUE(fs::exists(r.dir / f)) << f;
  claydem_test::expect_report_renders(r.dir, false);
  // calibrated.toml is a ready block: the calibrated kn and a_n
  const std::string toml = slurp(r.dir / "calibrated.toml");
  EXPECT_NE(toml.find("[[material]]"), std::string::npos);
  EXPECT_NE(toml.find("bond_rule = \"law2\""), std::string::npos);
  const double kn = s["parameters"]["kn"]["value"];
  EXPECT_GT(kn, 3e6);
  EXPECT_LT(kn, 3e7);

  // resume from the log: no new lab run is needed, the same parameters come out
  const CalRun again = calibrate(kCal / "clay_small_targets.toml", "resume",
                                 "--resume " + (r.dir / "evaluations.csv").string());
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.summary["parameters"], s["parameters"]);
  EXPECT_FALSE(fs::exists(again.dir / "evaluations" / "eval_000"));
  fs::remove_all(r.dir);
  fs::remove_all(again.dir);
}

// Rc / Rt far above what the failure rule produces (the paper's 17; claydem's law 2
// gives about 4): the calibration ends with the best compromise and says which target
// is out of reach and why, exit status 0.
TEST(Calibration, IncompatibleTargetsEndWithAClearReport) {
  const fs::path f =
      variant_targets("incompatible", {{"max_evaluations = 12", "max_evaluations = 8"}},
                      "\n[[target]]\nquantity = \"peak_stress_kPa\"\nvalue = 170.0\n");
  const CalRun r = calibrate(f, "incompatible");
  fs::remove(f);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(r.summary["all_targets_met"].get<bool>());
  bool named = false;
  for (const auto& t : r.summary["targets"])
    if (!t["met"].get<bool>()) named = named || !t["why_not"].get<std::string>().empty();
  EXPECT_TRUE(named);
  const std::string rep = slurp(r.dir / "report.txt");
  EXPECT_NE(rep.find("NOT MET"), std::string::npos) << rep;
  fs::remove_all(r.dir);
}

// Several calibration samples ([calibration] seeds): every evaluation tests each of them,
// side by side, and is judged on their means; evaluations_seeds.csv has every sample's
// figures, and the summary the best evaluation's.
TEST(Calibration, SeveralSamplesAreJudgedOnTheirMeans) {
  const fs::path f =
      variant_targets("seeds", {{"max_evaluations = 12", "max_evaluations = 3\nseeds = [5, 6]"}});
  const CalRun r = calibrate(f, "seeds");
  ASSERT_EQ(r.status, 0) << r.err;
  const json& s = r.summary;
  EXPECT_EQ(s["seeds"], json::array({5, 6}));
  EXPECT_TRUE(fs::exists(r.dir / "evaluations/eval_000/seed_5/tension/history.csv"));
  EXPECT_TRUE(fs::exists(r.dir / "evaluations/eval_000/seed_6/unconfined/history.csv"));
  // evaluations.csv: the means of evaluations_seeds.csv's rows, to the last bit
  auto rows = [](const fs::path& p) {
    std::ifstream in(p);
    std::string line;
    std::getline(in, line);
    std::vector<std::vector<double>> out;
    while (std::getline(in, line)) {
      std::stringstream ss(line);
      std::string c;
      std::vector<double> v;
      while (std::getline(ss, c, ',')) v.push_back(std::atof(c.c_str()));
      out.push_back(v);
    }
    return out;
  };
  const auto ev = rows(r.dir / "evaluations.csv");        // evaluation, phase, kn, an, E, Rt, J
  const auto sd = rows(r.dir / "evaluations_seeds.csv");  // evaluation, seed, E, Rt
  ASSERT_EQ(sd.size(), 2 * ev.size());
  for (size_t k = 0; k < ev.size(); ++k) {
    EXPECT_EQ(sd[2 * k][0], ev[k][0]);
    EXPECT_EQ(sd[2 * k][1], 5.0);
    EXPECT_EQ(sd[2 * k + 1][1], 6.0);
    for (size_t t = 0; t < 2; ++t) {
      EXPECT_EQ(ev[k][4 + t], (sd[2 * k][2 + t] + sd[2 * k + 1][2 + t]) / 2.0) << k << " " << t;
      EXPECT_NE(sd[2 * k][2 + t], sd[2 * k + 1][2 + t]);  // two different samples
    }
  }
  for (const auto& t : s["targets"]) {
    ASSERT_EQ(t["calibration_samples"].size(), 2u) << t["quantity"];
    EXPECT_DOUBLE_EQ(t["achieved"].get<double>(), (t["calibration_samples"][0].get<double>() +
                                                   t["calibration_samples"][1].get<double>()) /
                                                      2.0);
  }
  // resumed: no evaluation runs again, and the samples' figures come from the old log
  const CalRun again =
      calibrate(f, "seeds_resume", "--resume " + (r.dir / "evaluations.csv").string());
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_FALSE(fs::exists(again.dir / "evaluations" / "eval_000"));
  for (size_t k = 0; k < s["targets"].size(); ++k)
    EXPECT_EQ(again.summary["targets"][k]["calibration_samples"],
              s["targets"][k]["calibration_samples"]);
  EXPECT_EQ(rows(again.dir / "evaluations_seeds.csv"), sd);
  fs::remove(f);
  fs::remove_all(r.dir);
  fs::remove_all(again.dir);
}

// `mpirun -np 2 claydem calibrate`: the fresh-sample checks are spread over two ranks
// (seed 4 on rank 1) and the calibration ends with the same figures and parameters as
// without MPI.
TEST(Calibration, MpiRanksGiveTheSameResult) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const fs::path f = variant_targets("mpi", {{"check_seeds = [2]", "check_seeds = [2, 4]"}});
  const CalRun plain =
      claydem_test::run_claydem("calibrate " + f.string() + " --threads 1 --quiet", "cal_plain");
  ASSERT_EQ(plain.status, 0) << plain.err;
  const fs::path out =
      fs::temp_directory_path() / ("claydem_cal_mpi_out_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 --oversubscribe " +
      std::string(CLAYDEM_BINARY) + " calibrate " + f.string() + " --threads 1 --quiet --out " +
      out.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const json mpi = json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(mpi["mpi_ranks"], 2);
  EXPECT_EQ(plain.summary["mpi_ranks"], 1);
  for (const char* k : {"parameters", "targets", "refinement", "best_evaluation", "evaluations"})
    EXPECT_EQ(plain.summary[k], mpi[k]) << k;
  fs::remove(f);
  fs::remove_all(out);
  fs::remove_all(plain.dir);
}

}  // namespace
