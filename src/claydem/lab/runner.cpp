#include "claydem/lab/runner.h"

#include <omp.h>

#include <csignal>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "claydem/io/checkpoint.h"
#include "claydem/io/output_dir.h"
#include "claydem/io/render_png.h"
#include "claydem/io/vtk.h"
#include "claydem/lab/build.h"
#include "claydem/lab/cap_cover.h"
#include "claydem/lab/laboratory.h"
#include "claydem/lab/run_common.h"
#include "claydem/io/scenario_reader.h"

namespace claydem::lab {

namespace {

using Clock = std::chrono::steady_clock;

struct History {
  std::ofstream out;
  const CapCoverReport* cap = nullptr;
  double e0 = 0.0, p0 = 0.0;
  bool have_e0 = false;
  double last_error = 0.0, last_scale = 0.0;

  // The balance error relative to the energy that changed hands (kinetic, strain,
  // dissipated, walls' work, change of potential): 0 when nothing happened.
  double relative_error() const { return last_scale > 0.0 ? std::abs(last_error) / last_scale : 0.0; }

  void header(const step::Simulation& s) {
    out << "step,time_s,stage,dt_s,kinetic_J,strain_J,potential_J,damping_J,friction_J,"
           "wall_work_J,bond_strain_J,bond_released_J,energy_error_J,unbalanced_ratio,contacts,bonds_intact,"
           "broken_tensile,broken_shear";
    for (const auto& w : s.walls)
      out << "," << w.name << "_fx_N," << w.name << "_fy_N," << w.name << "_dx_m," << w.name
          << "_dy_m";
    if (cap) cap->history_header(out);
    out << "\n";
  }
  // Balance: K + U + P + dissipated (local and viscous damping, friction slip, the springs
  // of bonds that broke open) - work of the walls stays equal to its value at the first row (plus the strain energy of bonds
  // installed since, see bonds_installed). Updates last_error and last_scale.
  // (from this step's energies, Simulation::energies(); returns them)
  const step::Energies& balance(const step::Energies& e) {
    const double total = e.kinetic + e.strain + e.potential + e.damping + e.friction +
                         e.bond_released - e.wall_work;
    if (!have_e0) {
      e0 = total;
      p0 = e.potential;
      have_e0 = true;
    }
    last_error = total - e0;
    last_scale = e.kinetic + e.strain + std::abs(e.potential - p0) + e.damping + e.friction +
                 e.bond_released + std::abs(e.wall_work);
    return e;
  }
  // Bonds installed across a gap start stretched: the strain energy they add is work of
  // the installation, not an error of the balance.
  void bonds_installed(double energy) {
    if (have_e0) e0 += energy;
  }
  void row(const step::Simulation& s, const std::string& stage) { row(s, stage, s.energies()); }
  void row(const step::Simulation& s, const std::string& stage, const step::Energies& energies) {
    const step::Energies& e = balance(energies);
    out << s.step_count << "," << s.time << "," << stage << "," << s.settings.dt << "," << e.kinetic
        << "," << e.strain << "," << e.potential << "," << e.damping << "," << e.friction << ","
        << e.wall_work << "," << e.bond_strain << "," << e.bond_released << "," << last_error << "," << s.unbalanced_ratio() << ","
        << s.contacts_touching() << "," << s.bonds_intact() << "," << s.broken_tensile << ","
        << s.broken_shear;
    for (const auto& w : s.walls)
      out << "," << w.force.x << "," << w.force.y << "," << w.displacement.x << ","
          << w.displacement.y;
    if (cap) cap->history_row(out, s);
    out << "\n";
  }
};


// ----------------------------------------------------------------- signals

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

// SIGINT / SIGTERM set a flag that the stage loop reads after each step; the previous
// handlers come back when the run ends. The handler is installed before the model is
// built (a signal during sample generation stops the run after its first step, with a
// checkpoint) and resets itself: a second Ctrl-C ends the program at once.
class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESETHAND;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

// ----------------------------------------------------------------- the stage run

// Where the run is: saved in checkpoints with the model.
struct Progress {
  uint64_t stage = 0;     // the current stage
  bool in_stage = false;  // its start actions (controls, timestep, bonds) are done
  int64_t step0 = 0;      // step count at the stage's start
  double t0 = 0.0;        // time at the stage's start
  int64_t bonds = 0;      // bonds installed at the stage's start
  double stage_wall = 0.0;  // wall seconds of the stage in earlier parts of the run
  int64_t total_steps = 0;  // stage steps of the finished stages
  double wall_before = 0.0;  // wall seconds of the earlier parts
  int parts = 1;             // 1 + number of resumes
  Region region{};
  double e0 = 0.0, p0 = 0.0;
  bool have_e0 = false;
  double last_error = 0.0, last_scale = 0.0;
};

// Field by field (no padding bytes in the file).
void save_progress(core::ByteWriter& w, const Progress& p) {
  w.pod(p.stage);
  w.pod(p.in_stage);
  w.pod(p.step0);
  w.pod(p.t0);
  w.pod(p.bonds);
  w.pod(p.stage_wall);
  w.pod(p.total_steps);
  w.pod(p.wall_before);
  w.pod(p.parts);
  for (double d : {p.region.x0, p.region.y0, p.region.x1, p.region.y1, p.e0, p.p0}) w.pod(d);
  w.pod(p.have_e0);
  w.pod(p.last_error);
  w.pod(p.last_scale);
}
void load_progress(core::ByteReader& r, Progress& p) {
  r.pod(p.stage);
  r.pod(p.in_stage);
  r.pod(p.step0);
  r.pod(p.t0);
  r.pod(p.bonds);
  r.pod(p.stage_wall);
  r.pod(p.total_steps);
  r.pod(p.wall_before);
  r.pod(p.parts);
  for (double* d : {&p.region.x0, &p.region.y0, &p.region.x1, &p.region.y1, &p.e0, &p.p0}) r.pod(*d);
  r.pod(p.have_e0);
  r.pod(p.last_error);
  r.pod(p.last_scale);
}

struct Saved {  // what a checkpoint holds besides the model
  io::Scenario scenario;
  std::string target;
  Progress progress;
  std::string stages_json, history;
  std::string checkpoint_dir;
};

std::string signal_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "signal " + std::to_string(sig);
}

class StageRun {
 public:
  StageRun(const io::Scenario& sc, const RunOptions& opt) : sc_(sc), opt_(opt) {}

  RunReport fresh() {
    sim_ = build_simulation(sc_, opt_.quiet);
    pr_.region = model_region(sim_);
    dir_.emplace(opt_.out_dir);
    if (sc_.cap_cover.enabled) cap_.emplace(sc_.cap_cover, *dir_);
    open_history("");
    return run();
  }

  // Loads the rest of the checkpoint (the model, the analyses); then go() runs.
  void resume(Saved& saved, core::ByteReader& r, const std::string& checkpoint) {
    pr_ = saved.progress;
    ++pr_.parts;
    stages_ = nlohmann::json::parse(saved.stages_json);
    sim_.load_state(r);
    dir_.emplace(opt_.out_dir);
    std::string missing;
    if (r.pod<uint8_t>()) {
      if (!sc_.cap_cover.enabled) throw core::TruncatedError("cap-cover state without [cap_cover]");
      cap_.emplace(sc_.cap_cover, *dir_);
      cap_->load_state(r, saved.checkpoint_dir, missing);
      if (!cap_->consistent_with(sim_)) throw core::TruncatedError("inconsistent cap-cover state");
    }
    r.tag("vtk");
    const int64_t vtk_every = r.pod<int64_t>();
    if (opt_.vtk_every == 0) opt_.vtk_every = vtk_every;
    vtk_index_ = r.pod<int32_t>();
    vtk_last_step_ = r.pod<int64_t>();
    const uint64_t nv = r.pod<uint64_t>();
    if (nv > (uint64_t{1} << 32)) throw core::TruncatedError("inconsistent state: VTK frame count");
    for (uint64_t k = 0; k < nv; ++k) {
      const double t = r.pod<double>();
      std::array<std::string, 3> files;
      for (auto& f : files) {
        f = r.str();
        if (f.find('/') != std::string::npos || f.find("..") != std::string::npos)
          throw core::TruncatedError("inconsistent state: a VTK file name with a path");
        std::error_code ec;
        std::filesystem::create_directories(dir_->path("vtk"), ec);
        std::filesystem::copy_file(std::filesystem::path(saved.checkpoint_dir) / "vtk" / f,
                                   dir_->path("vtk/" + f),
                                   std::filesystem::copy_options::overwrite_existing, ec);
        if (ec) missing += (missing.empty() ? "" : ", ") + std::string("vtk/") + f;
      }
      vtk_frames_.push_back({t, files});
    }
    r.tag("end");
    if (!r.done()) throw core::TruncatedError("bytes after the end of the state");
    if (!missing.empty() && !opt_.quiet)
      std::fprintf(stderr, "claydem: warning: frames drawn before the checkpoint are missing from %s: %s\n",
                   saved.checkpoint_dir.c_str(), missing.c_str());
    resumed_from_ = checkpoint;
    const std::filesystem::path from = saved.checkpoint_dir;
    if (from.filename().string().find(".partial-") != std::string::npos &&
        std::filesystem::absolute(from) != std::filesystem::path(dir_->path("")).parent_path())
      stale_partial_ = from;
    open_history(saved.history);
    if (!opt_.quiet)
      std::fprintf(stderr, "claydem: resuming %s at step %lld (stage %llu of %zu)\n",
                   sc_.file.c_str(), static_cast<long long>(sim_.step_count),
                   static_cast<unsigned long long>(pr_.stage + 1), sc_.stages.size());
  }
  RunReport go() { return run(); }

 private:
  void open_history(const std::string& earlier) {
    hist_.cap = cap_ ? &*cap_ : nullptr;
    hist_.e0 = pr_.e0;
    hist_.p0 = pr_.p0;
    hist_.have_e0 = pr_.have_e0;
    hist_.last_error = pr_.last_error;
    hist_.last_scale = pr_.last_scale;
    hist_.out.open(dir_->path("history.csv"), std::ios::binary);
    hist_.out << std::setprecision(10);
    if (earlier.empty())
      hist_.header(sim_);
    else
      hist_.out << earlier;
  }

  // The run's state as a checkpoint payload (history.csv so far included).
  void checkpoint() {
    if (cap_) cap_->draw_frames();  // (the checkpoint lists them: they must exist)
    hist_.out.flush();
    if (!hist_.out) throw std::runtime_error("cannot write " + dir_->path("history.csv") + " (disk full?)");
    std::string history;
    {
      std::ifstream in(dir_->path("history.csv"), std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      history = ss.str();
    }
    pr_.e0 = hist_.e0;
    pr_.p0 = hist_.p0;
    pr_.have_e0 = hist_.have_e0;
    pr_.last_error = hist_.last_error;
    pr_.last_scale = hist_.last_scale;
    Progress p = pr_;
    p.stage_wall = stage_wall_now();
    p.wall_before = pr_.wall_before + seconds_since(t_start_);
    core::ByteWriter w;
    w.tag("claydem-run");
    w.str(sc_.source_text);
    w.str(sc_.file);
    w.str(std::filesystem::absolute(sc_.base_dir).string());  // resumable from any folder
    w.pod<uint8_t>(sc_.seed_override.has_value());
    w.pod<uint64_t>(sc_.seed_override.value_or(0));
    w.pod<uint64_t>(sc_.overrides.size());  // (format version 2)
    for (const auto& o : sc_.overrides) w.str(o);
    w.str(dir_->target().string());
    save_progress(w, p);
    w.str(stages_.dump());
    w.str(history);
    sim_.save_state(w);
    w.pod<uint8_t>(cap_.has_value());
    if (cap_) cap_->save_state(w);
    w.tag("vtk");
    w.pod<int64_t>(opt_.vtk_every);  // the run's output settings carry over to a resume
    w.pod<int32_t>(vtk_index_);
    w.pod<int64_t>(vtk_last_step_);
    w.pod<uint64_t>(vtk_frames_.size());
    for (const auto& [t, files] : vtk_frames_) {
      w.pod(t);
      for (const auto& f : files) w.str(f);
    }
    w.tag("end");
    io::write_checkpoint(dir_->path("checkpoint.bin"), w.take());
    last_checkpoint_ = Clock::now();
  }

  // A VTK frame of the current state (once per step at most), and the .pvd series so far.
  void vtk_frame() {
    if (opt_.vtk_every <= 0 || vtk_last_step_ == sim_.step_count) return;
    const auto& p = sim_.particles;
    io::VtkExtent ex{1e300, 1e300, -1e300, -1e300};
    for (size_t i = 0; i < p.size(); ++i) {
      ex.x0 = std::min(ex.x0, p.x[i] - p.r[i]);
      ex.y0 = std::min(ex.y0, p.y[i] - p.r[i]);
      ex.x1 = std::max(ex.x1, p.x[i] + p.r[i]);
      ex.y1 = std::max(ex.y1, p.y[i] + p.r[i]);
    }
    const auto files = io::write_vtk_frame(sim_, dir_->path("vtk"), vtk_index_++, ex);
    vtk_frames_.push_back({sim_.time, {files[0], files[1], files[2]}});
    vtk_last_step_ = sim_.step_count;
  }
  void write_pvds() {
    if (vtk_frames_.empty()) return;
    const char* names[3] = {"particles.pvd", "contacts.pvd", "walls.pvd"};
    for (int k = 0; k < 3; ++k) {
      std::vector<std::pair<double, std::string>> series;
      for (const auto& [t, files] : vtk_frames_) series.push_back({t, "vtk/" + files[k]});
      io::write_pvd(dir_->path(names[k]), series);
    }
  }

  static double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  }
  double stage_wall_now() const { return pr_.stage_wall + seconds_since(stage_wall0_); }

  // Stops the run with a checkpoint: a signal, or the stop_after step budget.
  [[noreturn]] void stop(int sig, const std::string& stage) {
    checkpoint();
    hist_.out.close();
    write_events(sim_, dir_->path("events.csv"));
    write_pvds();
    // the folder this run was resumed from is superseded by the checkpoint just written
    if (!stale_partial_.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(stale_partial_, ec);
    }
    const std::string folder = std::filesystem::path(dir_->path("")).parent_path().string();
    std::ostringstream m;
    m << (sig ? "interrupted by " + signal_name(sig) : std::string("stopped (--stop-after)"))
      << " at step " << sim_.step_count << ", stage '" << stage << "' (t = " << human(sim_.time)
      << " s). Checkpoint, history.csv and events.csv so far are in " << folder
      << "; continue with: claydem run --resume " << folder << "/checkpoint.bin";
    throw Interrupted(m.str(), sig);
  }

  // Energy created from nothing (the balance gains more than a quarter of all the energy
  // exchanged): an unstable integration, caught before positions become non-finite.
  void check_energy(double stable_dt, const step::Energies& energies) {
    const step::Energies& e = hist_.balance(energies);
    if (!(hist_.last_error > kCreatedEnergyFraction * hist_.last_scale) || hist_.last_scale <= 0.0)
      return;
    std::ostringstream m;
    m << sc_.file << ": the run blew up at step " << sim_.step_count
      << " (energy is created: the energy balance gained " << hist_.last_error << " J/m, "
      << human(100.0 * hist_.last_error / hist_.last_scale)
      << " % of the energy exchanged, with no work to account for it; kinetic energy "
      << e.kinetic << " J/m). Likely cause: the timestep " << sim_.settings.dt
      << " s is too large for the stiffness (stable estimate " << stable_dt
      << " s), or a stiffness or density is mistyped (units N/m and kg/m^3).";
    throw RunError(m.str());
  }
  static constexpr double kCreatedEnergyFraction = 0.25;

  void start_stage(const io::StageSpec& st) {
    double installed = 0.0;
    pr_.bonds = begin_stage(sc_, st, sim_, &installed);
    hist_.bonds_installed(installed);
    if (cap_) cap_->stage_started(sim_, st.name);
    pr_.step0 = sim_.step_count;
    pr_.t0 = sim_.time;
    pr_.stage_wall = 0.0;
    pr_.in_stage = true;
  }

  RunReport run() {
    last_checkpoint_ = Clock::now();
    part_step0_ = sim_.step_count;
    auto last_progress = Clock::now();
    try {
      for (; pr_.stage < sc_.stages.size(); ++pr_.stage) {
        const io::StageSpec& st = sc_.stages[pr_.stage];
        const double stable_dt = sim_.estimate_timestep(1.0);
        if (!pr_.in_stage) start_stage(st);
        stage_wall0_ = Clock::now();
        const int64_t n_part0 = sim_.step_count - pr_.step0;
        std::string reason;
        if (sc_.timestep > stable_dt && !opt_.quiet)
          std::fprintf(stderr,
                       "claydem: warning: timestep_s = %g s exceeds the stable estimate %g s "
                       "(sqrt(m/k)); expect a blow-up\n",
                       sc_.timestep, stable_dt);
        for (;;) {
          try {
            sim_.step();
            if (cap_) cap_->after_step(sim_);
          } catch (const step::BlowUpError& e) {
            throw RunError(sc_.file + ": the run blew up: " + e.what());
          }
          const int64_t n = sim_.step_count - pr_.step0;
          const bool row_due = n % st.history_every == 0, check_due = n % st.check_every == 0;
          // never a non-finite number in history.csv: the checks run before a row (the
          // step's energies computed once for the three)
          if (row_due || check_due) {
            const step::Energies e = sim_.energies();
            check_sane(sim_, sc_, stable_dt, pr_.region, &e);
            if (row_due) hist_.row(sim_, st.name, e);
            if (check_due) check_energy(stable_dt, e);
          }
          reason = stage_stop(st, sim_, n, pr_.t0);
          if (!reason.empty()) break;
          if (!opt_.quiet && (n & 255) == 0)
            progress_line(last_progress, stage_wall0_, st.name, n - n_part0, sim_.time, sim_);
          if (opt_.vtk_every > 0 && sim_.step_count % opt_.vtk_every == 0) vtk_frame();
          if (g_signal) stop(g_signal, st.name);
          if (opt_.stop_after > 0 && sim_.step_count - part_step0_ >= opt_.stop_after)
            stop(0, st.name);
          if ((opt_.checkpoint_every > 0 && n % opt_.checkpoint_every == 0) ||
              (opt_.checkpoint_minutes > 0.0 && (n & 1023) == 0 &&
               seconds_since(last_checkpoint_) > 60.0 * opt_.checkpoint_minutes))
            checkpoint();
        }
        check_sane(sim_, sc_, stable_dt, pr_.region);
        const int64_t n = sim_.step_count - pr_.step0;
        if (n % st.history_every != 0) hist_.row(sim_, st.name);
        pr_.total_steps += n;
        const double el = stage_wall_now();
        if (!opt_.quiet) {
          std::fprintf(stderr, "\r[%s] done: %lld steps, %s s simulated, %s s wall (%s)%20s\n",
                       st.name.c_str(), static_cast<long long>(n), human(sim_.time - pr_.t0).c_str(),
                       human(el).c_str(), reason.c_str(), "");
        }
        stages_.push_back({{"name", st.name},
                           {"steps", n},
                           {"simulated_time_s", sim_.time - pr_.t0},
                           {"wall_time_s", el},
                           {"timestep_s", sim_.settings.dt},
                           {"stop_reason", reason},
                           {"unbalanced_ratio", sim_.unbalanced_ratio()},
                           {"bonds_installed", pr_.bonds}});
        pr_.in_stage = false;
        vtk_frame();
        if (pr_.stage + 1 < sc_.stages.size()) {
          ++pr_.stage;  // the checkpoint at a stage's end resumes at the next one
          checkpoint();
          --pr_.stage;
        }
        if (g_signal) {
          ++pr_.stage;
          stop(g_signal, st.name);
        }
      }
    } catch (const RunError& e) {
      // Keep what was written so far, under the staging name, and say where it is (the
      // crack frames taken but not yet drawn too: the last ones before the failure).
      hist_.out.close();
      write_events(sim_, dir_->path("events.csv"));
      if (cap_) {
        try {
          cap_->draw_frames();
        } catch (const std::exception&) {  // (the run's own error is the one to report)
        }
      }
      throw RunError(std::string(e.what()) + " Partial history and events kept in " +
                     std::filesystem::path(dir_->path("")).string());
    }
    checkpoint();  // the final state: a run can be continued with more stages later
    return finish();
  }

  RunReport finish() {
    io::OutputDir& dir = *dir_;
    hist_.out.close();
    if (!hist_.out) throw std::runtime_error("cannot write " + dir.path("history.csv") + " (disk full?)");
    write_events(sim_, dir.path("events.csv"));
    write_particles(sim_, dir.path("particles_final.csv"));
    vtk_frame();
    write_pvds();
    io::render_png(sim_, dir.path("final.png"),
                   (sc_.title.empty() ? sc_.file : sc_.title) + "  (t = " + human(sim_.time) + " s, " +
                       std::to_string(sim_.broken_tensile + sim_.broken_shear) + " broken bonds)");
    const double wall = pr_.wall_before + seconds_since(t_start_);
    const step::Energies e = sim_.energies();
    nlohmann::json generation = nlohmann::json::array();
    for (const auto& g : sim_.generation_reports)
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
    for (const auto& w : sim_.walls)
      walls.push_back({{"name", w.name},
                       {"force_N", {w.force.x, w.force.y}},
                       {"displacement_m", {w.displacement.x, w.displacement.y}},
                       {"contacts", w.contacts}});
    const int64_t total_steps = pr_.total_steps;
    nlohmann::json summary = {
        {"claydem_version", "0.1.0"},
        {"scenario", sc_.file},
        {"title", sc_.title},
        {"seed", sc_.seed},
        {"overrides", sc_.overrides},
        {"threads", omp_get_max_threads()},
        {"particles", sim_.particles.size()},
        {"clusters", sim_.clusters.size()},
        {"steps", total_steps},
        {"simulated_time_s", sim_.time},
        {"wall_time_s", wall},
        {"run_parts", pr_.parts},
        {"resumed_from", resumed_from_.empty() ? nlohmann::json(nullptr) : nlohmann::json(resumed_from_)},
        {"particle_steps_per_s", wall > 0 ? total_steps * double(sim_.particles.size()) / wall : 0},
        {"neighbour_rebuilds", sim_.rebuilds},
        {"contacts_touching", sim_.contacts_touching()},
        {"bonds_intact", sim_.bonds_intact()},
        {"broken_bonds_tensile", sim_.broken_tensile},
        {"broken_bonds_shear", sim_.broken_shear},
        {"bonds_yielded_in_shear", sim_.bonds_yielded()},
        {"energies_J",
         {{"kinetic", e.kinetic},
          {"strain", e.strain},
          {"potential", e.potential},
          {"damping_dissipated", e.damping},
          {"friction_dissipated", e.friction},
          {"wall_work", e.wall_work},
          {"bond_strain", e.bond_strain},
          {"bond_released", e.bond_released},
          {"balance_error", hist_.last_error},
          {"balance_error_relative", hist_.relative_error()}}},
        {"walls", walls},
        {"generation", generation},
        {"stages", stages_},
        {"state_hash", std::to_string(sim_.state_hash())},
        {"files", {"history.csv", "events.csv", "particles_final.csv", "final.png", "checkpoint.bin"}}};
    if (!vtk_frames_.empty()) {
      summary["vtk_frames"] = vtk_frames_.size();
      for (const char* f : {"particles.pvd", "contacts.pvd", "walls.pvd"}) summary["files"].push_back(f);
    }
    std::string report_text;
    if (cap_) {
      const nlohmann::json cc = cap_->finish(sim_, report_text);
      for (auto it = cc.begin(); it != cc.end(); ++it) summary[it.key()] = it.value();
      summary["files"].push_back("load_displacement.png");
      summary["files"].push_back("report.txt");
      summary["files"].push_back("cracks.csv");
      summary["files"].push_back("load_curve.csv");
    }
    io::write_file_atomic(dir.path("summary.json"), summary.dump(2) + "\n");
    dir.commit();
    if (!stale_partial_.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(stale_partial_, ec);
    }
    if (!opt_.quiet && !report_text.empty()) std::printf("\n%s\n", report_text.c_str());
    RunReport rep;
    rep.wall_seconds = wall;
    rep.steps = total_steps;
    rep.summary_path = (dir.target() / "summary.json").string();
    return rep;
  }

  SignalGuard signals_;  // first: catches signals from the start of the build
  const io::Scenario& sc_;
  RunOptions opt_;
  step::Simulation sim_;
  std::optional<io::OutputDir> dir_;
  std::optional<CapCoverReport> cap_;
  History hist_;
  Progress pr_;
  nlohmann::json stages_ = nlohmann::json::array();
  Clock::time_point t_start_ = Clock::now(), stage_wall0_ = Clock::now(), last_checkpoint_;
  std::string resumed_from_;
  std::filesystem::path stale_partial_;
  int64_t part_step0_ = 0;  // step count when this invocation's stepping began
  int32_t vtk_index_ = 0;
  int64_t vtk_last_step_ = -1;
  std::vector<std::pair<double, std::array<std::string, 3>>> vtk_frames_;  // time, files
};

}  // namespace

int64_t begin_stage(const io::Scenario& sc, const io::StageSpec& st, step::Simulation& sim,
                    double* bond_energy) {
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
  sim.settings.dt = scenario_timestep(sc, sim);
  int64_t bonds = 0;
  for (const auto& b : st.bonds) bonds += sim.install_bonds(b.a, b.b, b.gap_tolerance, bond_energy);
  return bonds;
}

std::string stage_stop(const io::StageSpec& st, const step::Simulation& sim, int64_t n, double t0) {
  if (n % st.check_every == 0 && st.stop_unbalanced_ratio > 0.0 && n >= st.min_steps) {
    const double ratio = sim.unbalanced_ratio();
    if (ratio > 0.0 && ratio < st.stop_unbalanced_ratio) return "unbalanced_ratio";
  }
  if (st.max_steps > 0 && n >= st.max_steps) return "max_steps";
  if (st.max_time > 0.0 && sim.time - t0 >= st.max_time * (1.0 - 1e-12)) return "max_time";
  return "";
}

RunReport run_scenario(const io::Scenario& sc, const RunOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  if (sc.lab.enabled) return run_lab(sc, opt);
  StageRun run(sc, opt);
  return run.fresh();
}

// The --set overrides a checkpoint carries after its --seed (none before format version 2).
static std::vector<std::string> read_overrides(core::ByteReader& r, uint32_t version) {
  std::vector<std::string> out;
  if (version < 2) return out;
  const uint64_t n = r.pod<uint64_t>();
  if (n > 100000) throw core::TruncatedError("inconsistent state: --set override count");
  for (uint64_t k = 0; k < n; ++k) out.push_back(r.str());
  return out;
}

RunReport resume_scenario(const std::string& checkpoint, const RunOptions& opt_in) {
  if (opt_in.threads > 0) omp_set_num_threads(opt_in.threads);
  uint32_t version = 0;
  const std::string payload = io::read_checkpoint(checkpoint, &version);
  Saved saved;  // outlives the run: the StageRun refers to its scenario
  std::unique_ptr<StageRun> run;
  try {
    core::ByteReader r(payload);
    r.tag("claydem-run");
    const std::string text = r.str(), file = r.str(), base_dir = r.str();
    const bool has_seed = r.pod<uint8_t>();
    const uint64_t seed = r.pod<uint64_t>();
    const std::vector<std::string> overrides = read_overrides(r, version);
    saved.scenario = io::read_scenario_text(text, file, base_dir,
                                            has_seed ? std::optional<uint64_t>(seed) : std::nullopt,
                                            overrides);
    saved.target = r.str();
    load_progress(r, saved.progress);
    saved.stages_json = r.str();
    saved.history = r.str();
    if (saved.progress.stage > saved.scenario.stages.size())
      throw core::TruncatedError("a stage index beyond the scenario's stages");
    saved.checkpoint_dir = std::filesystem::absolute(checkpoint).parent_path().string();
    RunOptions opt = opt_in;
    if (opt.out_dir.empty()) opt.out_dir = saved.target;
    run = std::make_unique<StageRun>(saved.scenario, opt);
    run->resume(saved, r, checkpoint);
  } catch (const core::TruncatedError& e) {
    throw io::CheckpointError(checkpoint + ": damaged checkpoint: " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw io::CheckpointError(checkpoint + ": damaged checkpoint: " + e.what());
  }
  return run->go();  // outside: errors of the run are not "damaged checkpoint"
}

step::Simulation checkpoint_model(const std::string& checkpoint) {
  uint32_t version = 0;
  const std::string payload = io::read_checkpoint(checkpoint, &version);
  try {
    core::ByteReader r(payload);
    r.tag("claydem-run");
    for (int k = 0; k < 3; ++k) r.str();  // scenario text, file, base folder
    r.pod<uint8_t>();
    r.pod<uint64_t>();
    read_overrides(r, version);
    r.str();  // target folder
    Progress p;
    load_progress(r, p);
    r.str();  // stages
    r.str();  // history
    step::Simulation sim;
    sim.load_state(r);
    return sim;
  } catch (const core::TruncatedError& e) {
    throw io::CheckpointError(checkpoint + ": damaged checkpoint: " + e.what());
  }
}

}  // namespace claydem::lab
