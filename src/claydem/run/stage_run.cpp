#include "claydem/run/stage_run.h"

#include <omp.h>

#include <csignal>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "claydem/io/checkpoint.h"
#include "claydem/io/number_text.h"
#include "claydem/io/output_dir.h"
#include "claydem/io/render_png.h"
#include "claydem/io/results_csv.h"
#include "claydem/run/build.h"
#include "claydem/run/run_summary.h"
#include "claydem/run/vtk_series.h"

namespace claydem::run {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// ----------------------------------------------------------------- signals

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) {
  g_signal = sig;
}

// SIGINT / SIGTERM set a flag that the run reads after each step; the previous handlers
// come back when the run ends. The handler is installed before the model is built (a
// signal during sample generation stops the run after its first step, with a checkpoint)
// and resets itself: a second Ctrl-C ends the program at once. Runs side by side in one
// process (claydem study: runs on the threads) share it: the first guard clears the flag
// and installs the handler, the last puts the previous ones back, so a signal stops every
// run going on and none is lost.
std::mutex g_guard_mutex;
int g_guards = 0;
struct sigaction g_old_int {
}, g_old_term{};

class SignalGuard {
 public:
  SignalGuard() {
    const std::lock_guard<std::mutex> lock(g_guard_mutex);
    if (g_guards++ > 0) return;
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESETHAND;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &g_old_int);
    sigaction(SIGTERM, &sa, &g_old_term);
  }
  ~SignalGuard() {
    const std::lock_guard<std::mutex> lock(g_guard_mutex);
    if (--g_guards > 0) return;
    sigaction(SIGINT, &g_old_int, nullptr);
    sigaction(SIGTERM, &g_old_term, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
};

std::string signal_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "signal " + std::to_string(sig);
}

// What a checkpoint holds besides the model.
struct Saved {
  scenario::Scenario scenario;
  std::string target;
  Progress progress;
  std::string stages_json, history;
  std::string checkpoint_dir;
};

// ----------------------------------------------------------------- the stage run

class StageRun {
 public:
  StageRun(const scenario::Scenario& sc, const RunOptions& opt, RunPartMaker make_parts)
      : sc_(sc), opt_(opt), make_parts_(std::move(make_parts)), control_(*this) {}

  RunReport fresh() {
    sim_ = build_simulation(sc_, opt_.quiet);
    pr_.region = model_region(sim_);
    dir_.emplace(opt_.out_dir);
    make_parts();
    open_outputs("");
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
    make_parts();
    const uint32_t n_parts = r.pod<uint32_t>();
    if (n_parts != parts_.size())
      throw core::TruncatedError("the states of " + std::to_string(n_parts) +
                                 " run parts where the scenario's run has " +
                                 std::to_string(parts_.size()));
    for (auto& p : parts_) {
      const std::string name = r.str();
      if (name != p->name())
        throw core::TruncatedError("the state of '" + name + "' where the scenario's run has '" +
                                   std::string(p->name()) + "'");
      p->load_state(r, sim_, saved.checkpoint_dir, missing);
    }
    open_outputs(saved.history);
    vtk_->load_state(r, saved.checkpoint_dir, missing);
    r.tag("end");
    if (!r.done()) throw core::TruncatedError("bytes after the end of the state");
    if (!missing.empty() && !opt_.quiet)
      std::fprintf(stderr,
                   "claydem: warning: frames drawn before the checkpoint are missing from %s: %s\n",
                   saved.checkpoint_dir.c_str(), missing.c_str());
    resumed_from_ = checkpoint;
    const std::filesystem::path from = saved.checkpoint_dir;
    if (from.filename().string().find(".partial-") != std::string::npos &&
        std::filesystem::absolute(from) != std::filesystem::path(dir_->path("")).parent_path())
      stale_partial_ = from;
    if (!opt_.quiet)
      std::fprintf(stderr, "claydem: resuming %s at step %lld (stage %llu of %zu)\n",
                   sc_.file.c_str(), static_cast<long long>(sim_.step_count),
                   static_cast<unsigned long long>(pr_.stage + 1), sc_.stages.size());
  }
  RunReport go() { return run(); }

 private:
  // Checkpoints on their schedule, and the stops with a checkpoint (a signal, stop_after).
  class Control : public StageObserver {
   public:
    explicit Control(StageRun& run) : run_(run) {}
    void going_on(StageView& v) override {
      const RunOptions& o = run_.opt_;
      if (g_signal) run_.stop(g_signal, v.name);
      if (o.stop_after > 0 && v.sim.step_count - run_.part_step0_ >= o.stop_after)
        run_.stop(0, v.name);
      if ((o.checkpoint_every > 0 && v.n % o.checkpoint_every == 0) ||
          (o.checkpoint_minutes > 0.0 && (v.n & 1023) == 0 &&
           seconds_since(run_.last_checkpoint_) > 60.0 * o.checkpoint_minutes))
        run_.checkpoint();
    }

   private:
    StageRun& run_;
  };

  // The run's parts, in their order (the order of the maker's list within one place).
  void make_parts() {
    if (make_parts_) parts_ = make_parts_(sc_, *dir_);
    std::stable_sort(parts_.begin(), parts_.end(),
                     [](const auto& a, const auto& b) { return a->order() < b->order(); });
  }

  void open_outputs(const std::string& earlier_history) {
    std::vector<const HistoryColumns*> extra;
    for (const auto& p : parts_)
      if (const HistoryColumns* h = p->history_columns()) extra.push_back(h);
    hist_.emplace(sc_.file, extra);
    hist_->balance = pr_.balance;
    hist_->open(dir_->path("history.csv"), sim_, earlier_history);
    vtk_.emplace(*dir_, opt_.vtk_every);
  }

  double stage_wall_now() const { return loop_ ? loop_->wall_seconds() : pr_.stage_wall; }

  // The run's state as a checkpoint payload (history.csv so far included).
  void checkpoint() {
    for (auto& p : parts_) p->flush();  // (the checkpoint lists their files: they must exist)
    const std::string history = hist_->text_so_far();
    pr_.balance = hist_->balance;
    Progress p = pr_;
    p.stage_wall = stage_wall_now();
    p.wall_before = pr_.wall_before + seconds_since(t_start_);
    core::ByteWriter w;
    w.tag("claydem-run");
    save_scenario(w, sc_);
    w.str(dir_->target().string());
    save_progress(w, p);
    w.str(stages_.dump());
    w.str(history);
    sim_.save_state(w);
    w.pod<uint32_t>(static_cast<uint32_t>(parts_.size()));
    for (const auto& p : parts_) {
      w.str(std::string(p->name()));
      p->save_state(w);
    }
    vtk_->save_state(w);
    w.tag("end");
    io::write_checkpoint(dir_->path("checkpoint.bin"), w.take());
    last_checkpoint_ = Clock::now();
  }

  // Stops the run with a checkpoint: a signal, or the stop_after step budget.
  [[noreturn]] void stop(int sig, const std::string& stage) {
    checkpoint();
    hist_->close(false);
    io::write_events(sim_, dir_->path("events.csv"));
    vtk_->write_pvds();
    // the folder this run was resumed from is superseded by the checkpoint just written
    if (!stale_partial_.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(stale_partial_, ec);
    }
    const std::string folder = std::filesystem::path(dir_->path("")).parent_path().string();
    std::ostringstream m;
    m << (sig ? "interrupted by " + signal_name(sig) : std::string("stopped (--stop-after)"))
      << " at step " << sim_.step_count << ", stage '" << stage << "' (t = " << io::human(sim_.time)
      << " s). Checkpoint, history.csv and events.csv so far are in " << folder
      << "; continue with: claydem run --resume " << folder << "/checkpoint.bin";
    throw Interrupted(m.str(), sig);
  }

  // The start actions of a stage (controls, timestep, bonds).
  void start_stage(const scenario::StageSpec& st) {
    double installed = 0.0;
    pr_.bonds = begin_stage(sc_, st, sim_, &installed);
    hist_->bonds_installed(installed);
    pr_.step0 = sim_.step_count;
    pr_.t0 = sim_.time;
    pr_.stage_wall = 0.0;
    pr_.in_stage = true;
  }

  void run_stage(const scenario::StageSpec& st) {
    const double stable_dt = sim_.estimate_timestep(1.0);
    const bool fresh = !pr_.in_stage;
    if (fresh) start_stage(st);
    if (sc_.timestep > stable_dt && !opt_.quiet)
      std::fprintf(stderr,
                   "claydem: warning: timestep_s = %g s exceeds the stable estimate %g s "
                   "(sqrt(m/k)); expect a blow-up\n",
                   sc_.timestep, stable_dt);
    SanityWatch sanity(sc_.file, pr_.region, stable_dt, st.history_every, st.check_every);
    hist_->set_stage(st.history_every, st.check_every, stable_dt);
    StageLoop loop(sim_, st.name, sc_.file, opt_.quiet);
    std::vector<std::pair<ObserverOrder, StageObserver*>> observers = {
        {ObserverOrder::kCheck, &sanity},
        {ObserverOrder::kRecord, &*hist_},
        {ObserverOrder::kOutput, &*vtk_},
        {ObserverOrder::kControl, &control_}};
    for (auto& p : parts_) observers.emplace_back(p->order(), p.get());
    std::stable_sort(observers.begin(), observers.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [order, o] : observers) loop.observe(*o);
    loop.stop_when(stage_stop_rule(st, pr_.t0));
    loop.budget(st.max_steps, st.max_time, st.stop_unbalanced_ratio > 0.0);
    loop_ = &loop;
    StageRecord rec = fresh ? loop.run() : loop.resume(pr_.step0, pr_.t0, pr_.stage_wall);
    // (a stage resumed mid-way: the analysis saw its start in the earlier part)
    loop_ = nullptr;
    pr_.stage_wall = rec.wall_time_s;
    pr_.total_steps += rec.steps;
    rec.bonds_installed = pr_.bonds;
    stages_.push_back(rec.to_json());
    pr_.in_stage = false;
    vtk_->frame(sim_);
  }

  RunReport run() {
    last_checkpoint_ = Clock::now();
    part_step0_ = sim_.step_count;
    try {
      for (; pr_.stage < sc_.stages.size(); ++pr_.stage) {
        const scenario::StageSpec& st = sc_.stages[pr_.stage];
        run_stage(st);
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
      hist_->close(false);
      io::write_events(sim_, dir_->path("events.csv"));
      for (auto& p : parts_) {
        try {
          p->flush();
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
    hist_->close();
    io::write_events(sim_, dir.path("events.csv"));
    io::write_particles(sim_, dir.path("particles_final.csv"));
    vtk_->frame(sim_);
    vtk_->write_pvds();
    const double wall = pr_.wall_before + seconds_since(t_start_);
    RunFacts facts{sc_, sim_, wall, pr_.total_steps, pr_.parts, resumed_from_, hist_->balance};
    nlohmann::json summary = run_summary(facts, stages_);
    if (vtk_->frames() > 0) {
      summary["vtk_frames"] = vtk_->frames();
      for (const char* f : {"particles.pvd", "contacts.pvd", "walls.pvd"})
        summary["files"].push_back(f);
    }
    RunEnd end{summary, {}};
    for (auto& p : parts_) p->finish(sim_, end);  // (in their order: the report last)
    const std::string& report_text = end.report_text;
    io::write_file_atomic(dir.path("summary.json"), summary.dump(2) + "\n");
    dir.commit();
    if (!stale_partial_.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(stale_partial_, ec);
    }
    if (!opt_.quiet && !report_text.empty()) std::printf("\n%s\n", report_text.c_str());
    RunReport rep;
    rep.wall_seconds = wall;
    rep.steps = pr_.total_steps;
    rep.summary_path = (dir.target() / "summary.json").string();
    rep.summary = summary;
    return rep;
  }

  SignalGuard signals_;  // first: catches signals from the start of the build
  const scenario::Scenario& sc_;
  RunOptions opt_;
  RunPartMaker make_parts_;
  Control control_;
  step::Simulation sim_;
  std::optional<io::OutputDir> dir_;
  std::vector<std::unique_ptr<RunPart>> parts_;
  std::optional<History> hist_;
  std::optional<VtkSeries> vtk_;
  const StageLoop* loop_ = nullptr;  // the running stage's loop
  Progress pr_;
  nlohmann::json stages_ = nlohmann::json::array();
  Clock::time_point t_start_ = Clock::now(), last_checkpoint_;
  std::string resumed_from_;
  std::filesystem::path stale_partial_;
  int64_t part_step0_ = 0;  // step count when this invocation's stepping began
};

}  // namespace

RunReport run_stages(const scenario::Scenario& sc, const RunOptions& opt,
                     const RunPartMaker& parts) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  StageRun run(sc, opt, parts);
  return run.fresh();
}

RunReport resume_stages(const std::string& checkpoint, const RunOptions& opt_in,
                        const ScenarioParser& parse, const RunPartMaker& parts) {
  if (opt_in.threads > 0) omp_set_num_threads(opt_in.threads);
  uint32_t version = 0;
  const std::string payload = io::read_checkpoint(checkpoint, &version);
  Saved saved;  // outlives the run: the StageRun refers to its scenario
  std::unique_ptr<StageRun> run;
  try {
    core::ByteReader r(payload);
    r.tag("claydem-run");
    const SavedScenario text = load_scenario(r, version);
    if (text.text.empty())
      throw RunError(checkpoint +
                     ": its scenario was built in memory (claydem.build_cover in Python) and "
                     "has no scenario text to resume from; run it again from Python");
    saved.scenario = parse(text);
    saved.target = r.str();
    load_progress(r, saved.progress);
    saved.stages_json = r.str();
    saved.history = r.str();
    if (saved.progress.stage > saved.scenario.stages.size())
      throw core::TruncatedError("a stage index beyond the scenario's stages");
    saved.checkpoint_dir = std::filesystem::absolute(checkpoint).parent_path().string();
    RunOptions opt = opt_in;
    if (opt.out_dir.empty()) opt.out_dir = saved.target;
    run = std::make_unique<StageRun>(saved.scenario, opt, parts);
    run->resume(saved, r, checkpoint);
  } catch (const core::TruncatedError& e) {
    throw io::CheckpointError(checkpoint + ": damaged checkpoint: " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw io::CheckpointError(checkpoint + ": damaged checkpoint: " + e.what());
  }
  return run->go();  // outside: errors of the run are not "damaged checkpoint"
}

}  // namespace claydem::run
