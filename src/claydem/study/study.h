// claydem::study::run_study -- a design study (claydem study FILE, docs/study.md): the
// stage scenario of a scenario::StudySpec run once per grid point and seed, each run
// independent, into OUT/runs/<name>/ (name: each axis' label and value, then the seed, e.g.
// max_steps-300_an_N_per_m-50000.0_seed-2), then the study's files in OUT
// (study/study_outputs.h) and summary.json, written last.
//
// Resumable: a run whose folder holds a summary.json of the same seed and --set overrides
// is reused, not run again. A run's folder is complete or absent: run::run_stages writes
// into a staging folder, summary.json last (atomically), then renames it onto the target
// (io::OutputDir), so rerunning the same command goes on where it stopped.
// Spread: run k goes to MPI rank k mod N (calibrate/distributed.h); within a rank, runs go
// side by side on its OpenMP threads, each engine on one thread (one run, or one thread:
// the runs one after the other, each on every thread). The engine gives the same bits on
// any thread count, so the results do not depend on N or the threads. Rank 0 collects
// every rank's results and writes the study's files.
// A run that fails (run::RunError) is recorded as failed, with its message; the others go
// on. A signal stops the runs going on (each keeps its staging folder) and starts no other;
// the files are written with what ended, then run::Interrupted is thrown.
#pragma once
#include <cstddef>
#include <string>

#include "claydem/scenario/study.h"

namespace claydem::study {

struct StudyOptions {
  std::string out_dir = "results/study";
  int threads = 0;     // OpenMP threads of each rank (0: the default)
  bool quiet = false;  // no progress line per run
};

struct StudyReport {
  size_t runs = 0, ran = 0, reused = 0, failed = 0, not_finished = 0;
  double wall_seconds = 0.0;
  std::string out_dir;
};

// Every rank calls it (the same report on each).
StudyReport run_study(const scenario::StudySpec& st, const StudyOptions& opt);

}  // namespace claydem::study
