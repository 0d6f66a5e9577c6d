// Checkpoints and restarts end to end: a run stopped (--stop-after, SIGINT, SIGTERM) and
// resumed with `claydem run --resume` ends bitwise identical to the run uninterrupted,
// whatever the thread counts; damaged checkpoints are refused with exit status 2.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "command_run.h"

namespace {

namespace fs = std::filesystem;
using claydem_test::run_claydem;
using claydem_test::slurp;

const std::string kBin = CLAYDEM_BINARY;
const std::string kSrc = CLAYDEM_SOURCE_DIR;

// The staging folder "<dir>.partial-<pid>" a stopped run left behind.
fs::path partial_of(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    if (e.path().filename().string().rfind(dir.filename().string() + ".partial-", 0) == 0)
      return e.path();
  return {};
}

// Runs `args` in the background, sends `sig` `delay` seconds after its stage loop has
// started (history.csv exists in its staging folder), returns the exit status.
// The run is signalled `delay` s after `wait_for` appears in its staging folder (polled
// every 0.1 s, for at most 60 s).
int run_and_signal(const std::string& args, const fs::path& out, double delay, const char* sig,
                   std::string& err, const std::string& wait_for = "history.csv") {
  const fs::path errf = out.string() + ".err";
  const std::string cmd =
      "sh -c '" + kBin + " " + args + " --out " + out.string() + " > /dev/null 2> " +
      errf.string() + " & p=$!; k=0; while [ $k -lt 600 ] && ! ls " + out.string() + ".partial-*/" +
      wait_for + " > /dev/null 2>&1; do sleep 0.1; k=$((k+1)); done; sleep " +
      std::to_string(delay) + "; kill -" + sig + " $p; wait $p; exit $?'";
  const int st = std::system(cmd.c_str());
  err = slurp(errf);
  fs::remove(errf);
  return WEXITSTATUS(st);
}

void expect_same_file(const fs::path& a, const fs::path& b) {
  ASSERT_TRUE(fs::exists(a)) << a;
  ASSERT_TRUE(fs::exists(b)) << b;
  EXPECT_TRUE(slurp(a) == slurp(b)) << a << " and " << b << " differ";
}

TEST(Restart, StopAfterMidStageThenResumeWithOtherThreadsIsBitwiseIdentical) {
  const std::string sc = kSrc + "/scenarios/demo.toml";
  const auto full =
      run_claydem("run " + sc + " --quiet --threads 1 --vtk-every 5000", "restart_full");
  ASSERT_EQ(full.status, 0) << full.err;
  // 30000 steps: inside the lift stage, after the first bond failures
  const auto part = run_claydem(
      "run " + sc + " --quiet --threads 1 --stop-after 30000 --vtk-every 5000", "restart_part");
  ASSERT_EQ(WEXITSTATUS(part.status), 0) << part.err;
  EXPECT_NE(part.err.find("--resume"), std::string::npos) << part.err;
  EXPECT_FALSE(fs::exists(part.dir)) << "a stopped run must not present its folder as complete";
  const fs::path staging = partial_of(part.dir);
  ASSERT_FALSE(staging.empty());
  for (const char* f : {"checkpoint.bin", "history.csv", "events.csv"})
    EXPECT_TRUE(fs::exists(staging / f)) << f;
  // a second batch slot: --stop-after counts the steps of this invocation
  const auto slot2 = run_claydem(
      "run --resume " + (staging / "checkpoint.bin").string() + " --quiet --stop-after 5000",
      "restart_part");
  ASSERT_EQ(WEXITSTATUS(slot2.status), 0) << slot2.err;
  EXPECT_NE(slot2.err.find("at step 35000"), std::string::npos) << slot2.err;
  const fs::path staging2 = partial_of(part.dir);
  ASSERT_FALSE(staging2.empty());
  EXPECT_FALSE(fs::exists(staging)) << "the first slot's folder is removed";
  const auto resumed =
      run_claydem("run --resume " + (staging2 / "checkpoint.bin").string() + " --quiet --threads 2",
                  "restart_part");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_FALSE(fs::exists(staging2))
      << "the partial folder is removed once the resumed run committed";
  for (const char* f : {"history.csv", "events.csv", "particles_final.csv", "particles.pvd"})
    expect_same_file(full.dir / f, resumed.dir / f);
  // the ParaView frames, those drawn before the stop (carried over) and after
  size_t frames = 0;
  for (const auto& e : fs::directory_iterator(full.dir / "vtk")) {
    expect_same_file(e.path(), resumed.dir / "vtk" / e.path().filename());
    ++frames;
  }
  EXPECT_GE(frames, 3u * 8u);
  EXPECT_EQ(full.summary["state_hash"], resumed.summary["state_hash"]);
  EXPECT_EQ(full.summary["steps"], resumed.summary["steps"]);
  EXPECT_GT(full.summary["broken_bonds_tensile"].get<int>(), 0);
  EXPECT_EQ(resumed.summary["run_parts"], 3);
  EXPECT_EQ(full.summary["energies_J"], resumed.summary["energies_J"]);

  // A completed run's final checkpoint resumes to the same results (nothing left to run).
  const auto again = run_claydem(
      "run --resume " + (full.dir / "checkpoint.bin").string() + " --quiet", "restart_again");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.summary["state_hash"], full.summary["state_hash"]);
  expect_same_file(full.dir / "history.csv", again.dir / "history.csv");
  for (const auto* r : {&full, &part, &resumed, &again}) fs::remove_all(r->dir);
}

// --set overrides travel in the checkpoint: a run with two overrides, stopped mid-lift and
// resumed, ends bitwise as a file with the two changes made by hand, run in one go; the
// summary lists the overrides, and --resume takes none of its own.
TEST(Restart, SetOverridesAreCarriedThroughACheckpoint) {
  const std::string sc = kSrc + "/scenarios/demo.toml";
  std::string text = slurp(sc);
  const std::string from = "timestep_safety = 0.2", to = "timestep_safety = 0.3";
  const std::string from2 = "max_time_s = 1.0", to2 = "max_time_s = 0.5";
  ASSERT_EQ(text.find(from), text.rfind(from));
  ASSERT_NE(text.find(from), std::string::npos);
  ASSERT_EQ(text.find(from2), text.rfind(from2));
  ASSERT_NE(text.find(from2), std::string::npos);
  text.replace(text.find(from), from.size(), to);
  text.replace(text.find(from2), from2.size(), to2);
  const fs::path edited =
      fs::temp_directory_path() / ("claydem_set_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(edited) << text;
  const auto ref = run_claydem("run " + edited.string() + " --quiet --threads 1", "set_ref");
  ASSERT_EQ(ref.status, 0) << ref.err;
  const std::string sets = " --set simulation.timestep_safety=0.3 --set stage.lift.max_time_s=0.5";
  const auto part =
      run_claydem("run " + sc + sets + " --quiet --threads 2 --stop-after 12000", "set_part");
  ASSERT_EQ(WEXITSTATUS(part.status), 0) << part.err;
  const fs::path staging = partial_of(part.dir);
  ASSERT_FALSE(staging.empty());
  const std::string ck = (staging / "checkpoint.bin").string();
  const auto refused =
      run_claydem("run --resume " + ck + " --set simulation.seed=2 --quiet", "set_refused");
  EXPECT_NE(WEXITSTATUS(refused.status), 0);
  const auto resumed = run_claydem("run --resume " + ck + " --quiet --threads 1", "set_part");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  for (const char* f : {"history.csv", "events.csv", "particles_final.csv"})
    expect_same_file(ref.dir / f, resumed.dir / f);
  EXPECT_EQ(ref.summary.at("state_hash"), resumed.summary.at("state_hash"));
  EXPECT_EQ(resumed.summary.at("overrides"),
            nlohmann::json({"simulation.timestep_safety=0.3", "stage.lift.max_time_s=0.5"}));
  EXPECT_TRUE(ref.summary.at("overrides").empty());
  fs::remove(edited);
  fs::remove_all(ref.dir);
  fs::remove_all(resumed.dir);
}

TEST(Restart, SigintWritesACheckpointAndTheResumedCapCoverMatches) {
  const std::string sc = kSrc + "/scenarios/cap_cover_small.toml";
  const auto full = run_claydem("run " + sc + " --quiet --threads 2", "restart_cc_full");
  ASSERT_EQ(full.status, 0) << full.err;
  const fs::path out =
      fs::temp_directory_path() / ("claydem_restart_cc_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::string err;
  // Signalled once the lift's second frame is drawn (2 of its 8 cm): mid-lift, with frames
  // to carry over, and not at a fixed delay, which a fast machine outran (the reduced model
  // takes about 7 s on one thread, 2.7 s of it after history.csv appears).
  const int st = run_and_signal("run " + sc + " --quiet --threads 1", out, 0.0, "INT", err,
                                "frames/frame_002.png");
  ASSERT_EQ(st, 130) << err;
  EXPECT_NE(err.find("interrupted by SIGINT"), std::string::npos) << err;
  const fs::path staging = partial_of(out);
  ASSERT_FALSE(staging.empty());
  EXPECT_FALSE(fs::exists(staging / "summary.json"));
  // the history so far ends with a whole line
  const std::string h = slurp(staging / "history.csv");
  ASSERT_FALSE(h.empty());
  EXPECT_EQ(h.back(), '\n');
  const auto resumed =
      run_claydem("run --resume " + (staging / "checkpoint.bin").string() + " --quiet --threads 2",
                  "restart_cc");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  for (const char* f : {"history.csv", "events.csv", "cracks.csv", "particles_final.csv"})
    expect_same_file(full.dir / f, resumed.dir / f);
  for (const char* k : {"state_hash", "first_crack_displacement_m", "final_load_kPa",
                        "max_load_kPa", "crack_depth_ratio", "broken_bonds_tensile",
                        "equivalent_conductivity_final_m_per_s", "tightness_lost_displacement_m"})
    EXPECT_EQ(full.summary[k], resumed.summary[k]) << k;
  // the frames drawn before the interruption were carried over
  auto frames = [](const fs::path& d) {
    size_t n = 0;
    for (const auto& e : fs::directory_iterator(d / "frames")) n += e.path().extension() == ".png";
    return n;
  };
  EXPECT_GT(frames(full.dir), 2u);
  EXPECT_EQ(frames(full.dir), frames(resumed.dir));
  fs::remove_all(full.dir);
  fs::remove_all(resumed.dir);
}

// The water at the seepage's pressure ([water] pressure = "seepage") carries its flow
// model's reference through a checkpoint: stopped mid-movement once the water pushes on the
// cracks, resumed on other threads, the run ends bitwise as the one uninterrupted.
TEST(Restart, TheSeepagesWaterLoadingResumesBitwise) {
  const std::string file = kSrc + "/scenarios/cover_plate_small.toml";
  const std::string sets =
      " --set water.head_m=0.3 --set water.load_cracks=true"
      " --set water.pressure='\"seepage\"' --set cap_cover.frame_every_m=0";
  const std::string sc = file + sets;
  const auto full = run_claydem("run " + sc + " --quiet --threads 2", "restart_seep_full");
  ASSERT_EQ(full.status, 0) << full.err;
  ASSERT_GT(full.summary.at("water_work_J").get<double>(), 0.0);
  // the water's summary keys are those `claydem keys --summary` lists
  claydem_test::expect_summary_keys_listed(full.summary, file, sets);
  // about two thirds of the way: the water has been pushing since about a third
  const auto part =
      run_claydem("run " + sc + " --quiet --threads 1 --stop-after 150000", "restart_seep");
  ASSERT_EQ(WEXITSTATUS(part.status), 0) << part.err;
  const fs::path staging = partial_of(part.dir);
  ASSERT_FALSE(staging.empty());
  const auto resumed =
      run_claydem("run --resume " + (staging / "checkpoint.bin").string() + " --quiet --threads 2",
                  "restart_seep");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  for (const char* f : {"history.csv", "events.csv"})
    expect_same_file(full.dir / f, resumed.dir / f);
  for (const char* k : {"state_hash", "water_work_J", "water_wet_faces_max",
                        "water_wet_depth_ratio_max", "water_force_max_N_per_m"})
    EXPECT_EQ(full.summary[k], resumed.summary[k]) << k;
  fs::remove_all(full.dir);
  fs::remove_all(resumed.dir);
}

TEST(Restart, SigtermStopsWithExitStatus143AndACheckpoint) {
  const std::string sc = kSrc + "/scenarios/cap_cover_small.toml";
  const fs::path out =
      fs::temp_directory_path() / ("claydem_restart_term_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::string err;
  ASSERT_EQ(run_and_signal("run " + sc + " --quiet", out, 0.5, "TERM", err), 143) << err;
  EXPECT_NE(err.find("SIGTERM"), std::string::npos) << err;
  const fs::path staging = partial_of(out);
  ASSERT_FALSE(staging.empty());
  EXPECT_TRUE(fs::exists(staging / "checkpoint.bin"));
  fs::remove_all(staging);
}

TEST(Restart, DamagedCheckpointsAreRefusedWithExitStatus2) {
  const std::string sc = kSrc + "/scenarios/demo.toml";
  const auto full = run_claydem("run " + sc + " --quiet", "restart_dmg");
  ASSERT_EQ(full.status, 0) << full.err;
  const std::string good = slurp(full.dir / "checkpoint.bin");
  const fs::path bad = full.dir.string() + "_bad.bin";
  struct Case {
    std::string bytes;
    const char* expect;
  };
  std::string flipped = good;
  flipped[good.size() / 2] ^= 1;
  for (const Case& c :
       {Case{good.substr(0, good.size() / 2), "truncated"}, Case{flipped, "corrupted"},
        Case{"[simulation]\n", "not a claydem checkpoint"}}) {
    std::ofstream(bad, std::ios::binary) << c.bytes;
    const auto r = run_claydem("run --resume " + bad.string() + " --quiet", "restart_dmg_run");
    EXPECT_EQ(WEXITSTATUS(r.status), 2) << c.expect;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(bad.filename().string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(r.dir)) << "nothing written for a refused checkpoint";
  }
  const auto both = run_claydem("run " + sc + " --resume " + (full.dir / "checkpoint.bin").string(),
                                "restart_dmg_both");
  EXPECT_EQ(WEXITSTATUS(both.status), 2);
  EXPECT_NE(both.err.find("not both"), std::string::npos) << both.err;
  fs::remove(bad);
  fs::remove_all(full.dir);
}

}  // namespace
