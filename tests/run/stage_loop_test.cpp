// The stage loop (run/stage_loop.h) and the run parts of a stage run (run/run_part.h): the
// observers' order and hooks, the typed stop reasons, a part's history columns, summary
// keys and checkpoint state through a run and its resume, and the energy balance's
// reading against its closed form.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "claydem/field/scenario_run.h"
#include "claydem/io/scenario_reader.h"
#include "claydem/run/run_history.h"
#include "claydem/run/stage_loop.h"
#include "claydem/run/stage_run.h"
#include "test_util.h"

namespace claydem {
namespace {

namespace fs = std::filesystem;

// Two discs falling under gravity: something to step.
step::Simulation falling_pair() {
  auto s = test::make_sim(1e7, 1e7, 0.3);
  s.particles.add_disc(0.0, 0.0, 0.01, 2000.0, 0);
  s.particles.add_disc(0.05, 0.0, 0.01, 2000.0, 0);
  s.settings.gravity = {0.0, -9.81};
  s.settings.dt = 1e-5;
  return s;
}

// Records the hooks it sees, in one shared log.
struct Recorder : run::StageObserver {
  Recorder(std::string t, std::vector<std::string>* l) : tag(std::move(t)), log(l) {}
  std::string tag;
  std::vector<std::string>* log;
  int64_t stop_at = -1;  // after this step: end the stage with "enough"
  run::StopReason ended;
  void stage_begins(run::StageView&) override { log->push_back(tag + ":begins"); }
  void before_step(run::StageView& v) override {
    if (v.n < 2) log->push_back(tag + ":before");
  }
  std::string after_step(run::StageView& v) override {
    if (v.n < 2) log->push_back(tag + ":after");
    return v.n == stop_at ? "enough" : "";
  }
  void stage_ends(run::StageView&, const run::StopReason& r) override {
    ended = r;
    log->push_back(tag + ":ends");
  }
};

TEST(StageLoop, ObserversRunInTheOrderAddedAndTheRuleStopsTyped) {
  auto sim = falling_pair();
  std::vector<std::string> log;
  Recorder a("a", &log), b("b", &log);
  run::StageLoop loop(sim, "fall", "test", true);
  loop.observe(a).observe(b).stop_when([](const step::Simulation&, int64_t n) -> run::StopReason {
    if (n >= 5) return run::StopKind::kMaxSteps;
    return {};
  });
  const run::StageRecord rec = loop.run();
  EXPECT_EQ(rec.steps, 5);
  EXPECT_EQ(sim.step_count, 5);
  EXPECT_TRUE(rec.stop == run::StopKind::kMaxSteps);
  EXPECT_EQ(rec.stop.text, "max_steps");
  EXPECT_EQ(rec.to_json()["stop_reason"], "max_steps");
  const std::vector<std::string> first = {"a:begins", "b:begins", "a:before",
                                          "b:before", "a:after",  "b:after"};
  ASSERT_GE(log.size(), first.size());
  EXPECT_EQ(std::vector<std::string>(log.begin(), log.begin() + 6), first);
  EXPECT_EQ(log[log.size() - 2], "a:ends");
  EXPECT_EQ(log.back(), "b:ends");
  EXPECT_TRUE(b.ended == run::StopKind::kMaxSteps);
}

// An observer's reason ends the stage at once: the later observers are not asked, nor the
// stop rule; the reason is the observer's own words.
TEST(StageLoop, AnObserversReasonEndsTheStage) {
  auto sim = falling_pair();
  std::vector<std::string> log;
  Recorder a("a", &log), b("b", &log);
  a.stop_at = 1;
  bool rule_asked = false;
  run::StageLoop loop(sim, "fall", "test", true);
  loop.observe(a).observe(b).stop_when([&](const step::Simulation&, int64_t) {
    rule_asked = true;
    return run::StopReason{};
  });
  const run::StageRecord rec = loop.run();
  EXPECT_EQ(rec.steps, 1);
  EXPECT_TRUE(rec.stop == run::StopKind::kCustom);
  EXPECT_EQ(rec.stop.text, "enough");
  EXPECT_FALSE(rule_asked);
  EXPECT_EQ(std::count(log.begin(), log.end(), "b:after"), 0);
}

// The balance's reading (run_history.h): the error is what the sum K + U + P + dissipated -
// wall work gained over its first value, relative to the energy exchanged.
TEST(History, BalanceAgainstItsClosedForm) {
  run::Balance b;
  step::Energies e{};
  e.kinetic = 2.0;
  e.potential = 10.0;
  b.update(e);  // the reference: 12 J/m
  EXPECT_TRUE(b.have_e0);
  EXPECT_EQ(b.relative_error(), 0.0);
  e.kinetic = 5.0;  // 3 J/m from nothing
  e.potential = 9.0;
  b.update(e);
  EXPECT_DOUBLE_EQ(b.last_error, 2.0);  // 5 + 9 - 12
  EXPECT_GT(b.relative_error(), 0.0);
  e.wall_work = 2.0;  // the walls did that work: balanced again
  b.update(e);
  EXPECT_DOUBLE_EQ(b.last_error, 0.0);
}

// A run part plugged into a stage run: its history columns, its summary key and file, its
// place among the observers, and its state through a checkpoint and a resume.
struct CountingPart : run::RunPart, run::HistoryColumns {
  int64_t steps_seen = 0;
  std::string_view name() const override { return "counter"; }
  run::ObserverOrder order() const override { return run::ObserverOrder::kAnalysis; }
  const run::HistoryColumns* history_columns() const override { return this; }
  std::string after_step(run::StageView&) override {
    ++steps_seen;
    return {};
  }
  void history_header(std::ostream& out) const override { out << ",steps_seen"; }
  void history_row(std::ostream& out, const step::Simulation&) const override {
    out << "," << steps_seen;
  }
  void save_state(core::ByteWriter& w) const override { w.pod(steps_seen); }
  void load_state(core::ByteReader& r, const step::Simulation&, const std::string&,
                  std::string&) override {
    r.pod(steps_seen);
  }
  void finish(const step::Simulation&, run::RunEnd& end) override {
    end.summary["steps_seen"] = steps_seen;
  }
};

scenario::Scenario falling_scenario() {
  return io::read_scenario_text(R"(
[simulation]
seed = 1
[[material]]
name = "m"
density_kg_per_m3 = 2000.0
kn_N_per_m = 1.0e7
ks_N_per_m = 1.0e7
mu = 0.3
[[disc]]
x_m = 0.0
y_m = 0.0
r_m = 0.01
material = "m"
[[wall]]
name = "floor"
type = "line"
point_m = [0.0, -0.02]
normal = [0.0, 1.0]
material = "m"
[[stage]]
name = "fall"
max_steps = 300
history_every = 100
)",
                                "falling.toml", ".", std::nullopt, {});
}

TEST(StageRun, APartsStateColumnsAndKeysGoThroughTheRunAndItsResume) {
  const fs::path root = fs::temp_directory_path() / "claydem_stage_run_part";
  fs::remove_all(root);
  const scenario::Scenario sc = falling_scenario();
  const run::RunPartMaker maker = [](const scenario::Scenario&, const io::OutputDir&) {
    std::vector<std::unique_ptr<run::RunPart>> parts;
    parts.push_back(std::make_unique<CountingPart>());
    return parts;
  };
  run::RunOptions opt;
  opt.quiet = true;
  opt.threads = 1;
  opt.out_dir = (root / "whole").string();
  const run::RunReport whole = run::run_stages(sc, opt, maker);
  EXPECT_EQ(whole.summary["steps_seen"], 300);
  std::ifstream h(root / "whole" / "history.csv");
  std::string header;
  std::getline(h, header);
  EXPECT_NE(header.find(",steps_seen"), std::string::npos) << header;
  // stopped after 120 steps, then resumed: the part's count carries over
  opt.out_dir = (root / "parts").string();
  opt.stop_after = 120;
  EXPECT_THROW(run::run_stages(sc, opt, maker), run::Interrupted);
  opt.stop_after = 0;
  const auto parse = [&](const run::SavedScenario&) { return falling_scenario(); };
  std::string checkpoint;
  for (const auto& e : fs::directory_iterator(root))
    if (e.path().filename().string().find("parts.partial-") == 0)
      checkpoint = (e.path() / "checkpoint.bin").string();
  ASSERT_FALSE(checkpoint.empty());
  const run::RunReport resumed = run::resume_stages(checkpoint, opt, parse, maker);
  EXPECT_EQ(resumed.summary["steps_seen"], 300);
  EXPECT_EQ(resumed.summary["state_hash"], whole.summary["state_hash"]);
  // a run without the part cannot take that checkpoint's state
  opt.stop_after = 120;
  opt.out_dir = (root / "again").string();
  EXPECT_THROW(run::run_stages(sc, opt, maker), run::Interrupted);
  std::string again;
  for (const auto& e : fs::directory_iterator(root))
    if (e.path().filename().string().find("again.partial-") == 0)
      again = (e.path() / "checkpoint.bin").string();
  ASSERT_FALSE(again.empty());
  opt.stop_after = 0;
  try {
    run::resume_stages(again, opt, parse);
    ADD_FAILURE() << "a checkpoint with a part's state resumed without the part";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("run parts"), std::string::npos) << e.what();
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace claydem
