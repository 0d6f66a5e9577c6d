#include "claydem/calibrate/scenario_calibration.h"
#include "claydem/report/report_html.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "claydem/calibrate/calibration_plots.h"
#include "claydem/calibrate/calibrator.h"
#include "claydem/calibrate/distributed.h"
#include "claydem/core/version.h"
#include "claydem/field/scenario_run.h"
#include "claydem/io/json_path.h"
#include "claydem/io/number_text.h"
#include "claydem/io/output_dir.h"
#include "claydem/io/override_text.h"
#include "claydem/io/scenario_reader.h"
#include "claydem/run/side_by_side.h"

namespace claydem::calibrate {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// One seed's run of one evaluation: its figure for each target (NaN where its summary.json
// has no number there), or why it failed.
struct SeedRun {
  uint64_t seed = 0;
  std::vector<double> figures;
  std::string error;  // "" when the run ended
};

json seed_to_json(const SeedRun& r) {
  json f = json::array();
  for (double v : r.figures) f.push_back(std::isfinite(v) ? json(v) : json(nullptr));
  return {{"seed", r.seed}, {"figures", f}, {"error", r.error}};
}
SeedRun seed_from_json(const json& j) {
  SeedRun r;
  r.seed = j["seed"].get<uint64_t>();
  for (const auto& v : j["figures"]) r.figures.push_back(v.is_number() ? v.get<double>() : NAN);
  r.error = j["error"].get<std::string>();
  return r;
}

std::string seed_folder(uint64_t seed) {
  return "seed_" + std::to_string(seed);
}
std::string eval_folder(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "evaluations/eval_%03d", index);
  return name;
}

// The seeds of this rank's share of one evaluation at x (seed k to rank k mod size), side
// by side on the rank's threads; the other entries keep only their seed.
std::vector<SeedRun> run_seeds(const scenario::CalibrationSpec& spec, const std::vector<double>& x,
                               const std::string& eval_dir, int rank, int size) {
  const size_t ns = spec.seeds.size();
  std::vector<size_t> mine;
  for (size_t k = 0; k < ns; ++k)
    if (static_cast<int>(k % size) == rank) mine.push_back(k);
  std::vector<SeedRun> out(ns);
  for (size_t k = 0; k < ns; ++k) out[k].seed = spec.seeds[k];
  std::vector<std::exception_ptr> errors(mine.size());
  const std::vector<std::string> ov = io::calibration_overrides(spec, x);
  auto one = [&](size_t m) {
    SeedRun& r = out[mine[m]];
    r.figures.assign(spec.targets.size(), NAN);
    try {
      const scenario::Scenario sc = io::read_scenario_file(
          spec.scenario.file, spec.own_seed ? std::nullopt : std::optional<uint64_t>(r.seed), ov);
      run::RunOptions ro;
      ro.out_dir = (fs::path(eval_dir) / seed_folder(r.seed)).string();
      ro.quiet = true;  // one progress line per evaluation instead
      ro.threads = 0;   // the thread count is the calibration's
      const run::RunReport rep = field::run_scenario(sc, ro);
      std::ifstream in(rep.summary_path);
      const json summary = json::parse(in);
      for (size_t t = 0; t < spec.targets.size(); ++t)
        r.figures[t] = io::number_at(summary, spec.targets[t].quantity);
    } catch (const run::RunError& e) {
      r.error = e.what();
    } catch (const scenario::InputError& e) {
      // every corner was read before the search: what is refused now is this run's
      // generation (an ERDF porosity a thin layer cannot reach)
      r.error = e.what();
    } catch (...) {
      errors[m] = std::current_exception();  // (a signal, I/O: not the candidate's failure)
    }
  };
  run::side_by_side(mine.size(), one);
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

std::string csv_header(const scenario::CalibrationSpec& spec) {
  std::string h = "evaluation,phase";
  for (const auto& p : spec.free) h += "," + p.parameter;
  for (const auto& t : spec.targets) h += "," + t.quantity;
  return h + ",objective";
}
std::string seeds_header(const scenario::CalibrationSpec& spec) {
  std::string h = "evaluation,seed";
  for (const auto& p : spec.free) h += "," + p.parameter;
  for (const auto& t : spec.targets) h += "," + t.quantity;
  return h + ",error";
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// evaluations.csv of an earlier run of the same file: the calibrator's cache.
std::vector<Evaluation> read_log(const std::string& path, const scenario::CalibrationSpec& spec) {
  std::ifstream in(path);
  if (!in) throw scenario::InputError(path + ": cannot open the evaluation log to resume from");
  std::string line;
  std::getline(in, line);
  if (line != csv_header(spec))
    throw scenario::InputError(path + ":1: not the evaluation log of this calibration (header '" +
                               line + "', expected '" + csv_header(spec) + "')");
  const size_t nf = spec.free.size(), nt = spec.targets.size();
  std::vector<Evaluation> out;
  for (int ln = 2; std::getline(in, line); ++ln) {
    const std::vector<std::string> cells = split(line);
    if (cells.size() != 3 + nf + nt)
      throw scenario::InputError(path + ":" + std::to_string(ln) + ": expected " +
                                 std::to_string(3 + nf + nt) + " fields");
    Evaluation e;
    try {
      e.index = std::stoi(cells[0]);
      e.phase = cells[1];
      for (size_t k = 0; k < nf; ++k) e.params.push_back(std::stod(cells[2 + k]));
      for (size_t k = 0; k < nt; ++k)
        e.figures[spec.targets[k].quantity] = std::stod(cells[2 + nf + k]);
    } catch (const std::exception&) {
      throw scenario::InputError(path + ":" + std::to_string(ln) +
                                 ": not a row of numbers: " + line);
    }
    out.push_back(e);
  }
  return out;
}

// evaluations_seeds.csv beside it (when there): every seed's figures, by evaluation index.
std::map<int, std::vector<SeedRun>> read_seed_log(const fs::path& path,
                                                  const scenario::CalibrationSpec& spec) {
  std::map<int, std::vector<SeedRun>> out;
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line) || line != seeds_header(spec)) return out;
  const size_t nf = spec.free.size(), nt = spec.targets.size();
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    if (cells.size() < 2 + nf + nt) continue;
    try {
      SeedRun r;
      r.seed = std::stoull(cells[1]);
      for (size_t k = 0; k < nt; ++k) r.figures.push_back(std::stod(cells[2 + nf + k]));
      for (size_t k = 2 + nf + nt; k < cells.size(); ++k)
        r.error += (k > 2 + nf + nt ? "," : "") + cells[k];
      out[std::stoi(cells[0])].push_back(r);
    } catch (const std::exception&) {
    }
  }
  return out;
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

double mean_of(const std::vector<double>& v) {
  double sum = 0.0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      sum += x;
      ++n;
    }
  return n ? sum / n : NAN;
}
double sd_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double ss = 0.0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      ss += (x - m) * (x - m);
      ++n;
    }
  return n > 1 ? std::sqrt(ss / (n - 1)) : (n == 1 ? 0.0 : NAN);
}

std::string file_part(const std::string& s) {
  std::string o;
  for (char c : s)
    o += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' ? c : '_';
  return o;
}

// Ranks > 0: run their share of each evaluation rank 0 sends until it says "done".
run::RunReport worker(const scenario::CalibrationSpec& spec, const CalibrationOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  for (;;) {
    const json cmd = json::parse(share(""));
    if (cmd["cmd"] == "done") break;
    json reply = {{"results", json::array()}, {"error", ""}};
    try {
      const auto out = run_seeds(spec, cmd["x"].get<std::vector<double>>(),
                                 cmd["dir"].get<std::string>(), ranks().rank, ranks().size);
      for (size_t k = 0; k < out.size(); ++k)
        if (static_cast<int>(k % ranks().size) == ranks().rank)
          reply["results"].push_back({k, seed_to_json(out[k])});
    } catch (const std::exception& e) {
      reply["error"] = e.what();
    }
    collect(reply.dump());
  }
  return {};
}

// Rank 0 tells the other ranks to stop when it leaves, however it leaves.
struct ReleaseWorkers {
  ~ReleaseWorkers() {
    if (ranks().size > 1) share(json{{"cmd", "done"}}.dump());
  }
};

// The targets of a back-analysis: the summary keys with their values, weights, tolerances
// and scales (no proportionality is known).
std::vector<Target> stage_targets(const scenario::CalibrationSpec& spec) {
  std::vector<Target> targets;
  for (const auto& t : spec.targets) {
    Target x;
    x.name = t.quantity;
    x.value = t.value;
    x.weight = t.weight;
    x.tolerance = t.tolerance;
    x.scale = t.scale;
    targets.push_back(x);
  }
  return targets;
}

// The run resumed from: its folder ("" when none) and its seeds' runs by evaluation index.
struct Resumed {
  fs::path dir;
  std::map<int, std::vector<SeedRun>> seeds;
};

// What the phases of a back-analysis on rank 0 share.
struct BackAnalysis {
  const scenario::CalibrationSpec& spec;
  const CalibrationOptions& opt;
  const std::vector<FreeParameter>& free;
  const std::vector<Target>& targets;
  const std::vector<Evaluation>& cache;  // the evaluations of the run resumed from
  const Resumed& resumed;
  io::OutputDir& dir;
  std::chrono::steady_clock::time_point t0;  // when the back-analysis began
};

// The index of the evaluation at x in the run resumed from (-1: none).
int old_index(const BackAnalysis& b, const std::vector<double>& x) {
  for (const auto& c : b.cache)
    if (c.params == x) return c.index;
  return -1;
}

// The evaluations' bookkeeping: the logs, every seed's runs by evaluation index, and the
// counts the model and the calibrator's callback share.
struct EvaluationBook {
  std::ofstream log, slog;                       // evaluations.csv, evaluations_seeds.csv
  std::map<int, std::vector<SeedRun>> seeds_of;  // by evaluation index
  int next = 0, reused = 0;
  bool ran = false;  // the model ran for the evaluation being made
};

// The logs opened with their headers, and the back-analysis' first line.
void open_logs(const BackAnalysis& b, EvaluationBook& book) {
  const scenario::CalibrationSpec& spec = b.spec;
  const size_t ns = spec.seeds.size();
  book.log.open(b.dir.path("evaluations.csv"));
  book.slog.open(b.dir.path("evaluations_seeds.csv"));
  book.log << csv_header(spec) << "\n" << std::setprecision(17);
  book.slog << seeds_header(spec) << "\n" << std::setprecision(17);
  if (!b.opt.quiet)
    std::fprintf(
        stderr, "claydem calibrate: back-analysis of %s, %zu seed%s an evaluation%s\n",
        spec.scenario.file.c_str(), ns, ns == 1 ? "" : "s",
        ranks().size > 1 ? (", " + std::to_string(ranks().size) + " MPI ranks").c_str() : "");
}

// The figures of the point x: each target's mean over the seeds, run side by side (and
// over the MPI ranks). A point whose run fails, or where no seed gives a target, is
// Infeasible.
Figures evaluate_point(const BackAnalysis& b, EvaluationBook& book, const std::vector<double>& x) {
  const std::vector<Target>& targets = b.targets;
  const size_t nt = targets.size();
  book.ran = true;
  const std::string edir = b.dir.path(eval_folder(book.next));
  if (ranks().size > 1) share(json{{"cmd", "eval"}, {"x", x}, {"dir", edir}}.dump());
  std::vector<SeedRun> runs;
  std::exception_ptr own;
  try {
    runs = run_seeds(b.spec, x, edir, 0, ranks().size);
  } catch (...) {
    own = std::current_exception();
  }
  if (ranks().size > 1) {  // (collected even after an error here: the ranks wait for it)
    const auto msgs = collect("");
    for (size_t r = 1; r < msgs.size() && !own; ++r) {
      const json m = json::parse(msgs[r]);
      if (!m["error"].get<std::string>().empty())
        throw run::RunError("MPI rank " + std::to_string(r) + ": " + m["error"].get<std::string>());
      for (const auto& item : m["results"]) runs[item[0].get<size_t>()] = seed_from_json(item[1]);
    }
  }
  if (own) std::rethrow_exception(own);
  book.seeds_of[book.next] = runs;
  for (const auto& r : runs)
    if (!r.error.empty())
      throw Infeasible("seed " + std::to_string(r.seed) + ": " + one_line(r.error));
  Figures f;
  for (size_t t = 0; t < nt; ++t) {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(r.figures[t]);
    f[targets[t].name] = mean_of(v);
    if (!std::isfinite(f[targets[t].name]))
      throw Infeasible("no seed's summary.json has a number at '" + targets[t].name + "'");
  }
  return f;
}

// The progress line of one evaluation: its misfit, parameters and figures, whether it was
// reused from the run resumed from, and why it failed, if it did.
void print_evaluation(const BackAnalysis& b, const Evaluation& e, bool was_reused) {
  const std::vector<FreeParameter>& free = b.free;
  std::fprintf(stderr, "[calibrate] evaluation %d (%s): J = %.4g |", e.index, e.phase.c_str(),
               e.objective);
  for (size_t k = 0; k < free.size(); ++k)
    std::fprintf(stderr, " %s %.6g", free[k].name.c_str(), e.params[k]);
  std::fprintf(stderr, " |");
  for (const auto& t : b.targets)
    std::fprintf(stderr, " %s %.4g (target %.4g)", t.name.c_str(), e.figures.at(t.name), t.value);
  std::fprintf(stderr, "%s\n", was_reused ? " (reused)" : "");
  if (!e.failure.empty())
    std::fprintf(stderr,
                 "[calibrate] evaluation %d FAILED, counted as infeasible and searched away "
                 "from: %s\n",
                 e.index, e.failure.c_str());
}

// One evaluation made: its seeds' runs taken from the run resumed from when the model did
// not run, its rows in the logs, and its progress line unless quiet.
void record_evaluation(const BackAnalysis& b, EvaluationBook& book, const Evaluation& e) {
  std::ofstream &log = book.log, &slog = book.slog;
  const bool was_reused = !book.ran;  // from the log resumed from: the model did not run
  if (was_reused) {
    ++book.reused;
    const int oi = old_index(b, e.params);
    if (auto it = b.resumed.seeds.find(oi); oi >= 0 && it != b.resumed.seeds.end())
      book.seeds_of[e.index] = it->second;
  }
  book.ran = false;
  book.next = e.index + 1;
  log << e.index << "," << e.phase;
  for (double v : e.params) log << "," << v;
  for (const auto& t : b.targets) log << "," << e.figures.at(t.name);
  log << "," << e.objective << "\n";
  log.flush();
  if (auto it = book.seeds_of.find(e.index); it != book.seeds_of.end())
    for (const auto& r : it->second) {
      slog << e.index << "," << r.seed;
      for (double v : e.params) slog << "," << v;
      for (double v : r.figures) slog << "," << v;
      std::string err = one_line(r.error);
      std::replace(err.begin(), err.end(), ',', ';');
      slog << "," << err << "\n";
    }
  slog.flush();
  if (!b.opt.quiet) print_evaluation(b, e, was_reused);
}

// The calibrator's search with the model, the logs closed after it; a search that cannot
// go on ends in a RunError saying where the evaluations are.
Result run_search(const BackAnalysis& b, const Model& model, const Options& copt,
                  EvaluationBook& book) {
  Result res;
  try {
    res = calibrate(b.free, b.targets, model, copt);
  } catch (const Infeasible& e) {
    book.log.close();
    throw run::RunError(b.spec.file + ": " + e.what() +
                        " Narrow the bounds of the free parameters. The evaluations are in " +
                        b.dir.path("evaluations.csv") + ".");
  } catch (const run::RunError& e) {
    book.log.close();
    throw run::RunError(std::string(e.what()) + " The evaluations so far are in " +
                        b.dir.path("evaluations.csv") + " (resume with --resume).");
  }
  book.log.close();
  book.slog.close();
  if (!book.log || !book.slog)
    throw std::runtime_error("cannot write " + b.dir.path("evaluations.csv"));
  return res;
}

// The best point kept: its overrides, and the folders of its runs copied into best/.
struct BestPoint {
  std::vector<std::string> overrides;
  json folders = json::array();
};

// best_overrides.txt, and best/seed_S/: the best evaluation's run folders (from the run
// resumed from when it was made there).
BestPoint keep_best(const BackAnalysis& b, const Evaluation& best) {
  const scenario::CalibrationSpec& spec = b.spec;
  BestPoint bp;
  bp.overrides = io::calibration_overrides(spec, best.params);
  {
    std::string t;
    for (const auto& o : bp.overrides) t += o + "\n";
    io::write_file_atomic(b.dir.path("best_overrides.txt"), t);
  }
  const int oi = old_index(b, best.params);
  const fs::path from = oi >= 0 && !b.resumed.dir.empty()
                            ? b.resumed.dir / eval_folder(oi)
                            : fs::path(b.dir.path(eval_folder(best.index)));
  for (uint64_t seed : spec.seeds) {
    const fs::path src = from / seed_folder(seed);
    const fs::path dst = fs::path(b.dir.path("best")) / seed_folder(seed);
    std::error_code ec;
    if (fs::is_directory(src)) {
      fs::create_directories(dst.parent_path(), ec);
      fs::copy(src, dst, fs::copy_options::recursive, ec);
    }
    if (!fs::is_directory(src) || ec) {
      if (!b.opt.quiet)
        std::fprintf(stderr, "[calibrate] best/%s not copied: %s %s\n", seed_folder(seed).c_str(),
                     src.string().c_str(), ec ? ec.message().c_str() : "is not there");
      continue;
    }
    bp.folders.push_back("best/" + seed_folder(seed));
  }
  return bp;
}

// The free parameters' summary entries: each with its bounds and start, and the best point.
struct ParametersEntry {
  json parameters, point;
};

// The report's head and free parameters into rep; their summary entries.
ParametersEntry report_parameters(const BackAnalysis& b, const Result& res, int reused,
                                  std::ostringstream& rep) {
  const scenario::CalibrationSpec& spec = b.spec;
  const std::vector<FreeParameter>& free = b.free;
  const Evaluation& best = res.evaluations[res.best];
  json jp = json::object(), jpoint = json::object();
  rep << "claydem calibrate " << spec.file << " (back-analysis)\n  scenario " << spec.scenario.file
      << ", seeds";
  for (uint64_t s : spec.seeds) rep << " " << s;
  rep << (spec.own_seed ? " (the scenario's)" : "") << "\n  " << res.evaluations.size()
      << " evaluations (" << res.stop_reason << "), " << reused << " reused from "
      << (b.opt.resume.empty() ? "no earlier run" : b.opt.resume)
      << (res.failed > 0 ? ", " + std::to_string(res.failed) +
                               " failed (a run blew up or its generation was refused, or no "
                               "seed gave a target; evaluations.csv: nan)"
                         : "")
      << "\n\n  free parameters (best, evaluation " << best.index << "):\n";
  for (size_t k = 0; k < free.size(); ++k) {
    jp[free[k].name] = {{"value", best.params[k]},
                        {"lo", free[k].lo},
                        {"hi", free[k].hi},
                        {"start", free[k].start}};
    jpoint[free[k].name] = best.params[k];
    rep << "    " << free[k].name << " = " << io::override_number(best.params[k]) << "  (bounds "
        << free[k].lo << " - " << free[k].hi << ", start " << free[k].start << ")\n";
  }
  return {jp, jpoint};
}

// The targets' summary entries: each target's outcome, and the names of those fitted.
struct TargetsEntry {
  json targets, fitted;
};

// The report's targets into rep: each target, the mean over the seeds with their spread
// and each seed's figure (best_seeds: the best evaluation's runs, when known), and the
// error; their summary entries.
TargetsEntry report_targets(const BackAnalysis& b, const Result& res,
                            const std::vector<SeedRun>* best_seeds, std::ostringstream& rep) {
  const std::vector<Target>& targets = b.targets;
  rep << "\n  targets: target / mean over the seeds +- sd (per seed) / error\n";
  json jt = json::array(), fitted = json::array();
  for (size_t t = 0; t < targets.size(); ++t) {
    const TargetOutcome& o = res.targets[t];
    std::vector<double> v;
    json per_seed = json::array();
    if (best_seeds)
      for (const auto& r : *best_seeds) {
        v.push_back(r.figures[t]);
        per_seed.push_back(
            {{"seed", r.seed},
             {"value", std::isfinite(r.figures[t]) ? json(r.figures[t]) : json(nullptr)}});
      }
    const double sd = best_seeds ? sd_of(v) : NAN;
    const bool scaled = targets[t].scale > 0.0;
    fitted.push_back(o.name);
    jt.push_back({{"quantity", o.name},
                  {"target", o.target},
                  {"weight", targets[t].weight},
                  {"achieved_mean", o.achieved},
                  {"sd", std::isfinite(sd) ? json(sd) : json(nullptr)},
                  {"per_seed", per_seed},
                  {"error_kind", scaled ? "scaled" : "relative"},
                  {"scale", scaled ? json(targets[t].scale) : json(nullptr)},
                  {"error", o.relative_error},
                  {"tolerance", o.tolerance},
                  {"met", o.met},
                  {"why_not", o.why},
                  {"fitted", true}});
    rep << "    " << o.name << ": " << o.target << " / " << o.achieved;
    if (best_seeds) {
      rep << " +- " << sd << " (";
      for (size_t k = 0; k < v.size(); ++k) rep << (k ? ", " : "") << v[k];
      rep << ")";
    }
    rep << " / " << std::showpos << std::setprecision(3)
        << (scaled ? o.relative_error : 100 * o.relative_error) << std::noshowpos
        << std::setprecision(6)
        << (scaled ? " (of scale " + io::human(targets[t].scale) + ")" : " %")
        << (o.met ? "  met" : "  NOT MET: " + o.why) << "\n";
  }
  return {jt, fitted};
}

// The result files: report.txt, summary.json, the plots and report.html, committed; the
// report printed unless quiet.
run::RunReport write_results(const BackAnalysis& b, const EvaluationBook& book, const Result& res,
                             const BestPoint& bp) {
  const scenario::CalibrationSpec& spec = b.spec;
  const std::vector<Target>& targets = b.targets;
  io::OutputDir& dir = b.dir;
  const Evaluation& best = res.evaluations[res.best];
  const int reused = book.reused;
  const std::vector<SeedRun>* best_seeds =
      book.seeds_of.count(best.index) ? &book.seeds_of.at(best.index) : nullptr;
  std::ostringstream rep;
  const ParametersEntry jp = report_parameters(b, res, reused, rep);
  const TargetsEntry jt = report_targets(b, res, best_seeds, rep);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - b.t0).count();
  rep << "\n  best point: best_overrides.txt (claydem run " << spec.scenario.file
      << " $(sed 's/^/--set /' best_overrides.txt)), its runs: best/; every evaluation: "
         "evaluations.csv, every seed: evaluations_seeds.csv; "
      << wall << " s\n";
  json files = {"evaluations.csv",    "evaluations_seeds.csv", "summary.json", "report.txt",
                "best_overrides.txt", "convergence.png",       "report.html"};
  for (const auto& t : targets) files.push_back("sensitivity_" + file_part(t.name) + ".png");
  const json summary = {{"claydem_version", core::kVersion},
                        {"mode", "stage"},
                        {"calibration", spec.file},
                        {"scenario", spec.scenario.file},
                        {"seeds", spec.seeds},
                        {"seeds_from_scenario", spec.own_seed},
                        {"set", spec.sets},
                        {"evaluations", res.evaluations.size()},
                        {"evaluations_run", res.evaluations.size() - reused},
                        {"evaluations_reused", reused},
                        {"evaluations_failed", res.failed},
                        {"resumed_from", b.opt.resume},
                        {"stop_reason", res.stop_reason},
                        {"all_targets_met", res.all_met},
                        {"best_evaluation", best.index},
                        {"objective", best.objective},
                        {"best_point", jp.point},
                        {"parameters", jp.parameters},
                        {"best_overrides", bp.overrides},
                        {"best_folders", bp.folders},
                        {"targets", jt.targets},
                        {"fitted_targets", jt.fitted},
                        {"wall_time_s", wall},
                        {"threads", omp_get_max_threads()},
                        {"mpi_ranks", ranks().size},
                        {"files", files}};
  // plots
  draw_convergence(res, "Back-analysis: misfit against evaluation", dir.path("convergence.png"));
  for (const auto& t : targets)
    draw_sensitivity(
        res, b.free, t, best.params,
        "Sensitivity: " + t.name + " (mean over the seeds) against each free parameter",
        dir.path("sensitivity_" + file_part(t.name) + ".png"));
  io::write_file_atomic(dir.path("report.txt"), rep.str());
  io::write_file_atomic(dir.path("summary.json"), summary.dump(2) + "\n");
  report::write_report_html(dir.path(""), summary, "claydem back-analysis: " + spec.file, false);
  dir.commit();
  if (!b.opt.quiet) std::printf("%s", rep.str().c_str());
  run::RunReport r;
  r.wall_seconds = wall;
  r.steps = static_cast<int64_t>(res.evaluations.size());
  r.summary_path = (dir.target() / "summary.json").string();
  r.summary = summary;
  return r;
}

}  // namespace

run::RunReport run_scenario_calibration(const scenario::CalibrationSpec& spec,
                                        const CalibrationOptions& opt) {
  if (ranks().rank > 0) return worker(spec, opt);
  const ReleaseWorkers release;
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  std::vector<FreeParameter> free;
  for (const auto& f : spec.free) free.push_back({f.parameter, f.lo, f.hi, f.start});
  const std::vector<Target> targets = stage_targets(spec);
  Options copt;
  copt.max_evaluations = static_cast<int>(spec.max_evaluations);
  Resumed resumed;
  if (!opt.resume.empty()) {
    copt.cache = read_log(opt.resume, spec);
    resumed.dir = fs::path(opt.resume).parent_path();
    resumed.seeds = read_seed_log(resumed.dir / "evaluations_seeds.csv", spec);
  }
  io::OutputDir dir(opt.out_dir);
  const BackAnalysis b{spec, opt, free, targets, copt.cache, resumed, dir, t0};
  EvaluationBook book;
  open_logs(b, book);
  const Model model = [&](const std::vector<double>& x) { return evaluate_point(b, book, x); };
  copt.on_evaluation = [&](const Evaluation& e) { record_evaluation(b, book, e); };
  const Result res = run_search(b, model, copt, book);
  const Evaluation& best = res.evaluations[res.best];
  // best_overrides.txt and best/seed_S/
  const BestPoint bp = keep_best(b, best);
  // summary, report
  return write_results(b, book, res, bp);
}

}  // namespace claydem::calibrate
