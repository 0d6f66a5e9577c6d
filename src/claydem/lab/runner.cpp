#include "claydem/lab/runner.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "claydem/io/output_dir.h"
#include "claydem/io/render_png.h"
#include "claydem/lab/build.h"
#include "claydem/lab/cap_cover.h"
#include "claydem/lab/laboratory.h"
#include "claydem/lab/run_common.h"

namespace claydem::lab {

namespace {

using Clock = std::chrono::steady_clock;

struct History {
  std::ofstream out;
  const CapCoverReport* cap = nullptr;
  double e0 = 0.0;
  bool have_e0 = false;

  void header(const step::Simulation& s) {
    out << "step,time_s,stage,dt_s,kinetic_J,strain_J,potential_J,damping_J,friction_J,"
           "wall_work_J,energy_error_J,unbalanced_ratio,contacts,bonds_intact,"
           "broken_tensile,broken_shear";
    for (const auto& w : s.walls)
      out << "," << w.name << "_fx_N," << w.name << "_fy_N," << w.name << "_dx_m," << w.name
          << "_dy_m";
    if (cap) cap->history_header(out);
    out << "\n";
  }
  void row(const step::Simulation& s, const std::string& stage) {
    const step::Energies e = s.energies();
    // Balance: K + U + P + dissipated - work of walls stays equal to its initial value.
    // (Viscous contact damping is not yet counted: it shows up in the error.)
    const double total = e.kinetic + e.strain + e.potential + e.damping + e.friction - e.wall_work;
    if (!have_e0) {
      e0 = total;
      have_e0 = true;
    }
    out << s.step_count << "," << s.time << "," << stage << "," << s.settings.dt << "," << e.kinetic
        << "," << e.strain << "," << e.potential << "," << e.damping << "," << e.friction << ","
        << e.wall_work << "," << (total - e0) << "," << s.unbalanced_ratio() << ","
        << s.contacts_touching() << "," << s.bonds_intact() << "," << s.broken_tensile << ","
        << s.broken_shear;
    for (const auto& w : s.walls)
      out << "," << w.force.x << "," << w.force.y << "," << w.displacement.x << ","
          << w.displacement.y;
    if (cap) cap->history_row(out, s);
    out << "\n";
  }
};

}  // namespace

RunReport run_scenario(const io::Scenario& sc, const RunOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  if (sc.lab.enabled) return run_lab(sc, opt);
  const auto t_start = Clock::now();
  step::Simulation sim = build_simulation(sc, opt.quiet);
  const Region region = model_region(sim);
  io::OutputDir dir(opt.out_dir);
  std::optional<CapCoverReport> cap;
  if (sc.cap_cover.enabled) cap.emplace(sc.cap_cover, dir);
  History hist;
  hist.cap = cap ? &*cap : nullptr;
  hist.out.open(dir.path("history.csv"));
  hist.out << std::setprecision(10);
  hist.header(sim);
  nlohmann::json stages = nlohmann::json::array();
  int64_t total_steps = 0;
  auto last_progress = Clock::now();
  try {
    for (const auto& st : sc.stages) {
      sim.settings.local_damping = st.local_damping;
      for (const auto& wc : st.walls) {
        core::Wall& w = sim.walls[wc.wall];
        if (wc.servo) {
          w.control = core::WallControl::kServo;
          w.servo_target_N = wc.servo_force;
          w.servo_max_speed = wc.servo_max_speed;
          w.servo_gain_factor = wc.servo_gain;
        } else {
          w.control = core::WallControl::kVelocity;
          w.ramp_duration = wc.ramp;
          if (wc.ramp > 0.0) {  // from the current velocity to the new one
            w.ramp_from = w.velocity;
            w.ramp_to = wc.velocity;
            w.ramp_t0 = sim.time;
          } else {
            w.velocity = wc.velocity;
          }
        }
      }
      const double stable_dt = sim.estimate_timestep(1.0);
      sim.settings.dt = scenario_timestep(sc, sim);
      int64_t bonds = 0;
      for (const auto& b : st.bonds) bonds += sim.install_bonds(b.a, b.b, b.gap_tolerance);
      if (cap) cap->stage_started(sim, st.name);
    const int64_t step0 = sim.step_count;
      const double t0 = sim.time;
      const auto stage_wall0 = Clock::now();
      std::string reason;
      double ratio = -1.0;
      if (sc.timestep > stable_dt && !opt.quiet)
        std::fprintf(stderr,
                     "claydem: warning: timestep_s = %g s exceeds the stable estimate %g s "
                     "(sqrt(m/k)); expect a blow-up\n",
                     sc.timestep, stable_dt);
      for (;;) {
        try {
          sim.step();
          if (cap) cap->after_step(sim);
        } catch (const step::BlowUpError& e) {
          throw RunError(sc.file + ": the run blew up: " + e.what());
        }
        const int64_t n = sim.step_count - step0;
        if (n % st.history_every == 0) hist.row(sim, st.name);
        if (n % st.check_every == 0) {
          check_sane(sim, sc, stable_dt, region);
          if (st.stop_unbalanced_ratio > 0.0 && n >= st.min_steps) {
            ratio = sim.unbalanced_ratio();
            if (ratio > 0.0 && ratio < st.stop_unbalanced_ratio) {
              reason = "unbalanced_ratio";
              break;
            }
          }
        }
        if (st.max_steps > 0 && n >= st.max_steps) {
          reason = "max_steps";
          break;
        }
        if (st.max_time > 0.0 && sim.time - t0 >= st.max_time * (1.0 - 1e-12)) {
          reason = "max_time";
          break;
        }
        if (!opt.quiet && (n & 255) == 0)
          progress_line(last_progress, stage_wall0, st.name, n, sim.time, sim);
      }
      check_sane(sim, sc, stable_dt, region);
      if ((sim.step_count - step0) % st.history_every != 0) hist.row(sim, st.name);
      const int64_t n = sim.step_count - step0;
      total_steps += n;
      const double el = std::chrono::duration<double>(Clock::now() - stage_wall0).count();
      if (!opt.quiet) {
        std::fprintf(stderr, "\r[%s] done: %lld steps, %s s simulated, %s s wall (%s)%20s\n",
                     st.name.c_str(), static_cast<long long>(n), human(sim.time - t0).c_str(),
                     human(el).c_str(), reason.c_str(), "");
      }
      stages.push_back({{"name", st.name},
                        {"steps", n},
                        {"simulated_time_s", sim.time - t0},
                        {"wall_time_s", el},
                        {"timestep_s", sim.settings.dt},
                        {"stop_reason", reason},
                        {"unbalanced_ratio", sim.unbalanced_ratio()},
                        {"bonds_installed", bonds}});
    }
  } catch (const RunError& e) {
    // Keep what was written so far, under the staging name, and say where it is.
    hist.out.close();
    write_events(sim, dir.path("events.csv"));
    throw RunError(std::string(e.what()) + " Partial history and events kept in " +
                   std::filesystem::path(dir.path("")).string());
  }
  hist.out.close();
  if (!hist.out) throw std::runtime_error("cannot write " + dir.path("history.csv"));
  write_events(sim, dir.path("events.csv"));
  write_particles(sim, dir.path("particles_final.csv"));
  io::render_png(sim, dir.path("final.png"),
                 (sc.title.empty() ? sc.file : sc.title) + "  (t = " + human(sim.time) + " s, " +
                     std::to_string(sim.broken_tensile + sim.broken_shear) + " broken bonds)");
  const double wall = std::chrono::duration<double>(Clock::now() - t_start).count();
  const step::Energies e = sim.energies();
  nlohmann::json generation = nlohmann::json::array();
  for (const auto& g : sim.generation_reports)
    generation.push_back({{"where", g.where},
                          {"material", g.material},
                          {"count", g.count},
                          {"porosity", g.porosity},
                          {"target_porosity", g.target_porosity},
                          {"d_min_m", g.d_min},
                          {"d_max_m", g.d_max},
                          {"steps", g.steps},
                          {"lowest_mu", g.lowest_mu},
                          {"wall_time_s", g.wall_seconds}});
  nlohmann::json walls = nlohmann::json::array();
  for (const auto& w : sim.walls)
    walls.push_back({{"name", w.name},
                     {"force_N", {w.force.x, w.force.y}},
                     {"displacement_m", {w.displacement.x, w.displacement.y}},
                     {"contacts", w.contacts}});
  nlohmann::json summary = {
      {"claydem_version", "0.1.0"},
      {"scenario", sc.file},
      {"title", sc.title},
      {"seed", sc.seed},
      {"threads", omp_get_max_threads()},
      {"particles", sim.particles.size()},
      {"clusters", sim.clusters.size()},
      {"steps", total_steps},
      {"simulated_time_s", sim.time},
      {"wall_time_s", wall},
      {"particle_steps_per_s", wall > 0 ? total_steps * double(sim.particles.size()) / wall : 0},
      {"neighbour_rebuilds", sim.rebuilds},
      {"contacts_touching", sim.contacts_touching()},
      {"bonds_intact", sim.bonds_intact()},
      {"broken_bonds_tensile", sim.broken_tensile},
      {"broken_bonds_shear", sim.broken_shear},
      {"bonds_yielded_in_shear", sim.bonds_yielded()},
      {"energies_J",
       {{"kinetic", e.kinetic},
        {"strain", e.strain},
        {"potential", e.potential},
        {"damping_dissipated", e.damping},
        {"friction_dissipated", e.friction},
        {"wall_work", e.wall_work}}},
      {"walls", walls},
      {"generation", generation},
      {"stages", stages},
      {"state_hash", std::to_string(sim.state_hash())},
      {"files", {"history.csv", "events.csv", "particles_final.csv", "final.png"}}};
  std::string report_text;
  if (cap) {
    const nlohmann::json cc = cap->finish(sim, report_text);
    for (auto it = cc.begin(); it != cc.end(); ++it) summary[it.key()] = it.value();
    summary["files"].push_back("load_displacement.png");
    summary["files"].push_back("report.txt");
    summary["files"].push_back("cracks.csv");
  }
  io::write_file_atomic(dir.path("summary.json"), summary.dump(2) + "\n");
  dir.commit();
  if (!opt.quiet && !report_text.empty()) std::printf("\n%s\n", report_text.c_str());
  RunReport rep;
  rep.wall_seconds = wall;
  rep.steps = total_steps;
  rep.summary_path = (dir.target() / "summary.json").string();
  return rep;
}

}  // namespace claydem::lab
