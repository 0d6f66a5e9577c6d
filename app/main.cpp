// The claydem command: parses the command line, then calls the library.
//   claydem run [SCENARIO.toml] [--out DIR] [--threads N] [--quiet] [--seed N]
//               [--set KEY=VALUE ...] [--checkpoint-every STEPS] [--checkpoint-minutes M]
//               [--stop-after STEPS] [--vtk-every STEPS]
//   claydem run --resume CHECKPOINT [--out DIR] [--threads N] [--quiet] [--stop-after STEPS]
//   claydem check FILE.toml [--set KEY=VALUE ...]   validate a scenario, study or calibration
//   claydem plot DIR                 redraw the standard figures of a results folder
//   claydem keys [--summary SCENARIO]   the scenario reference (Markdown), or the summary keys
//   [mpirun -np N] claydem calibrate TARGETS.toml [--out DIR] [--threads N] [--resume CSV]
//   [mpirun -np N] claydem study STUDY.toml [--out DIR] [--threads N] [--quiet]
//                                    a design study: a scenario over a grid of keys and seeds
// Exit status: 0 success (or stopped by --stop-after with a checkpoint), 2 bad input
// (a damaged checkpoint included) or a run that blew up, 130 / 143 interrupted by SIGINT /
// SIGTERM after writing a checkpoint, 1 other failures (a study: some of its runs failed).
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "check_command.h"
#include "claydem/calibrate/distributed.h"
#include "claydem/calibrate/run_calibration.h"
#include "claydem/core/version.h"
#include "claydem/io/keys.h"
#include "claydem/io/number_text.h"
#include "claydem/io/output_dir.h"
#include "claydem/io/scenario_reader.h"
#include "claydem/io/study_reader.h"
#include "claydem/lab/figures.h"
#include "claydem/lab/laboratory.h"
#include "claydem/lab/stage_run.h"
#include "claydem/study/study.h"

namespace claydem::app {
extern const char* const kDefaultScenario;
}

int main(int argc, char** argv) {
  using namespace claydem;
  // OpenMP threads that wait at a barrier spin for a short while only, then sleep: a
  // long spin (GOMP's default) makes every step crawl when the cores are shared with
  // other work. An explicit OMP_WAIT_POLICY / GOMP_SPINCOUNT from the user wins.
  // libgomp reads its environment when it loads, so the program starts itself again
  // with the setting (once; if that fails it simply goes on with the default).
  if (!std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT")) {
    setenv("GOMP_SPINCOUNT", "20000", 0);
    execv("/proc/self/exe", argv);
  }
  CLI::App app{"claydem: discrete element engine and virtual laboratory for cohesive soils"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("claydem ") + claydem::core::kVersion);

  std::string scenario_path, out_dir;
  int threads = 0;
  bool quiet = false;
  CLI::App* run =
      app.add_subcommand("run", "run a scenario (default: the built-in cap-cover bursting test)");
  run->add_option("scenario", scenario_path, "scenario TOML file (omit for the built-in one)");
  run->add_option("--out", out_dir, "results folder (default results/<scenario name>)");
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_flag("--quiet", quiet, "no progress line");
  uint64_t seed = 0;
  CLI::Option* seed_opt =
      run->add_option("--seed", seed, "replaces the scenario's [simulation] seed (another sample)");
  std::vector<std::string> sets;
  const char* set_help =
      "replaces (or adds) one key of the scenario, e.g. --set simulation.timestep_safety=0.4 or "
      "--set stage.lift.max_time_s=2 (an entry of [[stage]], [[material]], [[wall]]... by its "
      "name or index from 0); VALUE is TOML (a string in quotes); checked as the file's own "
      "keys; repeatable";
  // (one value per --set: a vector option would otherwise take the scenario file too)
  CLI::Option* set_opt =
      run->add_option("--set", sets, set_help)->type_name("KEY=VALUE")->allow_extra_args(false);
  std::string resume_path;
  lab::RunOptions ropt;
  run->add_option("--resume", resume_path,
                  "continue the run saved in this checkpoint (its scenario is inside it)")
      ->excludes(seed_opt)
      ->excludes(set_opt);
  run->add_option("--checkpoint-every", ropt.checkpoint_every,
                  "also write checkpoint.bin every this many steps (default: only at the end of "
                  "each stage and by time)")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 62));
  run->add_option("--checkpoint-minutes", ropt.checkpoint_minutes,
                  "write checkpoint.bin every this many minutes of wall time (default 10; 0: off)")
      ->check(CLI::Range(0.0, 1e6));
  run->add_option("--vtk-every", ropt.vtk_every,
                  "write ParaView frames (vtk/*.vtp, particles/contacts/walls.pvd) every this many "
                  "steps and at the end of each stage")
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 62));
  run->add_option("--stop-after", ropt.stop_after,
                  "write a checkpoint and stop after this many steps of this invocation (a "
                  "batch slot; continue with --resume, which takes --stop-after too)")
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 62));

  std::string check_path;
  CLI::App* check =
      app.add_subcommand("check", "validate a scenario, study or calibration file and exit");
  check->add_option("file", check_path, "scenario, study or calibration TOML file")->required();
  std::vector<std::string> check_sets;
  check->add_option("--set", check_sets, set_help)->type_name("KEY=VALUE")->allow_extra_args(false);

  CLI::App* keys = app.add_subcommand("keys", "print the scenario reference (Markdown)");
  std::string summary_of;
  std::vector<std::string> keys_sets;
  keys->add_option("--summary", summary_of,
                   "instead, the summary.json keys this scenario's runs write (a study's outputs, "
                   "a back-analysis' targets)");
  keys->add_option("--set", keys_sets, set_help)->type_name("KEY=VALUE")->allow_extra_args(false);

  std::string plot_dir;
  CLI::App* plot = app.add_subcommand(
      "plot",
      "redraw the standard figures of a results folder from its files (summary.json, CSV, "
      "checkpoint.bin)");
  plot->add_option("dir", plot_dir, "results folder")->required();

  std::string cal_path, cal_out, cal_resume;
  int cal_threads = 0;
  bool cal_quiet = false;
  CLI::App* cal = app.add_subcommand(
      "calibrate",
      "find micro parameters that reproduce macro targets ([lab] scenario), or back-analyse "
      "a stage scenario's --set keys (docs/calibration.md)");
  cal->add_option("targets", cal_path, "calibration targets file (TOML)")->required();
  cal->add_option("--out", cal_out, "results folder (default results/<targets file name>)");
  cal->add_option("--threads", cal_threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  cal->add_option("--resume", cal_resume,
                  "evaluations.csv of an interrupted run of the same file: its evaluations are "
                  "reused");
  cal->add_flag("--quiet", cal_quiet, "no progress lines");

  std::string study_path, study_out;
  int study_threads = 0;
  bool study_quiet = false;
  CLI::App* stu = app.add_subcommand(
      "study", "run a stage scenario over a grid of keys and seeds (docs/study.md)");
  stu->add_option("study", study_path, "study file (TOML)")->required();
  stu->add_option("--out", study_out, "results folder (default results/<study file name>)");
  stu->add_option("--threads", study_threads, "OpenMP threads of each rank (default: all cores)")
      ->check(CLI::Range(1, 1024));
  stu->add_flag("--quiet", study_quiet, "no progress line per run");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*keys) {
      if (!summary_of.empty()) {
        app::print_summary_keys(summary_of, keys_sets);
        return 0;
      }
      std::cout << io::key_reference_markdown();
      return 0;
    }
    if (*plot) {
      const auto drawn = lab::redraw(plot_dir);
      for (const auto& f : drawn)
        std::printf("%s\n", (std::filesystem::path(plot_dir) / f).string().c_str());
      if (drawn.empty()) std::fprintf(stderr, "claydem: %s: no figure to draw\n", plot_dir.c_str());
      return 0;
    }
    if (*cal) {
      // under mpirun: rank 0 runs the calibration, the others its fresh-sample checks
      const calibrate::Ranks rk = calibrate::start_ranks(&argc, &argv);
      struct StopRanks {
        ~StopRanks() { calibrate::stop_ranks(); }
      } stop_ranks_at_exit;
      const spec::CalibrationSpec spec = io::read_calibration_file(cal_path);
      calibrate::CalibrationOptions co;
      co.out_dir =
          !cal_out.empty() ? cal_out : "results/" + std::filesystem::path(cal_path).stem().string();
      co.threads = cal_threads;
      co.quiet = cal_quiet || rk.rank > 0;
      co.resume = cal_resume;
      calibrate::run_calibration(spec, co);
      return 0;
    }
    if (*stu) {
      // under mpirun: run k on rank k mod N; rank 0 writes the study's files
      calibrate::start_ranks(&argc, &argv);
      struct StopRanks {
        ~StopRanks() { calibrate::stop_ranks(); }
      } stop_ranks_at_exit;
      const spec::StudySpec spec = io::read_study_file(study_path);
      study::StudyOptions so;
      so.out_dir = !study_out.empty()
                       ? study_out
                       : "results/" + std::filesystem::path(study_path).stem().string();
      so.threads = study_threads;
      so.quiet = study_quiet;
      const study::StudyReport rep = study::run_study(spec, so);
      if (rep.failed > 0) {
        if (calibrate::ranks().rank == 0)
          std::fprintf(stderr, "claydem: %zu of %zu runs failed (their messages: %s/study.csv)\n",
                       rep.failed, rep.runs, rep.out_dir.c_str());
        return 1;
      }
      if (!study_quiet && calibrate::ranks().rank == 0)
        std::fprintf(stderr, "claydem: %zu runs (%zu ran, %zu reused) in %.2f s; results in %s\n",
                     rep.runs, rep.ran, rep.reused, rep.wall_seconds, rep.out_dir.c_str());
      return 0;
    }
    if (*check) {
      app::check_file(check_path, check_sets);
      return 0;
    }
    if (!resume_path.empty()) {
      if (!scenario_path.empty())
        throw spec::InputError("--resume " + resume_path +
                               ": give a checkpoint or a scenario, not "
                               "both (the checkpoint carries its scenario)");
      ropt.threads = threads;
      ropt.quiet = quiet;
      ropt.out_dir = out_dir;  // empty: the interrupted run's folder
      const lab::RunReport rep =
          lab::resume_stages(resume_path, ropt, [](const lab::SavedScenario& saved) {
            return io::read_scenario_text(saved.text, saved.file, saved.base_dir, saved.seed,
                                          saved.overrides);
          });
      if (!quiet)
        std::fprintf(stderr, "claydem: %lld steps in %.2f s; results in %s\n",
                     static_cast<long long>(rep.steps), rep.wall_seconds,
                     std::filesystem::path(rep.summary_path).parent_path().c_str());
      return 0;
    }
    std::optional<uint64_t> seed_override;
    if (seed_opt->count() > 0) seed_override = seed;
    spec::Scenario sc =
        scenario_path.empty()
            ? io::read_scenario_text(app::kDefaultScenario, "<built-in cap_cover.toml>", ".",
                                     seed_override, sets)
            : io::read_scenario_file(scenario_path, seed_override, sets);
    lab::RunOptions opt = ropt;
    opt.threads = threads;
    opt.quiet = quiet;
    opt.out_dir = !out_dir.empty() ? out_dir
                                   : io::default_results_folder(
                                         scenario_path.empty()
                                             ? "cap_cover"
                                             : std::filesystem::path(scenario_path).stem().string(),
                                         sets, seed_override);
    if (const std::string e = io::earlier_results(opt.out_dir); !e.empty())
      std::fprintf(stderr, "claydem: %s holds %s: this run replaces them\n", opt.out_dir.c_str(),
                   e.c_str());
    for (const auto& w : sc.warnings) std::fprintf(stderr, "claydem: warning: %s\n", w.c_str());
    // a [lab] scenario runs the laboratory series; any other its [[stage]] list
    const lab::RunReport rep = sc.lab.enabled ? lab::run_lab(sc, opt) : lab::run_stages(sc, opt);
    if (!quiet)
      std::fprintf(stderr, "claydem: %lld steps in %.2f s; results in %s\n",
                   static_cast<long long>(rep.steps), rep.wall_seconds,
                   std::filesystem::path(rep.summary_path).parent_path().c_str());
    return 0;
  } catch (const lab::Interrupted& e) {
    std::fprintf(stderr, "\nclaydem: %s\n", e.what());
    return e.signal() ? 128 + e.signal() : 0;
  } catch (const spec::InputError& e) {
    std::fprintf(stderr, "claydem: error: %s\n", e.what());
    calibrate::abort_ranks(2);
    return 2;
  } catch (const lab::RunError& e) {
    std::fprintf(stderr, "claydem: error: %s\n", e.what());
    calibrate::abort_ranks(2);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "claydem: failed: %s\n", e.what());
    calibrate::abort_ranks(1);
    return 1;
  }
}
