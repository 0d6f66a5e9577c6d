#include "claydem/calibrate/run_calibration.h"
#include "claydem/core/version.h"
#include "claydem/io/number_text.h"
#include "claydem/report/report_html.h"

#include "claydem/calibrate/distributed.h"

#include <omp.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "claydem/calibrate/calibration_plots.h"
#include "claydem/calibrate/calibrator.h"
#include "claydem/calibrate/scenario_calibration.h"
#include "claydem/contact/term_params.h"
#include "claydem/io/law_toml.h"
#include "claydem/io/output_dir.h"
#include "claydem/io/scenario_reader.h"
#include "claydem/lab/laboratory.h"
#include "claydem/run/side_by_side.h"
#include "claydem/run/stage_progress.h"
#include "claydem/scenario/law_keys.h"

namespace claydem::calibrate {

namespace {

using nlohmann::json;

// The scenario with the candidate parameter values: each sets the declared key of that
// calibration name (scenario/law_keys.h: the material's, and the pair's where it has one;
// else a law term's). One rule across keys: with kn free and ks not, ks follows at the
// scenario's ks/kn.
scenario::Scenario apply(const scenario::CalibrationSpec& spec, const scenario::Scenario& base,
                         const std::vector<double>& x) {
  scenario::Scenario s = base;
  core::Material& m = s.materials[spec.material];
  const core::Material& m0 = spec.scenario.materials[spec.material];
  bool ks_free = false;
  for (const auto& f : spec.free) ks_free = ks_free || f.parameter == "ks";
  for (size_t k = 0; k < spec.free.size(); ++k) {
    const std::string& p = spec.free[k].parameter;
    const double v = x[k];
    bool found = false;
    for (const auto& key : scenario::material_keys()) {
      if (key.calibration_name() != p) continue;
      key.set(m, v);
      found = true;
    }
    for (const auto& key : scenario::pair_law_keys()) {
      if (spec.pair < 0 || key.calibration_name() != p) continue;
      key.set(s.pairs[spec.pair], v);
      found = true;
    }
    if (p == "kn" && !ks_free) m.ks = m0.kn > 0.0 ? v * m0.ks / m0.kn : v;
    // else a law term's key (the reader allows only declared ones)
    if (!found) contact::set_term_param(s.pairs[spec.pair].terms, p, v);
  }
  return s;
}

// The scenario's value of a calibration parameter: the pair's where it holds one, else
// the material's.
double start_value(const scenario::CalibrationSpec& spec, const std::string& p) {
  const core::Material& m = spec.scenario.materials[spec.material];
  const scenario::PairSpec* pr = spec.pair >= 0 ? &spec.scenario.pairs[spec.pair] : nullptr;
  if (pr)
    for (const auto& key : scenario::pair_law_keys())
      if (key.calibration_name() == p && key.held_by(*pr)) return key.get(*pr);
  for (const auto& key : scenario::material_keys())
    if (key.calibration_name() == p) return key.get(m);
  if (!pr)
    for (const auto& key : scenario::pair_law_keys())
      if (key.calibration_name() == p) return key.def;
  return pr ? contact::term_param(pr->terms, p).value_or(0.0) : 0.0;
}

Figures figures_of(const json& s, const std::vector<Target>& targets) {
  Figures f;
  for (const auto& t : targets)
    f[t.name] = s.contains(t.name) && s[t.name].is_number() ? s[t.name].get<double>() : NAN;
  return f;
}

std::string csv_header(const std::vector<FreeParameter>& free, const std::vector<Target>& t) {
  std::string h = "evaluation,phase";
  for (const auto& p : free) h += "," + p.name;
  for (const auto& x : t) h += "," + x.name;
  return h + ",objective";
}

std::vector<Evaluation> read_log(const std::string& path, const std::vector<FreeParameter>& free,
                                 const std::vector<Target>& targets) {
  std::ifstream in(path);
  if (!in) throw scenario::InputError(path + ": cannot open the evaluation log to resume from");
  std::string line;
  std::getline(in, line);
  if (line != csv_header(free, targets))
    throw scenario::InputError(path + ":1: not the evaluation log of this calibration (header '" +
                               line + "', expected '" + csv_header(free, targets) + "')");
  std::vector<Evaluation> out;
  int ln = 1;
  while (std::getline(in, line)) {
    ++ln;
    std::stringstream ss(line);
    std::vector<std::string> cells;
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (cells.size() != 3 + free.size() + targets.size())
      throw scenario::InputError(path + ":" + std::to_string(ln) + ": expected " +
                                 std::to_string(3 + free.size() + targets.size()) + " fields");
    Evaluation e;
    e.index = std::stoi(cells[0]);
    e.phase = cells[1];
    for (size_t k = 0; k < free.size(); ++k) e.params.push_back(std::stod(cells[2 + k]));
    for (size_t k = 0; k < targets.size(); ++k)
      e.figures[targets[k].name] = std::stod(cells[2 + free.size() + k]);
    out.push_back(e);
  }
  return out;
}

// The lab summaries of candidate x on the fresh samples of this rank's share (seed k to
// rank k mod size), in parallel on the rank's threads; the other entries stay null.
std::vector<json> check_share(const scenario::CalibrationSpec& spec, const std::vector<double>& x,
                              const std::string& tag, io::OutputDir& dir, const run::RunOptions& ro,
                              int rank, int size) {
  const size_t ns = spec.check_seeds.size();
  std::vector<size_t> mine;
  for (size_t k = 0; k < ns; ++k)
    if (static_cast<int>(k % size) == rank) mine.push_back(k);
  std::vector<json> out(ns);
  std::vector<std::exception_ptr> errors(mine.size());
  const int outer =
      std::max(1, std::min<int>(static_cast<int>(mine.size()), omp_get_max_threads()));
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);  // each check runs its engine on one thread
#pragma omp parallel for num_threads(outer) schedule(dynamic, 1)
  for (size_t m = 0; m < mine.size(); ++m) {
    const size_t k = mine[m];
    try {
      const scenario::Scenario sk = io::read_scenario_file(spec.scenario.file, spec.check_seeds[k]);
      const scenario::Scenario lawsk = apply(spec, sk, x);
      const lab::Laboratory lk(lawsk, ro);
      out[k] = lk.run_tests(lawsk, dir, tag + "_seed_" + std::to_string(spec.check_seeds[k]) + "/");
    } catch (...) {
      errors[m] = std::current_exception();
    }
  }
  omp_set_max_active_levels(levels);
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

// Ranks > 0: run the share of each check rank 0 sends until it says "done". Their lab
// folders go to a temporary folder that is removed (rank 0 keeps the summaries).
run::RunReport calibration_worker(const scenario::CalibrationSpec& spec,
                                  const CalibrationOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  run::RunOptions ro;
  ro.threads = opt.threads;
  ro.quiet = true;
  const auto tmp = std::filesystem::temp_directory_path() /
                   ("claydem_calibrate_rank" + std::to_string(ranks().rank));
  io::OutputDir dir(tmp.string());
  for (;;) {
    const json cmd = json::parse(share(""));
    if (cmd["cmd"] == "done") break;
    json reply = {{"results", json::array()}, {"error", ""}};
    try {
      const auto out = check_share(spec, cmd["x"].get<std::vector<double>>(), cmd["tag"], dir, ro,
                                   ranks().rank, ranks().size);
      for (size_t k = 0; k < out.size(); ++k)
        if (!out[k].is_null()) reply["results"].push_back({k, out[k]});
    } catch (const std::exception& e) {
      reply["error"] = e.what();
    }
    collect(reply.dump());
  }
  std::error_code ec;
  std::filesystem::remove_all(dir.path(""), ec);
  return {};
}

// Rank 0 tells the other ranks to stop when it leaves run_calibration, however it leaves.
struct ReleaseWorkers {
  ~ReleaseWorkers() {
    if (ranks().size > 1) share(json{{"cmd", "done"}}.dump());
  }
};

// calibrated.toml: the calibrated material and pair as ready [[material]] and [[pair]]
// blocks (io/law_toml.h).
std::string calibrated_toml(const scenario::CalibrationSpec& spec, const scenario::Scenario& cal,
                            int64_t evaluation, double misfit, bool refined) {
  const core::Material& m = cal.materials[spec.material];
  std::ostringstream t;
  t << "# Calibrated by claydem calibrate " << spec.file << " (evaluation " << evaluation
    << ", misfit " << misfit
    << (refined ? "; proportional parameters refined on the fresh samples' mean" : "") << ")\n"
    << io::material_toml(m);
  if (spec.pair >= 0) t << "\n" << io::pair_toml(cal, cal.pairs[spec.pair]);
  return t.str();
}

// What the phases of a [lab] calibration on rank 0 share.
struct LabCalibration {
  const scenario::CalibrationSpec& spec;
  const CalibrationOptions& opt;
  const std::vector<FreeParameter>& free;
  const std::vector<Target>& targets;
  const run::RunOptions& ro;
  io::OutputDir& dir;
  std::chrono::steady_clock::time_point t0;  // when the calibration began
};

// The lab's run options of the calibration's evaluations.
run::RunOptions lab_run_options(const CalibrationOptions& opt) {
  run::RunOptions ro;
  ro.out_dir = opt.out_dir;
  ro.threads = opt.threads;
  ro.quiet = true;  // one progress line per evaluation instead of per stage
  return ro;
}

// The calibration samples: the scenario's own (one), or one per [calibration] seed (the
// figures of an evaluation are then the means over them). Each is generated once, with
// the scenario's parameters, side by side on the threads.
std::vector<std::unique_ptr<lab::Laboratory>> prepare_samples(const scenario::CalibrationSpec& spec,
                                                              const run::RunOptions& ro,
                                                              bool quiet) {
  const std::vector<uint64_t>& cal_seeds = spec.seeds;
  const size_t nc = std::max<size_t>(1, cal_seeds.size());
  if (!quiet)
    std::fprintf(stderr, "claydem calibrate: preparing %s of %s\n",
                 cal_seeds.empty() ? "the sample" : (std::to_string(nc) + " samples").c_str(),
                 spec.scenario.file.c_str());
  std::vector<std::unique_ptr<lab::Laboratory>> labs(nc);
  if (cal_seeds.empty()) {
    labs[0] = std::make_unique<lab::Laboratory>(spec.scenario, ro);
  } else {
    std::vector<std::exception_ptr> errors(nc);
    run::side_by_side(nc, [&](size_t k) {
      try {
        labs[k] = std::make_unique<lab::Laboratory>(
            io::read_scenario_file(spec.scenario.file, cal_seeds[k]), ro);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    });
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
  }
  return labs;
}

// evaluations.csv, and every sample's figures by evaluation in evaluations_seeds.csv
// (several calibration samples only), written as the evaluations are made.
struct EvaluationLogs {
  std::ofstream log, slog;
  std::map<int, std::vector<Figures>> per_seed;  // evaluation index -> each sample's figures
  std::vector<Figures> last_seeds;               // those of the model's last run
};

// The logs opened with their headers; with several samples, a resumed calibration's rows
// of evaluations_seeds.csv copied and read back.
void open_logs(const LabCalibration& c, EvaluationLogs& logs) {
  const std::vector<uint64_t>& cal_seeds = c.spec.seeds;
  const std::vector<Target>& targets = c.targets;
  logs.log.open(c.dir.path("evaluations.csv"));
  logs.log << csv_header(c.free, targets) << "\n" << std::setprecision(17);
  std::ofstream& slog = logs.slog;
  if (!cal_seeds.empty()) {
    slog.open(c.dir.path("evaluations_seeds.csv"));
    slog << "evaluation,seed";
    for (const auto& t : targets) slog << "," << t.name;
    slog << "\n" << std::setprecision(17);
  }
  if (!cal_seeds.empty() && !c.opt.resume.empty()) {  // the resumed calibration's rows
    std::ifstream old(std::filesystem::path(c.opt.resume).parent_path() / "evaluations_seeds.csv");
    std::string line;
    if (std::getline(old, line))
      while (std::getline(old, line)) {
        slog << line << "\n";
        std::stringstream ss(line);
        std::vector<std::string> cells;
        std::string cell;
        while (std::getline(ss, cell, ',')) cells.push_back(cell);
        if (cells.size() != 2 + targets.size()) continue;
        Figures f;
        for (size_t k = 0; k < targets.size(); ++k) f[targets[k].name] = std::stod(cells[2 + k]);
        logs.per_seed[std::stoi(cells[0])].push_back(f);
      }
  }
}

// One evaluation's row of evaluations.csv, and its samples' rows of evaluations_seeds.csv
// when the model ran it now (not taken from the resumed log).
void log_evaluation(const LabCalibration& c, EvaluationLogs& logs, const Evaluation& e) {
  std::ofstream &log = logs.log, &slog = logs.slog;
  std::vector<Figures>& last_seeds = logs.last_seeds;
  log << e.index << "," << e.phase;
  for (double v : e.params) log << "," << v;
  for (const auto& t : c.targets) log << "," << e.figures.at(t.name);
  log << "," << e.objective << "\n";
  log.flush();
  if (!last_seeds.empty()) {  // run now (not taken from the resumed log)
    for (size_t k = 0; k < last_seeds.size(); ++k) {
      slog << e.index << "," << c.spec.seeds[k];
      for (const auto& t : c.targets) slog << "," << last_seeds[k].at(t.name);
      slog << "\n";
    }
    slog.flush();
    logs.per_seed[e.index] = std::move(last_seeds);
    last_seeds.clear();
  }
}

// The progress line of one evaluation: its misfit, parameters and figures, and of how
// many at most, with the time left at most at the pace of the `count` evaluations run in
// this part; and why it failed, if it did.
void print_evaluation(const LabCalibration& c, const Evaluation& e, int count,
                      int max_evaluations) {
  const std::vector<FreeParameter>& free = c.free;
  std::fprintf(stderr, "[calibrate] evaluation %d (%s): J = %.4g |", e.index, e.phase.c_str(),
               e.objective);
  for (size_t k = 0; k < free.size(); ++k)
    std::fprintf(stderr, " %s %.4g", free[k].name.c_str(), e.params[k]);
  std::fprintf(stderr, " |");
  for (const auto& t : c.targets)
    std::fprintf(stderr, " %s %.4g (target %.4g)", t.name.c_str(), e.figures.at(t.name), t.value);
  // of how many at most, and the time left at most at the pace of this part's evaluations
  if (count > 0 && max_evaluations > e.index + 1) {
    const double spent =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - c.t0).count();
    std::fprintf(stderr, " | %d of at most %d, at most %s left", e.index + 1, max_evaluations,
                 run::duration_text(spent / count * (max_evaluations - e.index - 1)).c_str());
  }
  std::fprintf(stderr, "\n");
  if (!e.failure.empty())
    std::fprintf(stderr,
                 "[calibrate] evaluation %d FAILED, counted as infeasible and "
                 "searched away from: %s\n",
                 e.index, e.failure.c_str());
}

// The figures of candidate x (evaluation `index`) on the calibration samples: the sample's
// own, or the means over the samples (each sample's figures into last_seeds). A candidate
// a sample cannot be tested with (it blew up) is Infeasible.
Figures evaluate_candidate(const LabCalibration& c,
                           const std::vector<std::unique_ptr<lab::Laboratory>>& labs,
                           const std::vector<double>& x, int index,
                           std::vector<Figures>& last_seeds) {
  const std::vector<uint64_t>& cal_seeds = c.spec.seeds;
  const std::vector<Target>& targets = c.targets;
  const size_t nc = labs.size();
  char name[32];
  std::snprintf(name, sizeof name, "evaluations/eval_%03d/", index);
  const scenario::Scenario laws = apply(c.spec, c.spec.scenario, x);
  if (cal_seeds.empty()) {
    try {
      return figures_of(labs[0]->run_tests(laws, c.dir, name), targets);
    } catch (const run::RunError& e) {
      // a candidate this sample cannot be tested with (it blew up): not the end of the
      // calibration, a point to steer away from
      throw Infeasible(e.what());
    }
  }
  std::vector<Figures> f(nc);
  std::vector<std::string> failed(nc);
  std::vector<std::exception_ptr> errors(nc);
  run::side_by_side(nc, [&](size_t k) {
    try {
      f[k] = figures_of(
          labs[k]->run_tests(laws, c.dir, name + ("seed_" + std::to_string(cal_seeds[k]) + "/")),
          targets);
    } catch (const run::RunError& e) {
      failed[k] = "seed " + std::to_string(cal_seeds[k]) + ": " + e.what();
    } catch (...) {
      errors[k] = std::current_exception();
    }
  });
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  for (const auto& m : failed)
    if (!m.empty()) throw Infeasible(m);  // one sample blew up: the point is steered away from
  Figures mean;
  for (const auto& t : targets) {
    double sum = 0.0;
    for (const auto& fk : f) sum += fk.at(t.name);
    mean[t.name] = sum / static_cast<double>(nc);  // NaN where a sample lacks it
  }
  last_seeds = std::move(f);
  return mean;
}

// The calibrator's search with the model, evaluations.csv closed after it; a search that
// cannot go on ends in a RunError saying where the evaluations are.
Result run_search(const LabCalibration& c, const Model& model, const Options& copt,
                  std::ofstream& log) {
  Result res;
  try {
    res = calibrate(c.free, c.targets, model, copt);
  } catch (const Infeasible& e) {
    log.close();
    throw run::RunError(c.spec.file + ": " + e.what() +
                        " Narrow the bounds of the free parameters (e.g. raise kn's lower "
                        "bound) or lower the tests' loads. The evaluations are in " +
                        c.dir.path("evaluations.csv") + ".");
  } catch (const run::RunError& e) {
    log.close();
    throw run::RunError(std::string(e.what()) + " The evaluations so far are in " +
                        c.dir.path("evaluations.csv") + " (resume with --resume).");
  }
  log.close();
  if (!log) throw std::runtime_error("cannot write " + c.dir.path("evaluations.csv"));
  return res;
}

// The lab summaries of candidate x on every fresh sample, in parallel (threads, and MPI
// ranks under mpirun), their folders tagged `tag`.
std::vector<json> check_on_fresh(const LabCalibration& c, const std::vector<double>& x,
                                 const std::string& tag) {
  const scenario::CalibrationSpec& spec = c.spec;
  const size_t ns = spec.check_seeds.size();
  if (!c.opt.quiet) {
    std::fprintf(stderr, "[calibrate] checking on %zu fresh samples (seeds", ns);
    for (uint64_t s : spec.check_seeds)
      std::fprintf(stderr, " %llu", static_cast<unsigned long long>(s));
    std::fprintf(
        stderr, ")%s\n",
        ranks().size > 1 ? (" on " + std::to_string(ranks().size) + " MPI ranks").c_str() : "");
  }
  if (ranks().size > 1) share(json{{"cmd", "check"}, {"x", x}, {"tag", tag}}.dump());
  std::vector<json> out = check_share(spec, x, tag, c.dir, c.ro, 0, ranks().size);
  if (ranks().size > 1) {
    const auto msgs = collect("");
    for (size_t r = 1; r < msgs.size(); ++r) {
      const json m = json::parse(msgs[r]);
      if (!m["error"].get<std::string>().empty())
        throw run::RunError("MPI rank " + std::to_string(r) + ": " + m["error"].get<std::string>());
      for (const auto& item : m["results"]) out[item[0].get<size_t>()] = item[1];
    }
  }
  return out;
}

// The mean of a figure over the fresh samples that give it (NaN when none does).
double fresh_mean(const std::vector<json>& cs, const std::string& name) {
  double sum = 0.0;
  int n = 0;
  for (const auto& c : cs)
    if (c.contains(name) && c[name].is_number()) {
      sum += c[name].get<double>();
      ++n;
    }
  return n ? sum / n : NAN;
}

// The misfit of the fresh samples' means.
double fresh_objective(const std::vector<Target>& targets, const std::vector<json>& cs) {
  Figures f;
  for (const auto& t : targets) f[t.name] = fresh_mean(cs, t.name);
  return objective(targets, f);
}

// The best point's check on the fresh samples, and its refinement: the final parameters,
// the checks' summaries at them, and the refinement's record (null when none was tried).
struct FreshCheck {
  std::vector<double> final_params;
  std::vector<json> checks;
  json refinement = nullptr;
};

// The best point checked on the fresh samples, then refined on their mean: one sample is
// not the material. A target that is proportional to a free parameter and misses its
// tolerance on the fresh mean gets that parameter scaled by target / fresh mean, checked
// again on the same seeds, and adopted if the misfit of the means falls. Not with several
// calibration samples: their mean is the material's estimate, and the fresh samples stay a
// check.
FreshCheck check_and_refine(const LabCalibration& c, const Evaluation& best) {
  const std::vector<FreeParameter>& free = c.free;
  const size_t ns = c.spec.check_seeds.size();
  FreshCheck fc;
  fc.final_params = best.params;
  fc.checks = ns ? check_on_fresh(c, best.params, "check") : std::vector<json>{};
  if (ns > 0 && c.spec.seeds.empty()) {
    std::vector<double> y = best.params;
    bool scaled = false;
    for (const auto& t : c.targets) {
      if (t.proportional_to.empty()) continue;
      const double m = fresh_mean(fc.checks, t.name);
      if (!(m > 0.0) || std::abs(m - t.value) <= t.tolerance * std::abs(t.value)) continue;
      const double factor = structure_factor(t, m);
      if (!(factor > 0.0)) continue;
      for (size_t k = 0; k < free.size(); ++k)
        if (free[k].name == t.proportional_to)
          y[k] = std::clamp(y[k] * factor, free[k].lo, free[k].hi);
      scaled = true;
    }
    if (scaled) {
      if (!c.opt.quiet)
        std::fprintf(stderr,
                     "[calibrate] refining the proportional parameters on the fresh "
                     "samples' mean\n");
      std::vector<json> again = check_on_fresh(c, y, "refined");
      const double j0 = fresh_objective(c.targets, fc.checks),
                   j1 = fresh_objective(c.targets, again);
      json py = json::object();
      for (size_t k = 0; k < free.size(); ++k) py[free[k].name] = y[k];
      fc.refinement = {{"parameters", py},
                       {"fresh_misfit_before", j0},
                       {"fresh_misfit_after", j1},
                       {"adopted", j1 < j0}};
      if (j1 < j0) {
        fc.final_params = y;
        fc.checks = again;
      }
    }
  }
  return fc;
}

// The calibration's outcome: the search's result, its best evaluation and the fresh check.
struct Outcome {
  const Result& res;
  const Evaluation& best;
  FreshCheck fresh;
};

// The report's head and free parameters into rep; the parameters' summary entry.
json report_parameters(const LabCalibration& c, const Outcome& o, bool refined,
                       std::ostringstream& rep) {
  const std::vector<FreeParameter>& free = c.free;
  const Result& res = o.res;
  const Evaluation& best = o.best;
  const std::vector<double>& final_params = o.fresh.final_params;
  rep << "claydem calibrate " << c.spec.file << "\n  scenario " << c.spec.scenario.file << ", "
      << res.evaluations.size() << " evaluations (" << res.stop_reason << ")"
      << (res.failed > 0 ? ", " + std::to_string(res.failed) +
                               " of them failed (the lab run blew up; evaluations.csv: nan)"
                         : "")
      << "\n\n"
      << "  free parameters (best, evaluation " << best.index
      << (refined ? "; refined on the fresh samples' mean" : "") << "):\n";
  json jp = json::object();
  for (size_t k = 0; k < free.size(); ++k) {
    jp[free[k].name] = {{"value", final_params[k]},
                        {"calibration_sample_best", best.params[k]},
                        {"lo", free[k].lo},
                        {"hi", free[k].hi},
                        {"start", free[k].start}};
    rep << "    " << std::setw(4) << free[k].name << " = " << final_params[k] << "  (bounds "
        << free[k].lo << " - " << free[k].hi << ", start " << free[k].start
        << (refined ? ", best on the calibration sample " + io::human(best.params[k]) : "")
        << ")\n";
  }
  return jp;
}

// The targets' summary entry, and whether every fresh mean is within its tolerance.
struct TargetsEntry {
  json targets;
  bool all_fresh;
};

// The report's targets into rep: each target, achieved on the calibration sample(s), and
// the fresh samples' mean and spread; the targets' summary entry.
TargetsEntry report_targets(const LabCalibration& c, const Outcome& o,
                            const std::map<int, std::vector<Figures>>& per_seed,
                            std::ostringstream& rep) {
  const std::vector<uint64_t>& cal_seeds = c.spec.seeds;
  const std::vector<json>& checks = o.fresh.checks;
  json jt = json::array();
  const std::string on_cal =
      cal_seeds.empty() ? "the calibration sample" : "the calibration samples' mean (seeds" + [&] {
        std::string t;
        for (uint64_t sd : cal_seeds) t += " " + std::to_string(sd);
        return t;
      }() + ")";
  rep << "\n  targets: target / achieved on " << on_cal << " / fresh samples mean +- sd\n";
  const auto best_seeds = per_seed.find(o.best.index);
  bool all_fresh = c.spec.check_seeds.size() > 0;
  for (size_t k = 0; k < c.targets.size(); ++k) {
    const TargetOutcome& t = o.res.targets[k];
    std::vector<double> v;
    for (const auto& ck : checks)
      if (ck.contains(t.name) && ck[t.name].is_number()) v.push_back(ck[t.name].get<double>());
    double mean = 0.0, sd = 0.0;
    for (double x : v) mean += x / v.size();
    for (double x : v) sd += (x - mean) * (x - mean) / std::max<size_t>(1, v.size() - 1);
    sd = std::sqrt(sd);
    const bool fresh_met =
        !v.empty() && std::abs(mean - t.target) <= t.tolerance * std::abs(t.target);
    jt.push_back({{"quantity", t.name},
                  {"target", t.target},
                  {"achieved", t.achieved},
                  {"relative_error", t.relative_error},
                  {"tolerance", t.tolerance},
                  {"met", t.met},
                  {"why_not", t.why},
                  {"fresh_samples", v},
                  {"fresh_mean", mean},
                  {"fresh_sd", sd},
                  {"fresh_mean_met", fresh_met}});
    if (best_seeds != per_seed.end()) {
      std::vector<double> cs;
      for (const auto& f : best_seeds->second) cs.push_back(f.at(t.name));
      jt.back()["calibration_samples"] = cs;
    }
    rep << "    " << std::left << std::setw(32) << t.name << std::right << t.target << " / "
        << t.achieved << " (" << std::showpos << std::setprecision(3) << 100 * t.relative_error
        << std::noshowpos << " %) / " << mean << " +- " << sd << std::setprecision(6)
        << (t.met ? "  met" : "  NOT MET: " + t.why)
        << (v.empty()   ? ""
            : fresh_met ? "; fresh mean within tolerance"
                        : "; fresh mean OUTSIDE tolerance")
        << "\n";
    all_fresh = all_fresh && fresh_met;
  }
  return {jt, all_fresh};
}

// The result files: calibrated.toml, summary.json, report.txt, the plots and report.html,
// committed; the report printed unless quiet.
run::RunReport write_results(const LabCalibration& c, const Outcome& o,
                             const std::map<int, std::vector<Figures>>& per_seed) {
  const scenario::CalibrationSpec& spec = c.spec;
  const std::vector<uint64_t>& cal_seeds = spec.seeds;
  const Result& res = o.res;
  const Evaluation& best = o.best;
  const json& refinement = o.fresh.refinement;
  io::OutputDir& dir = c.dir;
  // calibrated.toml
  const bool refined = refinement.is_object() && refinement["adopted"].get<bool>();
  const scenario::Scenario cal = apply(spec, spec.scenario, o.fresh.final_params);
  io::write_file_atomic(dir.path("calibrated.toml"),
                        calibrated_toml(spec, cal, best.index, best.objective, refined));
  // summary, report
  std::ostringstream rep;
  const json jp = report_parameters(c, o, refined, rep);
  const TargetsEntry jt = report_targets(c, o, per_seed, rep);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - c.t0).count();
  rep << "\n  calibrated blocks: calibrated.toml; every evaluation: evaluations.csv; " << wall
      << " s\n";
  json summary = {
      {"claydem_version", core::kVersion},
      {"calibration", spec.file},
      {"scenario", spec.scenario.file},
      {"evaluations", res.evaluations.size()},
      {"evaluations_failed", res.failed},
      {"resumed_from", c.opt.resume},
      {"stop_reason", res.stop_reason},
      {"all_targets_met", res.all_met},
      {"all_targets_met_on_fresh_mean", jt.all_fresh},
      {"best_evaluation", best.index},
      {"objective", best.objective},
      {"parameters", jp},
      {"targets", jt.targets},
      {"seeds", cal_seeds.empty() ? std::vector<uint64_t>{spec.scenario.seed} : cal_seeds},
      {"check_seeds", spec.check_seeds},
      {"refinement", refinement},
      {"wall_time_s", wall},
      {"threads", omp_get_max_threads()},
      {"mpi_ranks", ranks().size}};
  io::write_file_atomic(dir.path("summary.json"), summary.dump(2) + "\n");
  io::write_file_atomic(dir.path("report.txt"), rep.str());
  // plots
  draw_convergence(res, "Calibration: misfit against evaluation", dir.path("convergence.png"));
  for (const auto& t : c.targets)
    draw_sensitivity(res, c.free, t, best.params,
                     "Sensitivity: " + t.name + " against each free parameter",
                     dir.path("sensitivity_" + t.name + ".png"));
  report::write_report_html(dir.path(""), summary, "claydem calibration: " + spec.file, false);
  dir.commit();
  if (!c.opt.quiet) std::printf("%s", rep.str().c_str());
  run::RunReport r;
  r.wall_seconds = wall;
  r.steps = static_cast<int64_t>(res.evaluations.size());
  r.summary_path = (dir.target() / "summary.json").string();
  r.summary = summary;
  return r;
}

}  // namespace

std::vector<Target> lab_targets(const scenario::CalibrationSpec& spec) {
  bool ks_free = false;
  for (const auto& f : spec.free) ks_free = ks_free || f.parameter == "ks";
  auto is_free = [&](const std::string& n) {
    for (const auto& f : spec.free)
      if (f.parameter == n) return true;
    return false;
  };
  std::vector<Target> targets;
  for (const auto& t : spec.targets) {
    Target x{t.quantity, t.value, t.weight, t.tolerance, ""};
    if (t.quantity == "young_modulus_MPa" && is_free("kn") && !ks_free) x.proportional_to = "kn";
    if ((t.quantity == "tensile_strength_kPa" || t.quantity == "brazilian_tensile_strength_kPa") &&
        is_free("an"))
      x.proportional_to = "an";
    if (t.quantity == "friction_angle_deg" && is_free("mu")) {
      x.proportional_to = "mu";  // tan(phi) taken as proportional to mu, to first order
      x.tangent = true;
    }
    targets.push_back(x);
  }
  // An active term of the calibrated pair may steer a target by a parameter (law_term.h's
  // SteeredTarget: the secant of the structure rounds corrects the first-order proportion),
  // unless that parameter steers a target already.
  if (spec.pair >= 0)
    for (const contact::SteeredTarget& st :
         contact::steered_targets(spec.scenario.pairs[spec.pair].terms)) {
      const std::string par(st.parameter);
      bool taken = false;
      for (const auto& t : targets) taken = taken || t.proportional_to == par;
      if (is_free(par) && !taken)
        for (auto& t : targets)
          if (t.name == st.target) t.proportional_to = par;
    }
  return targets;
}

run::RunReport run_calibration(const scenario::CalibrationSpec& spec,
                               const CalibrationOptions& opt) {
  if (spec.stage) return run_scenario_calibration(spec, opt);  // a back-analysis
  if (ranks().rank > 0) return calibration_worker(spec, opt);
  const ReleaseWorkers release;
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  std::vector<FreeParameter> free;
  for (const auto& f : spec.free)
    free.push_back({f.parameter, f.lo, f.hi, start_value(spec, f.parameter)});
  const std::vector<Target> targets = lab_targets(spec);
  Options copt;
  copt.max_evaluations = static_cast<int>(spec.max_evaluations);
  if (!opt.resume.empty()) copt.cache = read_log(opt.resume, free, targets);
  const run::RunOptions ro = lab_run_options(opt);
  const std::vector<std::unique_ptr<lab::Laboratory>> labs = prepare_samples(spec, ro, opt.quiet);
  io::OutputDir dir(opt.out_dir);
  const LabCalibration c{spec, opt, free, targets, ro, dir, t0};
  EvaluationLogs logs;
  open_logs(c, logs);
  int count = 0;  // the evaluations run in this part (not taken from a resumed log)
  copt.on_evaluation = [&](const Evaluation& e) {
    log_evaluation(c, logs, e);
    if (!opt.quiet) print_evaluation(c, e, count, copt.max_evaluations);
  };
  const Model model = [&](const std::vector<double>& x) {
    const int index = count++;
    return evaluate_candidate(c, labs, x, index, logs.last_seeds);
  };
  const Result res = run_search(c, model, copt, logs.log);
  const Evaluation& best = res.evaluations[res.best];
  // check on fresh samples, in parallel (threads, and MPI ranks under mpirun)
  const Outcome o{res, best, check_and_refine(c, best)};
  return write_results(c, o, logs.per_seed);
}

}  // namespace claydem::calibrate
