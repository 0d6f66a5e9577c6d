// The virtual laboratory end to end on reduced samples (tests/data/lab/): each lab test
// runs, its controls hold (servo pressure, quasi-static rate, stress measures agree) and
// its figures stay within the bands stated in tests/data/lab/reference.json around the
// stored reference (regenerate it with docs/scripts/lab_reference.py after a deliberate
// change of the physics, and say why in the commit).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include "browser.h"
#include "command_run.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kLab = fs::path(CLAYDEM_SOURCE_DIR) / "tests" / "data" / "lab";

using claydem_test::slurp;
using LabRun = claydem_test::CommandRun;

LabRun run(const fs::path& scenario, int threads, const std::string& tag) {
  return claydem_test::run_claydem(
      "run " + scenario.string() + " --quiet --threads " + std::to_string(threads), "lab_" + tag);
}

const json& reference() {
  static const json ref = json::parse(slurp(kLab / "reference.json"));
  return ref;
}

// Every figure of the reference for `name`: within its band of the stored value.
void expect_reference(const std::string& name, const json& s) {
  const json& ref = reference().at(name);
  for (auto it = ref.begin(); it != ref.end(); ++it) {
    const double value = it.value().at("value"), band = it.value().at("band");
    ASSERT_TRUE(s.contains(it.key())) << name << ": " << it.key() << " missing";
    EXPECT_NEAR(s[it.key()].get<double>(), value, band) << name << ": " << it.key();
  }
}

const json& test_of(const json& s, const std::string& kind, double pressure = -1) {
  for (const auto& t : s["tests"])
    if (t["test"] == kind && (pressure < 0 || t["confining_pressure_kPa"] == pressure)) return t;
  throw std::runtime_error("no test " + kind);
}

TEST(LabSmall, ClaySeriesUnconfinedTensionBiaxial) {
  const LabRun r = run(kLab / "clay_small.toml", 2, "clay");
  ASSERT_EQ(r.status, 0) << r.err;
  const json& s = r.summary;
  for (const char* f :
       {"summary.json", "sample.png", "mohr.png", "biaxial_curves.png", "biaxial_volumetric.png",
        "compression_tension.png", "unconfined/history.csv", "unconfined/stress_strain.png",
        "tension/history.csv", "tension/events.csv", "tension/final.png",
        "biaxial_P50kPa/history.csv", "biaxial_P200kPa/stress_strain.png"})
    EXPECT_TRUE(fs::exists(r.dir / f)) << f;
  claydem_test::expect_report_renders(r.dir);
  claydem_test::expect_plot_redraws(
      r.dir, {"mohr.png", "biaxial_curves.png", "biaxial_volumetric.png", "compression_tension.png",
              "unconfined/stress_strain.png", "tension/stress_strain.png",
              "biaxial_P50kPa/stress_strain.png", "biaxial_P200kPa/stress_strain.png"});
  // the sample: porosity reached, every touching pair bonded
  EXPECT_NEAR(s["sample"]["porosity"].get<double>(), 0.17, 0.003);
  EXPECT_GT(s["sample"]["bonds_installed"].get<int>(), 400);
  for (double P : {50.0, 200.0}) {
    const json& b = test_of(s, "biaxial", P);
    // the servo holds P within 1 % up to the peak
    EXPECT_LT(b["confining_error_max_to_peak"].get<double>(), 0.01) << P;
    EXPECT_NEAR(b["sigma3_at_failure_kPa"].get<double>(), P, 0.01 * P);
    // the interior Love-Weber stress agrees with the platens' within 5 %
    EXPECT_NEAR(b["love_weber_sigma1_at_failure_kPa"].get<double>(),
                b["sigma1_at_failure_kPa"].get<double>(),
                0.05 * b["sigma1_at_failure_kPa"].get<double>());
    EXPECT_LT(b["inertial_number"].get<double>(), 1e-3);
  }
  // confinement strengthens: the deviator at failure grows with P
  EXPECT_GT(test_of(s, "biaxial", 200)["sigma1_at_failure_kPa"].get<double>() - 200.0,
            test_of(s, "biaxial", 50)["sigma1_at_failure_kPa"].get<double>() - 50.0);
  const json& u = test_of(s, "unconfined");
  const json& t = test_of(s, "tension");
  EXPECT_TRUE(u["has_peak"].get<bool>());
  EXPECT_TRUE(t["has_peak"].get<bool>());
  // one elastic sample, two moduli: in tension only the bonded contacts carry load, in
  // compression the pairs that close carry it too, so E_tension <= E_compression, but of
  // the same order
  const double et = t["young_modulus_MPa"], ec = u["young_modulus_MPa"];
  EXPECT_LT(et, 1.05 * ec);
  EXPECT_GT(et, 0.3 * ec);
  // law 2 keeps a bond that reaches its shear limit: every failure is tensile
  for (const auto& x : s["tests"]) EXPECT_EQ(x["broken_bonds_shear"].get<int>(), 0);
  EXPECT_GT(u["broken_bonds_tensile"].get<int>(), 0);
  // compression is stronger than tension
  EXPECT_GT(s["peak_stress_kPa"].get<double>(), 2.0 * s["tensile_strength_kPa"].get<double>());
  expect_reference("clay_small", s);
  fs::remove_all(r.dir);
}

TEST(LabSmall, SandBiaxialSeriesFrictionAngle) {
  const LabRun r = run(kLab / "sand_small.toml", 2, "sand");
  ASSERT_EQ(r.status, 0) << r.err;
  const json& s = r.summary;
  EXPECT_EQ(s["sample"]["bonds_installed"].get<int>(), 0);
  EXPECT_NEAR(s["sample"]["porosity"].get<double>(), 0.2015, 0.003);
  EXPECT_EQ(s["mohr_coulomb_circles"].get<int>(), 3);
  for (double P : {50.0, 100.0, 200.0}) {
    const json& b = test_of(s, "biaxial", P);
    EXPECT_NEAR(b["sigma3_at_failure_kPa"].get<double>(), P, 0.03 * P) << P;
    EXPECT_LT(b["inertial_number"].get<double>(), 1e-3);
    EXPECT_EQ(b["broken_bonds_tensile"].get<int>(), 0);
  }
  // a frictional material: phi between the inter-particle friction angle's neighbourhood
  // and the steep values of dense packings
  EXPECT_GT(s["friction_angle_deg"].get<double>(), 15.0);
  EXPECT_LT(s["friction_angle_deg"].get<double>(), 45.0);
  expect_reference("sand_small", s);
  fs::remove_all(r.dir);
}

// The Brazilian test's tensile strength from its peak force (its bits for 1 and 2 threads:
// tests/golden/state_hashes.csv, lab_clay_small_brazilian).
TEST(LabSmall, BrazilianTensileStrengthFromThePeakForce) {
  const LabRun a = run(kLab / "clay_small_brazilian.toml", 2, "bra2");
  ASSERT_EQ(a.status, 0) << a.err;
  const json& s = a.summary;
  const json& t = test_of(s, "brazilian");
  EXPECT_GT(t["tensile_strength_kPa"].get<double>(), 0.0);
  EXPECT_GT(t["broken_bonds_tensile"].get<int>(), 0);
  EXPECT_EQ(s["tensile_strength_kPa"], s["brazilian_tensile_strength_kPa"]);
  // Rt = 2 F / (pi D)
  EXPECT_NEAR(t["tensile_strength_kPa"].get<double>() * 1e3,
              2.0 * t["peak_force_N_per_m"].get<double>() /
                  (3.141592653589793 * t["diameter_m"].get<double>()),
              1e-9 * t["tensile_strength_kPa"].get<double>() * 1e3);
  expect_reference("clay_small_brazilian", s);
  fs::remove_all(a.dir);
}

// Determinism on every other lab test (unconfined, direct tension, biaxial at two
// pressures): bit for bit the same curves and events for 1 and 2 threads (the final states:
// tests/golden/state_hashes.csv, lab_clay_small), the scenario's order of tests and stages.
TEST(LabSmall, EveryTestSameBitsForOneAndTwoThreads) {
  const LabRun a = run(kLab / "clay_small.toml", 1, "det1");
  const LabRun b = run(kLab / "clay_small.toml", 2, "det2");
  for (const LabRun* r : {&a, &b}) ASSERT_EQ(r->status, 0) << r->err;
  int compared = 0;
  for (const auto& t : a.summary["tests"]) {
    const std::string folder = t["folder"];
    for (const char* f : {"history.csv", "events.csv"}) {
      const std::string ha = slurp(a.dir / folder / f);
      ASSERT_FALSE(ha.empty()) << folder << "/" << f;
      EXPECT_TRUE(ha == slurp(b.dir / folder / f)) << folder << "/" << f << ": 1 vs 2 threads";
      ++compared;
    }
  }
  EXPECT_EQ(compared, 8);  // unconfined, tension, biaxial 50 and 200 kPa
  // With 2 threads the four tests run side by side (one thread each); the summary keeps
  // the scenario's order of tests and of their stages whatever order they ran in.
  EXPECT_EQ(a.summary["tests_side_by_side"], 1);
  EXPECT_EQ(b.summary["tests_side_by_side"], 2);
  ASSERT_EQ(a.summary["tests"].size(), b.summary["tests"].size());
  for (size_t k = 0; k < a.summary["tests"].size(); ++k)
    EXPECT_EQ(a.summary["tests"][k]["folder"], b.summary["tests"][k]["folder"]) << k;
  ASSERT_EQ(a.summary["stages"].size(), b.summary["stages"].size());
  for (size_t k = 0; k < a.summary["stages"].size(); ++k) {
    EXPECT_EQ(a.summary["stages"][k]["name"], b.summary["stages"][k]["name"]) << k;
    EXPECT_EQ(a.summary["stages"][k]["steps"], b.summary["stages"][k]["steps"]) << k;
  }
  EXPECT_EQ(a.summary["steps"], b.summary["steps"]);
  for (const char* k : {"young_modulus_MPa", "tensile_strength_kPa", "peak_stress_kPa",
                        "cohesion_kPa", "friction_angle_deg"})
    EXPECT_EQ(a.summary[k], b.summary[k]) << k;
  for (const LabRun* r : {&a, &b}) fs::remove_all(r->dir);
}

// One test of a series blows up (5 MPa of confinement on the soft reduced clay) while
// the others run beside it: the series stops (the tests beside it are cancelled, the
// ones not started never start) and reports that test's failure, exit status 2.
TEST(LabSmall, ATestThatBlowsUpStopsItsSeriesAndIsTheOneReported) {
  std::string text = slurp(kLab / "clay_small.toml");
  const std::string from = "confining_pressures_kPa = [50, 200]";
  const size_t k = text.find(from);
  ASSERT_NE(k, std::string::npos);
  text.replace(k, from.size(), "confining_pressures_kPa = [50, 5000]");
  const fs::path f =
      fs::temp_directory_path() / ("claydem_lab_blowup_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(f) << text;
  const auto r = claydem_test::run_claydem("run " + f.string() + " --threads 2", "lab_blowup");
  fs::remove(f);
  ASSERT_TRUE(WIFEXITED(r.status));
  EXPECT_EQ(WEXITSTATUS(r.status), 2) << r.err;
  // the 5000 kPa test is named (its folder: biaxial_P5e+03kPa), not the 50 kPa one
  EXPECT_NE(r.err.find("(in stage biaxial_P5e+03kPa: consolidate)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the run blew up"), std::string::npos) << r.err;
  EXPECT_TRUE(r.summary.empty());
  // the 50 kPa test beside it did not run to its end, the tension test never started
  EXPECT_EQ(r.err.find("[biaxial_P50kPa: shear] done"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("[tension: pull] done"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(r.dir)) << "no results folder for a failed run";
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    if (e.path().filename().string().rfind(r.dir.filename().string() + ".partial", 0) == 0)
      fs::remove_all(e.path());
}

// A strain rate too fast for quasi-static loading runs, but with a warning that names
// the inertial number.
TEST(LabSmall, TooFastStrainRateWarnsWithTheInertialNumber) {
  std::string text = slurp(kLab / "clay_small.toml");
  auto replace = [&](const std::string& a, const std::string& b) {
    const size_t k = text.find(a);
    ASSERT_NE(k, std::string::npos) << a;
    text.replace(k, a.size(), b);
  };
  replace("tests = [\"unconfined\", \"tension\", \"biaxial\"]", "tests = [\"tension\"]");
  replace("confining_pressures_kPa = [50, 200]\n", "");
  replace("inertial_number = 5.0e-4", "strain_rate_per_s = 30.0\nmax_tensile_strain = 0.002");
  const fs::path f =
      fs::temp_directory_path() / ("claydem_lab_fast_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(f) << text;
  const LabRun r = run(f, 1, "fast");
  fs::remove(f);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("inertial number"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("quasi-static"), std::string::npos) << r.err;
  ASSERT_FALSE(r.summary["warnings"].empty());
  EXPECT_GT(r.summary["loading"]["inertial_number_at_sigma_ref"].get<double>(), 1e-3);
  fs::remove_all(r.dir);
}

}  // namespace
