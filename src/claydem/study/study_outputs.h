// claydem::study outputs -- what a design study writes from its runs' results, on rank 0
// once every rank's results are in (study/study.h):
//   study.csv        one row per run: the axis values, seed, status, each output, the run's
//                    folder, wall time, the error of a failed run
//   study_mean.csv   one row per grid point: mean, sample standard deviation and count over
//                    the seeds of each output (runs that ended, finite values only)
//   report.txt       the grid as a table (mean +- sd of each output)
//   chart_*.png      per charted output: its mean against axis 0, one series per value of
//                    axis 1, one chart per value of axis 2
// Numbers are written as the shortest text that reads back as the same double; a missing
// value is an empty cell.
#pragma once
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "claydem/scenario/study.h"

namespace claydem::study {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct RunResult {
  size_t k = 0;      // run index: grid point x seeds + seed index
  std::string name;  // its folder under runs/
  uint64_t seed = 0;
  std::string status;           // ran, reused, failed, interrupted, skipped (after a stop)
  std::vector<double> outputs;  // one per spec output, NaN where missing
  double wall_s = kNaN;         // the run's wall time (a reused run: as it was run)
  std::string error;            // a failed run's message
  bool ended() const { return status == "ran" || status == "reused"; }
};

nlohmann::json to_json(const RunResult& r);
RunResult run_result_from_json(const nlohmann::json& j);

struct Stat {
  double mean = kNaN, sd = kNaN;
  size_t n = 0;
};
// [grid point][output]: over the seeds of that point (`all` indexed by run index)
std::vector<std::vector<Stat>> point_stats(const scenario::StudySpec& st,
                                           const std::vector<RunResult>& all);

void write_study_csv(const scenario::StudySpec& st, const std::vector<RunResult>& all,
                     const std::string& path);
void write_mean_csv(const scenario::StudySpec& st, const std::vector<std::vector<Stat>>& stats,
                    const std::string& path);
std::string report_text(const scenario::StudySpec& st, const std::vector<RunResult>& all,
                        const std::vector<std::vector<Stat>>& stats);
// The charts' file names (relative to `dir`).
std::vector<std::string> draw_charts(const scenario::StudySpec& st,
                                     const std::vector<std::vector<Stat>>& stats,
                                     const std::string& dir);

}  // namespace claydem::study
