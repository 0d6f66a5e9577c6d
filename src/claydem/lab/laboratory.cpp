#include "claydem/lab/laboratory.h"
#include "claydem/core/version.h"
#include "claydem/scenario/lab_test_kinds.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "claydem/analysis/average_stress.h"
#include "claydem/analysis/curves.h"
#include "claydem/analysis/mohr_coulomb.h"
#include "claydem/io/number_text.h"
#include "claydem/io/output_dir.h"
#include "claydem/io/render_png.h"
#include "claydem/lab/lab_test.h"
#include "claydem/report/figures.h"
#include "claydem/report/report_html.h"
#include "claydem/run/build.h"
#include "claydem/scenario/scenario.h"

namespace claydem::lab {

namespace {
using namespace lab_test;
}  // namespace

struct Laboratory::Impl {
  scenario::Scenario sc;
  run::RunOptions opt;
  Lab ctx;
  step::Simulation base;
  int64_t bonds = 0;
  double coordination = 0.0;
  double sigma_ref = 0.0, i_est = 0.0;
  std::string sigma_ref_is;
  Impl(const scenario::Scenario& s, const run::RunOptions& o) : sc(s), opt(o), ctx(sc, opt) {}
};

Laboratory::Laboratory(const scenario::Scenario& scenario, const run::RunOptions& options)
    : impl_(std::make_unique<Impl>(scenario, options)) {
  const scenario::Scenario& sc = impl_->sc;
  const run::RunOptions& opt = impl_->opt;
  const scenario::LabSpec& L = sc.lab;
  Lab& lab = impl_->ctx;
  step::Simulation& base = impl_->base;
  base = run::build_simulation(sc, opt.quiet);
  const auto& g = sc.erdf[0].spec;
  lab.mat = sc.erdf[0].material;
  lab.rho = sc.materials[lab.mat].density;
  lab.lo = g.lo;
  lab.hi = g.hi;
  {
    const auto& p = base.particles;
    const auto& cl = base.clusters;
    double sum = 0.0;
    int64_t n = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.body[i] < 0) {
        sum += 2.0 * p.r[i];
        lab.d_max = std::max(lab.d_max, 2.0 * p.r[i]);
        ++n;
      }
    for (size_t b = 0; b < cl.size(); ++b) {
      const double d = 2.0 * std::sqrt(cl.mass[b] / (lab.rho * std::numbers::pi));
      sum += d;
      ++n;
    }
    for (size_t i = 0; i < p.size(); ++i)
      if (p.body[i] >= 0) lab.d_max = std::max(lab.d_max, 2.0 * p.r[i]);
    lab.d_mean = sum / static_cast<double>(n);
  }
  lab.region = run::model_region(base);
  lab.wave_speed = std::sqrt(base.law(lab.mat, lab.mat).kn / lab.rho);
  // loading rate
  const contact::PairLaw& law = base.law(lab.mat, lab.mat);
  double& sigma_ref = impl_->sigma_ref;
  std::string& sigma_ref_is = impl_->sigma_ref_is;
  for (double P : L.pressures_Pa)
    if (P > 0.0 && (sigma_ref == 0.0 || P < sigma_ref)) {
      sigma_ref = P;
      sigma_ref_is = "smallest confining pressure";
    }
  if (law.bondable() && law.an > 0.0 && (sigma_ref == 0.0 || law.an / 4.0 < sigma_ref)) {
    sigma_ref = law.an / 4.0;
    sigma_ref_is = "bond strength scale a_n/4";
  }
  if (sigma_ref == 0.0) {
    sigma_ref = g.stress_Pa;
    sigma_ref_is = "ERDF stress";
  }
  lab.rate = L.strain_rate > 0.0
                 ? L.strain_rate
                 : L.inertial_number / (lab.d_mean * std::sqrt(lab.rho / sigma_ref));
  impl_->i_est = lab.inertial(sigma_ref);
  if (impl_->i_est > kQuasiStaticInertialNumber) {
    std::ostringstream m;
    m << sc.file << ": [lab] strain rate " << lab.rate
      << " /s gives the inertial number I = " << impl_->i_est
      << " at sigma_ref = " << sigma_ref / 1e3 << " kPa (" << sigma_ref_is
      << "), above the quasi-static bound " << kQuasiStaticInertialNumber
      << ": the results depend on the loading rate (lower strain_rate_per_s)";
    lab.warn(m.str());
  }
  // preparation: platens on the box, servo to the ERDF stress, bonds
  base.walls = {core::line_wall("bottom", {g.lo.x, g.lo.y}, {0.0, 1.0}, L.platen),
                core::line_wall("top", {g.lo.x, g.hi.y}, {0.0, -1.0}, L.platen),
                core::line_wall("left", {g.lo.x, g.lo.y}, {1.0, 0.0}, L.platen),
                core::line_wall("right", {g.hi.x, g.lo.y}, {-1.0, 0.0}, L.platen)};
  base.rebuild();
  {
    auto& W = base.walls;
    const double vcap = lab.rate * std::max(g.hi.x - g.lo.x, g.hi.y - g.lo.y);
    for (int k = 0; k < 4; ++k) set_servo(W[k], 0.0, vcap);
    const double s = g.stress_Pa;
    auto servo = [&](step::Simulation&) {
      W[kBottom].servo_target_N = W[kTop].servo_target_N = s * (W[kRight].p0.x - W[kLeft].p0.x);
      W[kLeft].servo_target_N = W[kRight].servo_target_N = s * (W[kTop].p0.y - W[kBottom].p0.y);
    };
    const run::StopReason r =
        lab.run_stage(base, "stabilise", L.max_prepare_steps, servo,
                      lab.settled([](const step::Simulation&) { return true; }));
    if (r == run::StopKind::kMaxSteps)
      lab.warn("stabilise: the sample did not settle (max_prepare_steps)");
    for (int k = 0; k < 4; ++k) set_velocity(W[k], {0.0, 0.0});
  }
  impl_->bonds = lab.bonded(base) ? base.install_bonds(lab.mat, lab.mat, 0.0) : 0;
  size_t bodies = base.clusters.size();
  for (int32_t b : base.particles.body) bodies += b < 0;
  impl_->coordination =
      2.0 * static_cast<double>(base.contacts_touching()) / static_cast<double>(bodies);
}

Laboratory::~Laboratory() = default;

const step::Simulation& Laboratory::sample() const {
  return impl_->base;
}

namespace {

// The series' macro parameters from its tests: E, nu, the peak (the unconfined test's, else
// the first biaxial's), the tensile strengths, and the Mohr-Coulomb fit of the biaxial
// circles (with a warning when it rests on fewer than three).
json macro_parameters(const json& tests, const std::vector<BiaxialResult>& biax, Lab& lab) {
  json macro = json::object();
  const json* ucs = nullptr;
  const json* ten = nullptr;
  const json* bra = nullptr;
  for (const auto& t : tests) {
    if (t["test"] == "unconfined") ucs = &t;
    if (t["test"] == "tension") ten = &t;
    if (t["test"] == "brazilian") bra = &t;
  }
  const json* stiff =
      ucs ? ucs : (tests.empty() || tests[0]["test"] != "biaxial" ? nullptr : &tests[0]);
  if (stiff) {
    for (const char* k :
         {"young_modulus_MPa", "poisson_ratio", "peak_stress_kPa", "strain_at_peak"})
      macro[k] = (*stiff)[k];
    macro["stiffness_and_peak_from"] = (*stiff)["folder"];
  }
  if (ten) macro["tensile_strength_kPa"] = (*ten)["tensile_strength_kPa"];
  if (bra) {
    macro["brazilian_tensile_strength_kPa"] = (*bra)["tensile_strength_kPa"];
    if (!ten) macro["tensile_strength_kPa"] = (*bra)["tensile_strength_kPa"];
  }
  std::unique_ptr<analysis::MohrCoulombFit> fit;
  if (!biax.empty()) {
    std::vector<analysis::MohrCircle> circles;
    for (const auto& b : biax) circles.push_back({b.s3, b.s1});
    try {
      fit = std::make_unique<analysis::MohrCoulombFit>(analysis::fit_mohr_coulomb(circles));
      macro["friction_angle_deg"] = fit->friction_angle_deg;
      macro["cohesion_kPa"] = fit->cohesion_Pa / 1e3;
      macro["mohr_coulomb_rms_residual_kPa"] = fit->rms_residual_Pa / 1e3;
      macro["mohr_coulomb_circles"] = circles.size();
      if (circles.size() < 3)
        lab.warn("Mohr-Coulomb fit from " + std::to_string(circles.size()) +
                 " circles: give three or more confining pressures for a meaningful fit");
    } catch (const std::invalid_argument& e) {
      lab.warn(std::string("no Mohr-Coulomb fit: ") + e.what());
    }
  }
  return macro;
}

// A test of a series: its kind and, for a biaxial test, its confining pressure.
struct Job {
  scenario::LabTest kind;
  double pressure = 0.0;
};

// The series: one job per test (a biaxial test per confining pressure), in the order the
// scenario names them.
std::vector<Job> series_jobs(const scenario::LabSpec& L) {
  std::vector<Job> jobs;
  for (scenario::LabTest kind : L.tests) {
    if (scenario::lab_test_kind(kind).per_pressure)
      for (double P : L.pressures_Pa) jobs.push_back({kind, P});
    else
      jobs.push_back({kind, 0.0});
  }
  return jobs;
}

// One test on its copy of the sample.
json run_job(const Job& job, Lab& lk, const step::Simulation& base,
             std::vector<BiaxialResult>& biax) {
  return lab_test_run(job.kind)(lk, base, job.pressure, biax);
}

// The jobs' outcomes: each one's result, Lab record (stages, warnings, steps), biaxial
// circles and failure; and how many ran side by side.
struct SeriesRun {
  std::vector<json> results;
  std::vector<Lab> labs;
  std::vector<std::vector<BiaxialResult>> biax_of;
  std::vector<std::exception_ptr> errors;
  int outer = 1;
};

// Runs the jobs, each on its own copy of the sample with its own Lab record (`fresh`).
// The tests are independent: with several threads they run side by side, one thread each
// (the engine's results do not depend on its thread count, so neither do the tests').
// Inside an outer parallel region (the calibration's fresh-seed checks) and with one thread
// they run one after the other, each on all the threads there are.
SeriesRun run_series(const std::vector<Job>& jobs, const step::Simulation& base, const Lab& fresh) {
  const size_t nj = jobs.size();
  SeriesRun r;
  r.results.resize(nj);
  r.labs.reserve(nj);
  for (size_t k = 0; k < nj; ++k) r.labs.push_back(fresh);
  r.biax_of.resize(nj);
  r.errors.resize(nj);
  std::atomic<bool> failed{false};
  for (auto& lk : r.labs) lk.cancel = &failed;
  auto run_one = [&](size_t k) {
    if (failed.load()) return;  // not started: another test has failed
    try {
      r.results[k] = run_job(jobs[k], r.labs[k], base, r.biax_of[k]);
    } catch (const Cancelled&) {
      // stopped for another test's failure, which is the one reported
    } catch (...) {
      r.errors[k] = std::current_exception();
      failed.store(true);
    }
  };
  r.outer = omp_in_parallel() ? 1 : std::min<int>(static_cast<int>(nj), omp_get_max_threads());
  if (r.outer > 1) {
    // Longest first, so that the last test to start is a short one (the kinds' duration
    // ranks: biaxial tests, the higher the pressure the later the peak, then unconfined,
    // Brazilian, tension).
    auto rank = [&](const Job& j) { return scenario::lab_test_kind(j.kind).duration_rank; };
    std::vector<size_t> order(nj);
    for (size_t k = 0; k < nj; ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      const int ra = rank(jobs[a]), rb = rank(jobs[b]);
      return ra != rb ? ra < rb : jobs[a].pressure > jobs[b].pressure;
    });
    const int levels = omp_get_max_active_levels();
    omp_set_max_active_levels(1);
#pragma omp parallel for num_threads(r.outer) schedule(dynamic, 1)
    for (size_t m = 0; m < nj; ++m) run_one(order[m]);
    omp_set_max_active_levels(levels);
  } else {
    for (size_t k = 0; k < nj; ++k) {
      run_one(k);
      if (r.errors[k]) break;
    }
  }
  return r;
}

// The jobs' results in the scenario's order, their records merged into `lab`, the biaxial
// circles into `biax`, and the warnings of a test without a peak or above the quasi-static
// bound; the first failure in that order is thrown.
json merge_series(SeriesRun& r, Lab& lab, std::vector<BiaxialResult>& biax,
                  const io::OutputDir& dir) {
  const size_t nj = r.results.size();
  for (size_t k = 0; k < nj; ++k) {
    if (!r.errors[k]) continue;
    try {
      std::rethrow_exception(r.errors[k]);
    } catch (const run::RunError& e) {
      throw run::RunError(std::string(e.what()) + " Partial results kept in " + dir.path(""));
    }
  }
  json tests = json::array();
  for (size_t k = 0; k < nj; ++k) {
    tests.push_back(r.results[k]);
    for (auto& b : r.biax_of[k]) biax.push_back(std::move(b));
    for (auto& st : r.labs[k].stages) lab.stages.push_back(st);
    for (auto& w : r.labs[k].warnings) lab.warnings.push_back(w);
    lab.total_steps += r.labs[k].total_steps;
  }
  for (const auto& t : tests)
    if (t["test"] != "biaxial" && !t["has_peak"].get<bool>())
      lab.warn(t["folder"].get<std::string>() +
               ": no peak before the maximum strain: the strength reported is the stress at "
               "the end, a lower bound (raise the test's max_*_strain)");
  for (const auto& t : tests)
    if (t.value("inertial_number", 0.0) > kQuasiStaticInertialNumber)
      lab.warn(t["folder"].get<std::string>() + ": measured inertial number " +
               io::human(t["inertial_number"].get<double>()) + " above the quasi-static bound " +
               io::human(kQuasiStaticInertialNumber));
  return tests;
}

}  // namespace

json Laboratory::run_tests(const scenario::Scenario& laws, io::OutputDir& dir,
                           const std::string& prefix) const {
  const scenario::Scenario& sc = impl_->sc;
  const scenario::LabSpec& L = sc.lab;
  Lab lab = impl_->ctx;  // a copy: stages and warnings of the preparation, then this run's
  lab.dir = &dir;
  lab.prefix = prefix;
  lab.total_steps = 0;
  step::Simulation base = impl_->base;
  run::install_laws(laws, base);
  lab.wave_speed = std::sqrt(base.law(lab.mat, lab.mat).kn / lab.rho);
  if (!prefix.empty()) std::filesystem::create_directories(dir.path(prefix));
  const auto& g = sc.erdf[0].spec;
  const auto& gen = base.generation_reports.at(0);
  const int64_t bonds = impl_->bonds;
  const double coordination = impl_->coordination;
  const double sigma_ref = impl_->sigma_ref, i_est = impl_->i_est;
  const std::string& sigma_ref_is = impl_->sigma_ref_is;
  // the series, each test on its own copy of the sample with its own Lab record (the
  // preparation's stages and warnings stay in `lab` alone), merged in the scenario's order
  Lab fresh = lab;
  fresh.stages = json::array();
  fresh.warnings = json::array();
  SeriesRun series = run_series(series_jobs(L), base, fresh);
  const int outer = series.outer;
  std::vector<BiaxialResult> biax;
  const json tests = merge_series(series, lab, biax, dir);
  // top-level macro parameters
  const json macro = macro_parameters(tests, biax, lab);
  json summary = {{"claydem_version", core::kVersion},
                  {"scenario", sc.file},
                  {"title", sc.title},
                  {"seed", sc.seed},
                  {"threads", omp_get_max_threads()},
                  {"tests_side_by_side", outer}};
  summary["sample"] = {{"material", sc.materials[lab.mat].name},
                       {"count", gen.count},
                       {"porosity", gen.porosity},
                       {"target_porosity", gen.target_porosity},
                       {"d_min_m", gen.d_min},
                       {"d_max_m", gen.d_max},
                       {"d_mean_equivalent_m", lab.d_mean},
                       {"box_m", {g.lo.x, g.lo.y, g.hi.x, g.hi.y}},
                       {"bonds_installed", bonds},
                       {"coordination_number", coordination},
                       {"erdf_steps", gen.steps},
                       {"erdf_wall_time_s", gen.wall_seconds},
                       {"erdf_lowest_mu", gen.lowest_mu},
                       {"state_hash", std::to_string(impl_->base.state_hash())}};
  summary["loading"] = {
      {"strain_rate_per_s", lab.rate},         {"inertial_number_target", L.inertial_number},
      {"sigma_ref_kPa", sigma_ref / 1e3},      {"sigma_ref_is", sigma_ref_is},
      {"inertial_number_at_sigma_ref", i_est}, {"quasi_static_bound", kQuasiStaticInertialNumber},
      {"local_damping", L.local_damping}};
  for (auto it = macro.begin(); it != macro.end(); ++it) summary[it.key()] = it.value();
  summary["tests"] = tests;
  summary["stages"] = lab.stages;
  summary["warnings"] = lab.warnings;
  summary["steps"] = lab.total_steps;
  // the figures, from the files just written (as `claydem plot` redraws them)
  report::draw_lab_figures(dir.path(prefix), summary);
  return summary;
}

run::RunReport run_lab(const scenario::Scenario& sc, const run::RunOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const auto t_start = Clock::now();
  const Laboratory lab(sc, opt);
  io::OutputDir dir(opt.out_dir);
  io::render_png(lab.sample(), dir.path("sample.png"),
                 (sc.title.empty() ? sc.file : sc.title) + ": prepared sample");
  json summary = lab.run_tests(sc, dir, "");
  const double wall = std::chrono::duration<double>(Clock::now() - t_start).count();
  summary["wall_time_s"] = wall;
  io::write_file_atomic(dir.path("scenario.toml"),
                        report::scenario_as_run(sc.file, sc.source_text, sc.overrides));
  io::write_file_atomic(dir.path("summary.json"), summary.dump(2) + "\n");
  report::write_report_html(dir.path(""), summary);
  dir.commit();
  if (!opt.quiet) {
    std::printf("\n%s: %s\n", sc.file.c_str(), sc.title.c_str());
    for (const char* k : {"young_modulus_MPa", "poisson_ratio", "peak_stress_kPa", "strain_at_peak",
                          "tensile_strength_kPa", "brazilian_tensile_strength_kPa",
                          "friction_angle_deg", "cohesion_kPa"})
      if (summary.contains(k)) std::printf("  %-34s %s\n", k, summary[k].dump().c_str());
    std::printf("  results in %s (%s s)\n", dir.target().string().c_str(), io::human(wall).c_str());
  }
  run::RunReport rep;
  rep.wall_seconds = wall;
  rep.steps = summary["steps"].get<int64_t>();
  rep.summary_path = (dir.target() / "summary.json").string();
  rep.summary = summary;
  return rep;
}

}  // namespace claydem::lab
