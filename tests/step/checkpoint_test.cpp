// Checkpoints: the model state saved and loaded continues bitwise identically (bonds
// breaking, clusters, moving and servo walls, viscous damping), and the file container
// refuses truncated, corrupted, foreign and other-version files with a clear message.
#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "claydem/core/bytes.h"
#include "claydem/generate/lattice.h"
#include "claydem/io/checkpoint.h"
#include "test_util.h"

namespace claydem {
namespace {

// A bonded block on a floor, pushed by a wall moving in from the side, with a few
// two-disc clusters dropped on it: every part of the state is exercised.
step::Simulation busy_model() {
  auto s = test::make_sim(1e7, 1e7, 0.3);
  s.laws[0].rule = contact::BondRule::kLaw2;
  s.laws[0].an = 3e4;
  s.laws[0].as = 1e5;
  s.laws[0].beta = 0.05;
  s.settings.gravity = {0.0, -9.81};
  s.settings.local_damping = 0.2;
  const double r = 0.005;
  for (const auto& d : generate::hex_block({0.0, 0.0}, 30, 12, r, 0.1, 4))
    s.particles.add_disc(d.centre.x, d.centre.y, d.r, 2000.0, 0);
  for (int k = 0; k < 6; ++k) {
    const double x = 0.03 + 0.04 * k, y = 0.15;
    s.add_cluster({{{x, y}, r}, {{x + 1.6 * r, y}, 0.9 * r}}, 2000.0, 0);
  }
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.2);
  for (size_t k = 0; k < s.particles.size(); ++k)
    if (s.particles.body[k] < 0) s.particles.vx[k] = g(rng);
  s.walls.push_back(test::line_wall({0, 0}, {0, 1}));
  core::Wall push = test::line_wall({-0.002, 0}, {1, 0});
  push.velocity = {0.5, 0.0};
  s.walls.push_back(push);
  core::Wall lid = test::line_wall({0, 0.3}, {0, -1});
  lid.control = core::WallControl::kServo;
  lid.servo_target_N = 50.0;
  lid.servo_max_speed = 0.5;
  s.walls.push_back(lid);
  s.settings.skin = 0.2 * r;
  s.settings.dt = s.estimate_timestep(0.2);
  s.install_bonds(0, 0, 0.1 * r);
  return s;
}

std::string saved(const step::Simulation& s) {
  core::ByteWriter w;
  s.save_state(w);
  return w.take();
}

TEST(Checkpoint, LoadedStateContinuesBitwiseIdentically) {
  auto a = busy_model();
  a.run(1500);
  const std::string bytes = saved(a);
  step::Simulation b;  // a fresh one, loaded from the bytes only
  core::ByteReader r(bytes);
  b.load_state(r);
  EXPECT_TRUE(r.done());
  EXPECT_EQ(a.state_hash(), b.state_hash());
  a.run(2500);
  b.run(2500);
  EXPECT_GT(a.broken_tensile + a.broken_shear, 0);  // bonds broke after the checkpoint
  EXPECT_GT(a.rebuilds, 2);
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_EQ(saved(a), saved(b));  // every saved bit, energies and walls included
  EXPECT_EQ(a.events.size(), b.events.size());
  const auto ea = a.energies(), eb = b.energies();
  EXPECT_EQ(ea.damping, eb.damping);
  EXPECT_EQ(ea.wall_work, eb.wall_work);
  EXPECT_EQ(a.walls[2].p0.y, b.walls[2].p0.y);  // the servo wall moved the same way
}

TEST(Checkpoint, ResumeWithAnotherThreadCountIsIdentical) {
  omp_set_num_threads(1);
  auto a = busy_model();
  a.run(1000);
  const std::string bytes = saved(a);
  a.run(1000);
  omp_set_num_threads(2);
  step::Simulation b;
  core::ByteReader r(bytes);
  b.load_state(r);
  b.run(1000);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(a.state_hash(), b.state_hash());
}

TEST(Checkpoint, EveryTruncationOfTheStateIsRefused) {
  auto a = busy_model();
  a.run(200);
  const std::string bytes = saved(a);
  // Every prefix ends inside a record: the reader throws, never reads past the end.
  for (size_t cut : {size_t{0}, size_t{5}, size_t{100}, bytes.size() / 3, bytes.size() / 2,
                     bytes.size() - 9, bytes.size() - 1}) {
    step::Simulation b;
    core::ByteReader r(bytes.data(), cut);
    EXPECT_THROW(b.load_state(r), core::TruncatedError) << "cut at " << cut;
  }
}

class CheckpointFile : public ::testing::Test {
 protected:
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("claydem_ckpt_" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string path(const char* name) const { return (dir / name).string(); }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static void spit(const std::string& p, const std::string& s) {
    std::ofstream(p, std::ios::binary) << s;
  }
  // The message of the CheckpointError that reading `p` throws ("" if none).
  static std::string refusal(const std::string& p) {
    try {
      io::read_checkpoint(p);
    } catch (const io::CheckpointError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(CheckpointFile, RoundTripAndRefusals) {
  const std::string payload = saved(busy_model());
  io::write_checkpoint(path("good.bin"), payload);
  EXPECT_FALSE(std::filesystem::exists(path("good.bin") + ".tmp"));
  EXPECT_EQ(io::read_checkpoint(path("good.bin")), payload);
  const std::string file = slurp(path("good.bin"));

  spit(path("truncated.bin"), file.substr(0, file.size() - 1000));
  {
    const std::string m = refusal(path("truncated.bin"));
    EXPECT_NE(m.find("truncated"), std::string::npos) << m;
    EXPECT_NE(m.find("truncated.bin"), std::string::npos) << m;
  }
  spit(path("header_only.bin"), file.substr(0, 30));
  EXPECT_NE(refusal(path("header_only.bin")).find("truncated"), std::string::npos);

  std::string flipped = file;
  flipped[flipped.size() / 2] ^= 0x10;
  spit(path("flipped.bin"), flipped);
  EXPECT_NE(refusal(path("flipped.bin")).find("corrupted"), std::string::npos);

  // every version from the oldest read is accepted and reported; older and newer are not
  for (uint32_t v = io::kCheckpointOldestVersion; v <= io::kCheckpointVersion; ++v) {
    std::string older = file;
    older[20] = static_cast<char>(v);
    spit(path("older.bin"), older);
    uint32_t got = 0;
    EXPECT_EQ(io::read_checkpoint(path("older.bin"), &got), payload);
    EXPECT_EQ(got, v);
  }
  std::string oldest = file;
  oldest[20] = static_cast<char>(io::kCheckpointOldestVersion - 1);
  spit(path("too_old.bin"), oldest);
  EXPECT_NE(refusal(path("too_old.bin")).find("reads versions"), std::string::npos);

  std::string version = file;
  version[20] = static_cast<char>(io::kCheckpointVersion + 1);
  spit(path("version.bin"), version);
  const std::string mv = refusal(path("version.bin"));
  EXPECT_NE(mv.find("version " + std::to_string(io::kCheckpointVersion + 1)), std::string::npos)
      << mv;

  spit(path("scenario.bin"), "[simulation]\nseed = 1\n");
  EXPECT_NE(refusal(path("scenario.bin")).find("not a claydem checkpoint"), std::string::npos);
  spit(path("empty.bin"), "");
  EXPECT_NE(refusal(path("empty.bin")).find("not a claydem checkpoint"), std::string::npos);
  EXPECT_NE(refusal(path("missing.bin")).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace claydem
