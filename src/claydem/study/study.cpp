#include "claydem/study/study.h"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "claydem/calibrate/distributed.h"
#include "claydem/core/version.h"
#include "claydem/field/scenario_run.h"
#include "claydem/io/json_path.h"
#include "claydem/io/output_dir.h"
#include "claydem/io/scenario_reader.h"
#include "claydem/report/report_html.h"
#include "claydem/run/side_by_side.h"
#include "claydem/study/run_cost.h"
#include "claydem/study/study_outputs.h"

namespace claydem::study {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string safe_part(const std::string& s) {
  std::string o;
  for (char c : s)
    if (c != '+')
      o +=
          std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' ? c : '_';
  return o;
}

// label-value of each axis, then the seed: readable, and unique (values hold no '_')
std::string run_name(const scenario::StudySpec& st, size_t k) {
  const std::vector<size_t> idx = st.point(k / st.seeds.size());
  std::string name;
  for (size_t a = 0; a < st.axes.size(); ++a)
    name += safe_part(st.axes[a].label) + "-" + safe_part(st.axes[a].text[idx[a]]) + "_";
  return name + "seed-" + std::to_string(st.seeds[k % st.seeds.size()]);
}

// The summary.json of a complete earlier run of the same seed and overrides, or null.
json finished_summary(const fs::path& dir, uint64_t seed, const std::vector<std::string>& ov,
                      const std::string& text) {
  std::ifstream in(dir / "summary.json");
  if (!in) return nullptr;
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("state_hash")) return nullptr;
  if (j.value("seed", uint64_t{0}) != seed || j.value("overrides", json()) != json(ov))
    return nullptr;
  // (the scenario's text as the run read it: a run of a file edited since is run again)
  std::ifstream as_run(dir / "scenario.toml", std::ios::binary);
  if (!as_run) return nullptr;
  std::ostringstream saved;
  saved << as_run.rdbuf();
  if (report::scenario_text_as_run(saved.str()) != text) return nullptr;
  return j;
}

// The scenario file's text as a run's scenario.toml holds it (ended by a newline).
std::string scenario_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream o;
  o << in.rdbuf();
  std::string t = o.str();
  if (!t.empty() && t.back() != '\n') t += '\n';
  return t;
}

struct Share {
  std::vector<RunResult> results;
  int signal = 0;  // the signal that stopped a run (0: none)
};

// This rank's runs (run k to rank k mod size), side by side on its threads.
Share run_share(const scenario::StudySpec& st, const fs::path& out, const StudyOptions& opt) {
  const calibrate::Ranks& rk = calibrate::ranks();
  std::vector<size_t> mine;
  for (size_t k = 0; k < st.runs(); ++k)
    if (static_cast<int>(k % rk.size) == rk.rank) mine.push_back(k);
  Share sh;
  sh.results.resize(mine.size());
  const std::string text = scenario_text(st.scenario);
  std::vector<std::exception_ptr> errors(mine.size());
  std::atomic<bool> stop{false};
  std::atomic<int> signal{0};
  std::atomic<size_t> finished{0};
  // each run's estimated work (study/run_cost.h), for the time left: the runs of a grid
  // point at half the grain size cost eight times as much, not the same
  std::vector<double> work(mine.size(), 1.0);
  for (size_t m = 0; m < mine.size(); ++m) {
    try {
      const size_t k = mine[m];
      work[m] = estimated_work(io::read_scenario_file(st.scenario, st.seeds[k % st.seeds.size()],
                                                      st.run_overrides(k / st.seeds.size())));
    } catch (const scenario::InputError&) {
      // (the run itself reports it)
    }
  }
  std::mutex done_mutex;
  // the runs' clocks (under done_mutex): when each began (< 0: not yet), whether it ended,
  // and the wall time and work of those that ran, for the pace of the time left
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::vector<double> began(mine.size(), -1.0);
  std::vector<uint8_t> ended(mine.size(), 0);
  double wall_ran = 0.0, work_ran = 0.0;
  const std::string who =
      rk.size > 1 ? " [rank " + std::to_string(rk.rank) + "/" + std::to_string(rk.size) + "]" : "";
  auto one = [&](size_t m) {
    const size_t k = mine[m];
    RunResult& r = sh.results[m];
    r.k = k;
    r.name = run_name(st, k);
    r.seed = st.seeds[k % st.seeds.size()];
    r.outputs.assign(st.outputs.size(), kNaN);
    const std::vector<std::string> ov = st.run_overrides(k / st.seeds.size());
    const fs::path dir = out / "runs" / r.name;
    if (stop) {
      r.status = "skipped";
      return;
    }
    json summary = finished_summary(dir, r.seed, ov, text);
    try {
      if (!summary.is_null()) {
        r.status = "reused";
        r.wall_s = summary.value("wall_time_s", kNaN);
      } else {
        {
          const std::lock_guard<std::mutex> lock(done_mutex);
          began[m] = seconds();
        }
        const scenario::Scenario sc = io::read_scenario_file(st.scenario, r.seed, ov);
        run::RunOptions ro;
        ro.out_dir = dir.string();
        ro.quiet = true;  // (the runs' progress lines would interleave)
        ro.threads = 0;   // the thread count is the study's
        const run::RunReport rep = field::run_scenario(sc, ro);
        std::ifstream in(rep.summary_path);
        summary = json::parse(in);
        r.status = "ran";
        r.wall_s = rep.wall_seconds;
      }
      for (size_t o = 0; o < st.outputs.size(); ++o)
        r.outputs[o] = io::number_at(summary, st.outputs[o]);
    } catch (const run::RunError& e) {
      r.status = "failed";
      r.error = e.what();
    } catch (const scenario::InputError& e) {
      // every grid point's scenario was read before the runs: what it refuses now is its
      // generation (an ERDF porosity a thin layer cannot reach), this run's alone
      r.status = "failed";
      r.error = e.what();
    } catch (const run::Interrupted& e) {
      r.status = "interrupted";
      signal = e.signal() ? e.signal() : 2;
      stop = true;
    } catch (...) {
      r.status = "failed";
      errors[m] = std::current_exception();
      stop = true;
    }
    const size_t n = ++finished;
    // the time left at the pace of the runs that ran, the runs still to come weighed by their
    // estimated work, those under way less the time they have run (study/run_cost.h)
    double left = -1.0;
    {
      const std::lock_guard<std::mutex> lock(done_mutex);
      ended[m] = 1;
      if (r.status == "ran" && std::isfinite(r.wall_s)) {
        wall_ran += r.wall_s;
        work_ran += work[m];
      }
      if (work_ran > 0.0) {
        std::vector<RunClock> clocks;
        const double now = seconds();
        for (size_t q = 0; q < mine.size(); ++q)
          if (!ended[q]) clocks.push_back({work[q], began[q] < 0.0 ? -1.0 : now - began[q]});
        left = time_left(clocks, wall_ran / work_ran);
      }
    }
    if (!opt.quiet) {
      char wall[32] = "";
      if (std::isfinite(r.wall_s)) std::snprintf(wall, sizeof wall, ", %.2f s", r.wall_s);
      char left_text[48] = "";
      if (n < mine.size() && left >= 0.0)
        std::snprintf(left_text, sizeof left_text, "; about %.0f s left", left);
      std::fprintf(stderr, "claydem study%s: %zu/%zu done: %s (%s%s)%s\n", who.c_str(), n,
                   mine.size(), r.name.c_str(), r.status.c_str(), wall, left_text);
    }
  };
  // The runs whose folders are complete are reused first, one after the other; the others
  // go side by side, so that a study with one run left gives that run every thread.
  std::vector<size_t> todo;
  for (size_t m = 0; m < mine.size(); ++m) {
    const size_t k = mine[m];
    const fs::path dir = out / "runs" / run_name(st, k);
    if (finished_summary(dir, st.seeds[k % st.seeds.size()], st.run_overrides(k / st.seeds.size()),
                         text)
            .is_null())
      todo.push_back(m);
    else
      one(m);
  }
  run::side_by_side(todo.size(), [&](size_t t) { one(todo[t]); });
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);  // (not a run's failure: I/O and the like)
  sh.signal = signal;
  return sh;
}

}  // namespace

StudyReport run_study(const scenario::StudySpec& st, const StudyOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const fs::path out = opt.out_dir;
  fs::create_directories(out / "runs");
  const Share sh = run_share(st, out, opt);
  json mine = {{"results", json::array()}, {"signal", sh.signal}};
  for (const auto& r : sh.results) mine["results"].push_back(to_json(r));
  const std::vector<std::string> msgs = calibrate::collect(mine.dump());
  json report;
  if (calibrate::ranks().rank == 0) {
    std::vector<RunResult> all(st.runs());
    int signal = 0;
    for (const auto& m : msgs) {
      const json j = json::parse(m);
      for (const auto& r : j["results"]) {
        RunResult x = run_result_from_json(r);
        all[x.k] = std::move(x);
      }
      if (!signal) signal = j["signal"].get<int>();
    }
    size_t ran = 0, reused = 0, failed = 0;
    for (const auto& r : all) {
      ran += r.status == "ran";
      reused += r.status == "reused";
      failed += r.status == "failed";
    }
    const auto stats = point_stats(st, all);
    write_study_csv(st, all, (out / "study.csv").string());
    write_mean_csv(st, stats, (out / "study_mean.csv").string());
    io::write_file_atomic((out / "report.txt").string(), report_text(st, all, stats));
    json files = {"study.csv", "study_mean.csv", "report.txt", "report.html"};
    for (const auto& f : draw_charts(st, stats, out.string())) files.push_back(f);
    json axes = json::array();
    for (const auto& a : st.axes) axes.push_back({{"key", a.key}, {"values", a.values}});
    const double wall = seconds_since(t0);
    const json summary = {{"claydem_version", core::kVersion},
                          {"study_file", st.file},
                          {"scenario", st.scenario},
                          {"axes", axes},
                          {"set", st.sets},
                          {"seeds", st.seeds},
                          {"seeds_from_scenario", st.own_seed},
                          {"outputs", st.outputs},
                          {"chart", st.chart},
                          {"grid_points", st.points()},
                          {"runs", all.size()},
                          {"runs_ran", ran},
                          {"runs_reused", reused},
                          {"runs_failed", failed},
                          {"runs_not_finished", all.size() - ran - reused - failed},
                          {"ranks", calibrate::ranks().size},
                          {"threads", omp_get_max_threads()},
                          {"wall_time_s", wall},
                          {"files", files}};
    io::write_file_atomic((out / "summary.json").string(), summary.dump(2) + "\n");
    report::write_report_html(out.string(), summary, "claydem study: " + st.file, false);
    report = {{"runs", all.size()}, {"ran", ran},   {"reused", reused},
              {"failed", failed},   {"wall", wall}, {"signal", signal}};
  }
  report = json::parse(calibrate::share(report.dump()));
  StudyReport rep;
  rep.runs = report["runs"];
  rep.ran = report["ran"];
  rep.reused = report["reused"];
  rep.failed = report["failed"];
  rep.not_finished = rep.runs - rep.ran - rep.reused - rep.failed;
  rep.wall_seconds = report["wall"];
  rep.out_dir = out.string();
  if (const int sig = report["signal"].get<int>())
    throw run::Interrupted("study stopped: " + std::to_string(rep.not_finished) +
                               " runs not finished (the files of " + rep.out_dir +
                               " hold what ended); the same command goes on",
                           sig);
  return rep;
}

}  // namespace claydem::study
