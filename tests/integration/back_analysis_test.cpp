// claydem calibrate on a stage scenario (a back-analysis), end to end on the demo scenario
// cut short (runs of about 0.1 s): the plate's lift time is recovered from the plate
// displacement a reference run made at a known value, on two seeds; the outputs are
// complete and the best point reproduces its run; a resumed back-analysis reuses every
// evaluation and ends at the same point; 1 and 2 threads, and 2 MPI ranks, give the same
// evaluations; a target no run gives makes every evaluation fail, and the command says so.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "browser.h"
#include "command_run.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using claydem_test::CommandRun;
using claydem_test::run_claydem;
using claydem_test::slurp;

const fs::path kDemo = fs::path(CLAYDEM_SOURCE_DIR) / "scenarios" / "demo.toml";
const char* const kSettle = "stage.settle.max_steps=600";
const double kTruth = 0.006;  // s: the lift time of the reference run

// A targets file in the temporary folder: the demo's lift time free in [0.002, 0.02] s from
// 0.012 s, the plate's (wall 1's) vertical displacement its target (the plate rises at
// 5 cm/s: 0.3 mm in 0.006 s, in steps of about 3.5e-5 s, 0.6 % of it).
fs::path targets_file(const std::string& tag, const std::string& quantity, double value,
                      int max_evaluations) {
  const fs::path p = fs::temp_directory_path() /
                     ("claydem_ba_" + tag + "_" + std::to_string(::getpid()) + ".toml");
  std::ofstream o(p);
  o << "[calibration]\nscenario = \"" << kDemo.string() << "\"\nseeds = [1, 2]\nset = [\""
    << kSettle << "\"]\nmax_evaluations = " << max_evaluations << "\n\n[[target]]\nquantity = \""
    << quantity << "\"\nvalue = " << std::setprecision(17) << value
    << "\ntolerance = 0.01\n\n[[free]]\nparameter = \"stage.lift.max_time_s\"\nlo = 0.002\nhi = "
       "0.02\nstart = 0.012\n";
  return p;
}

std::vector<std::string> lines(const fs::path& p) {
  std::istringstream in(slurp(p));
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(BackAnalysis, RecoversTheDemoLiftTimeOnTwoSeedsResumesAndDoesNotDependOnThreads) {
  // the reference: the demo at the known lift time
  const CommandRun ref = run_claydem("run " + kDemo.string() + " --quiet --threads 1 --set " +
                                         kSettle + " --set stage.lift.max_time_s=0.006",
                                     "ba_ref");
  ASSERT_EQ(ref.status, 0) << ref.err;
  const double d0 = ref.summary["walls"][1]["displacement_m"][1].get<double>();
  ASSERT_GT(d0, 0.0);
  const fs::path file = targets_file("fit", "walls.1.displacement_m.1", d0, 14);

  const CommandRun r = run_claydem("calibrate " + file.string() + " --threads 2", "ba_fit");
  ASSERT_EQ(r.status, 0) << r.err;
  const json& s = r.summary;
  EXPECT_EQ(s["mode"], "stage");
  EXPECT_TRUE(s["all_targets_met"].get<bool>()) << s.dump(1);
  const double t = s["best_point"]["stage.lift.max_time_s"].get<double>();
  EXPECT_NEAR(t, kTruth, 0.02 * kTruth);
  const json& tg = s["targets"][0];
  EXPECT_LE(std::abs(tg["achieved_mean"].get<double>() - d0), 0.01 * d0);
  EXPECT_TRUE(tg["met"].get<bool>());
  EXPECT_EQ(tg["error_kind"], "relative");
  ASSERT_EQ(tg["per_seed"].size(), 2u);
  EXPECT_EQ(s["evaluations_reused"].get<int>(), 0);
  const int n = s["evaluations"].get<int>();
  EXPECT_LE(n, 14);
  // one progress line per evaluation
  size_t progress = 0;
  for (size_t at = r.err.find("[calibrate] evaluation "); at != std::string::npos;
       at = r.err.find("[calibrate] evaluation ", at + 1))
    ++progress;
  EXPECT_EQ(progress, static_cast<size_t>(n));
  // the files
  for (const char* f : {"evaluations.csv", "evaluations_seeds.csv", "report.txt", "convergence.png",
                        "sensitivity_walls.1.displacement_m.1.png", "best_overrides.txt",
                        "best/seed_1/summary.json", "best/seed_2/summary.json",
                        "evaluations/eval_000/seed_2/history.csv"})
    EXPECT_TRUE(fs::exists(r.dir / f)) << f;
  claydem_test::expect_report_renders(r.dir, false);
  const auto ev = lines(r.dir / "evaluations.csv");
  ASSERT_EQ(ev.size(), static_cast<size_t>(n) + 1);
  EXPECT_EQ(ev[0], "evaluation,phase,stage.lift.max_time_s,walls.1.displacement_m.1,objective");
  const auto es = lines(r.dir / "evaluations_seeds.csv");
  ASSERT_EQ(es.size(), 2 * static_cast<size_t>(n) + 1);
  EXPECT_EQ(es[0], "evaluation,seed,stage.lift.max_time_s,walls.1.displacement_m.1,error");
  // best_overrides.txt: the fixed set, then the free value; it reproduces the best run
  const auto ov = lines(r.dir / "best_overrides.txt");
  ASSERT_EQ(ov.size(), 2u);
  EXPECT_EQ(ov[0], kSettle);
  EXPECT_EQ(ov[1].rfind("stage.lift.max_time_s=", 0), 0u);
  const CommandRun again_run = run_claydem(
      "run " + kDemo.string() + " --quiet --seed 2 --set " + ov[0] + " --set " + ov[1], "ba_best");
  ASSERT_EQ(again_run.status, 0) << again_run.err;
  std::ifstream bs(r.dir / "best/seed_2/summary.json");
  EXPECT_EQ(again_run.summary["state_hash"], json::parse(bs)["state_hash"]);

  // resumed from its log: every evaluation reused, the same best point
  const CommandRun res = run_claydem("calibrate " + file.string() + " --threads 2 --resume " +
                                         (r.dir / "evaluations.csv").string(),
                                     "ba_resume");
  ASSERT_EQ(res.status, 0) << res.err;
  EXPECT_EQ(res.summary["evaluations"].get<int>(), n);
  EXPECT_EQ(res.summary["evaluations_reused"].get<int>(), n);
  EXPECT_EQ(res.summary["evaluations_run"].get<int>(), 0);
  EXPECT_EQ(res.summary["best_point"], s["best_point"]);
  EXPECT_EQ(res.summary["targets"][0]["per_seed"], tg["per_seed"]);
  EXPECT_TRUE(fs::exists(res.dir / "best/seed_1/summary.json"));
  EXPECT_EQ(slurp(res.dir / "evaluations.csv"), slurp(r.dir / "evaluations.csv"));

  // one thread: the same evaluations, bit for bit
  const CommandRun one =
      run_claydem("calibrate " + file.string() + " --threads 1 --quiet", "ba_one");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(slurp(one.dir / "evaluations.csv"), slurp(r.dir / "evaluations.csv"));
  EXPECT_EQ(slurp(one.dir / "evaluations_seeds.csv"), slurp(r.dir / "evaluations_seeds.csv"));
  EXPECT_TRUE(one.err.empty()) << one.err;
  for (const fs::path& d : {r.dir, res.dir, one.dir, ref.dir, again_run.dir}) fs::remove_all(d);
  fs::remove(file);
}

// A target the scenario's summaries have no key for, or that is text: refused before any
// run, with the file, the target's line and the nearest keys.
TEST(BackAnalysis, AnUnknownOrTextTargetIsRefusedBeforeAnyRun) {
  for (const auto& [q, expect] : std::vector<std::pair<std::string, std::string>>{
           {"wall", "did you mean 'walls'"},
           {"state_hash", "is text, not a number"},
           {"energies_J", "give a dotted path to a number"}}) {
    const fs::path file = targets_file("bad", q, 1.0, 3);
    const CommandRun r = run_claydem("calibrate " + file.string() + " --threads 2", "ba_bad");
    EXPECT_EQ(r.status >> 8, 2) << r.err;
    EXPECT_NE(r.err.find(file.string() + ":8:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(r.dir)) << "a refused calibration ran";
    fs::remove(file);
  }
}

// A target that exists in the summaries but holds no number in any run (a wall the demo does
// not have): every evaluation fails, and the report says why.
TEST(BackAnalysis, ATargetNoRunGivesFailsEveryEvaluation) {
  const fs::path file = targets_file("none", "walls.9.force_N.1", 1.0, 3);
  const CommandRun r = run_claydem("calibrate " + file.string() + " --threads 2", "ba_none");
  EXPECT_EQ(r.status >> 8, 2) << r.err;
  EXPECT_NE(r.err.find("every one of the 3 evaluations failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no seed's summary.json has a number at 'walls.9.force_N.1'"),
            std::string::npos)
      << r.err;
  fs::remove(file);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path(), ec))
    if (e.path().filename().string().rfind(r.dir.filename().string() + ".partial-", 0) == 0)
      fs::remove_all(e.path(), ec);
}

// `mpirun -np 2`: seed 2 of each evaluation runs on rank 1, into the same folder; the
// evaluations are those of one process, bit for bit.
TEST(BackAnalysis, MpiRanksGiveTheSameEvaluations) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const fs::path file = targets_file("mpi", "walls.1.displacement_m.1", 3.0e-4, 4);
  const CommandRun plain =
      run_claydem("calibrate " + file.string() + " --threads 1 --quiet", "ba_plain");
  ASSERT_EQ(plain.status, 0) << plain.err;
  const fs::path out = fs::temp_directory_path() / ("claydem_ba_mpi_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 --oversubscribe " +
      std::string(CLAYDEM_BINARY) + " calibrate " + file.string() + " --threads 1 --quiet --out " +
      out.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const json mpi = json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(mpi["mpi_ranks"], 2);
  EXPECT_EQ(slurp(out / "evaluations.csv"), slurp(plain.dir / "evaluations.csv"));
  EXPECT_EQ(slurp(out / "evaluations_seeds.csv"), slurp(plain.dir / "evaluations_seeds.csv"));
  for (const char* k : {"best_point", "targets", "best_evaluation", "evaluations"})
    EXPECT_EQ(plain.summary[k], mpi[k]) << k;
  EXPECT_TRUE(fs::exists(out / "best/seed_2/summary.json"));
  fs::remove(file);
  fs::remove_all(out);
  fs::remove_all(plain.dir);
}

}  // namespace
