// Scenario reader to simulation: stiffness conventions, pair overrides, defaults.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "claydem/io/nearest_name.h"
#include "claydem/io/scenario_reader.h"
#include "claydem/run/build.h"

namespace claydem {
namespace {

const char* kBase = R"(
[[material]]
name = "a"
density_kg_per_m3 = 2000.0
kn_N_per_m = 2.0e7
ks_N_per_m = 1.0e7
mu = 0.4
[[material]]
name = "b"
density_kg_per_m3 = 2000.0
kn_N_per_m = 6.0e7
ks_N_per_m = 3.0e7
mu = 0.2
[[disc]]
x_m = 0.0
y_m = 0.0
r_m = 0.01
material = "a"
[[stage]]
name = "s"
max_steps = 1
[simulation]
gravity_m_per_s2 = [0.0, 0.0]  # no wall holds the discs: no gravity either
)";

// --set KEY=VALUE: applied to the parsed file before it is checked, so an override is
// held to the file's own rules, and its messages name the argument, not a line.
std::string override_error(const std::vector<std::string>& sets) {
  try {
    io::read_scenario_text(kBase, "t.toml", ".", std::nullopt, sets);
  } catch (const scenario::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Reader, OverridesReplaceAddAndPickEntriesByNameOrIndex) {
  const auto sc = io::read_scenario_text(
      kBase, "t.toml", ".", std::nullopt,
      {"simulation.timestep_safety=0.35", "material.b.mu=0.3", "material.0.kn_N_per_m=3e7",
       "stage.s.max_steps=7", "title=\"renamed\""});
  EXPECT_EQ(sc.timestep_safety, 0.35);  // added: the file has no timestep_safety
  EXPECT_EQ(sc.materials[1].mu, 0.3);
  EXPECT_EQ(sc.materials[0].kn, 3e7);
  EXPECT_EQ(sc.stages[0].max_steps, 7);
  // a varied scenario says what it is: the title names the keys the command line changed
  EXPECT_EQ(sc.title,
            "renamed (with simulation.timestep_safety=0.35, material.b.mu=0.3, "
            "material.0.kn_N_per_m=3e7, stage.s.max_steps=7)");
  EXPECT_EQ(sc.overrides.size(), 5u);
  // the last of two overrides of one key wins; a missing table is made
  const std::string base = kBase, no_sim = base.substr(0, base.find("[simulation]"));
  ASSERT_EQ(no_sim.find("simulation"), std::string::npos);
  const auto sc2 = io::read_scenario_text(
      no_sim, "u.toml", ".", std::nullopt,
      {"simulation.seed=5", "simulation.seed=9", "simulation.gravity_m_per_s2=[0.0, 0.0]"});
  EXPECT_EQ(sc2.seed, 9u);
  // the text a checkpoint carries is the file's, the overrides apart
  EXPECT_EQ(sc2.source_text, no_sim);
}

TEST(Reader, BadOverridesNameTheArgumentTheKeyAndTheRange) {
  const struct {
    const char* set;
    std::vector<const char*> says;
  } cases[] = {
      {"simulation.timestep_safety=2",
       {"t.toml: --set simulation.timestep_safety=2: key 'simulation.timestep_safety' = 2",
        "allowed (0, 1]"}},
      {"simulation.timestep_safty=0.3",
       {"unknown key 'simulation.timestep_safty'", "--set simulation.timestep_safty=0.3",
        "(did you mean 'timestep_safety'?)"}},
      {"material.c.mu=0.1", {"no [[material]] entry 'c' (entries: a, b)"}},
      {"material.5.mu=0.1", {"no [[material]] entry '5'"}},
      {"material.a.kn_N_per_m=-1", {"key 'material[0].kn_N_per_m' = -1: out of range"}},
      {"title=plain", {"is not a TOML value", "a string needs quotes"}},
      {"simulation=1", {"'simulation' is a section, not a value"}},
      {"material.mu=0.1", {"name one entry"}},
      {"simulation.gravity_m_per_s2.x=1",
       {"'simulation.gravity_m_per_s2' is a value, not a table"}},
      // a table made by an override, then found wanting: the message says so (no line)
      {"simulation.seed.x=1", {"t.toml: (made by a --set override): key 'simulation.seed'"}},
      {"no_equals_sign", {"expected KEY=VALUE"}},
      {"simulation..seed=1", {"empty part"}},
  };
  for (const auto& c : cases) {
    const std::string e = override_error({c.set});
    for (const char* say : c.says) EXPECT_NE(e.find(say), std::string::npos) << c.set << ": " << e;
  }
}

TEST(Reader, DefaultPairLawIsSeriesStiffnessAndSmallerFriction) {
  const auto sc = io::read_scenario_text(kBase, "t.toml");
  const auto sim = run::build_simulation(sc);
  EXPECT_DOUBLE_EQ(sim.law(0, 0).kn, 1.0e7);  // 2e7 in series with 2e7
  EXPECT_DOUBLE_EQ(sim.law(0, 1).kn, 2.0e7 * 6.0e7 / 8.0e7);
  EXPECT_DOUBLE_EQ(sim.law(1, 0).ks, 1.0e7 * 3.0e7 / 4.0e7);
  EXPECT_DOUBLE_EQ(sim.law(0, 1).mu, 0.2);
  EXPECT_EQ(sim.law(0, 0).rule, contact::BondRule::kNone);
  EXPECT_DOUBLE_EQ(sim.settings.skin, 0.005);  // half the smallest radius
}

TEST(Reader, ContactStiffnessGivenDirectlyAndBondRule) {
  const std::string text = std::string(kBase) + R"(
[[pair]]
materials = ["b", "a"]
stiffness = "contact"
kn_N_per_m = 5.0e6
ks_N_per_m = 2.0e6
mu = 0.3
bond_rule = "law3"
an_N_per_m = 1.0e5
as_N_per_m = 4.0e5
damping_ratio = 0.1
)";
  const auto sim = run::build_simulation(io::read_scenario_text(text, "t.toml"));
  for (const auto& L : {sim.law(0, 1), sim.law(1, 0)}) {
    EXPECT_DOUBLE_EQ(L.kn, 5.0e6);
    EXPECT_DOUBLE_EQ(L.ks, 2.0e6);
    EXPECT_DOUBLE_EQ(L.mu, 0.3);
    EXPECT_EQ(L.rule, contact::BondRule::kLaw3);
    EXPECT_DOUBLE_EQ(L.an, 1.0e5);
    EXPECT_DOUBLE_EQ(L.as, 4.0e5);
    EXPECT_DOUBLE_EQ(L.beta, 0.1);
  }
  EXPECT_DOUBLE_EQ(sim.law(0, 0).kn, 1.0e7);  // untouched
}

TEST(Reader, ExtendedPairTermsReachTheLaw) {
  const std::string text = std::string(kBase) + R"(
[[pair]]
materials = ["a", "a"]
bond_rule = "law2"
an_N_per_m = 1.0e5
rolling_friction = 0.4
rolling_stiffness = 3.0
rolling_contacts = "unbonded"
bond_range = 0.5
bond_model = "flat_joint"
flat_joint_elements = 6
flat_joint_radius = 1.5
bond_diameter = "sample"
)";
  const auto sim = run::build_simulation(io::read_scenario_text(text, "t.toml"));
  const auto& L = sim.law(0, 0);
  EXPECT_DOUBLE_EQ(L.rolling.friction, 0.4);
  EXPECT_DOUBLE_EQ(L.rolling.stiffness, 3.0);
  EXPECT_EQ(L.rolling.contacts, contact::RollingOn::kUnbonded);
  EXPECT_DOUBLE_EQ(L.bond_range.factor, 0.5);
  EXPECT_EQ(L.flat_joint.elements, 6);
  EXPECT_DOUBLE_EQ(L.flat_joint.radius, 1.5);
  EXPECT_TRUE(L.bond_diameter.sample);
  EXPECT_TRUE(L.extended());
  EXPECT_FALSE(sim.law(0, 1).extended());  // the other pairs keep the paper's law
}

// Each extended key out of its range, or without what it needs: the line, the key, the
// value and what is allowed.
TEST(Reader, BadExtendedPairTermsNameTheLineKeyValueAndRange) {
  struct Case {
    const char* keys;
    std::vector<const char*> says;
  };
  const std::vector<Case> cases = {
      {"bond_rule = \"law2\"\nrolling_friction = -0.1",
       {"t.toml:", "pair[0].rolling_friction", "-0.1", "[0, 10]"}},
      {"bond_rule = \"law2\"\nrolling_friction = 11",
       {"pair[0].rolling_friction", "11", "[0, 10]"}},
      {"rolling_stiffness = 2.0", {"pair[0].rolling_stiffness", "only with rolling_friction > 0"}},
      {"rolling_friction = 0.1\nrolling_contacts = \"some\"",
       {"pair[0].rolling_contacts", "\"all\", \"unbonded\""}},
      {"bond_range = 0.5", {"t.toml:26", "pair[0].bond_range", "0.5", "needs a bond_rule"}},
      {"bond_rule = \"pfc\"\nbond_range = 6", {"pair[0].bond_range", "6", "[0, 5]"}},
      {"bond_rule = \"pfc\"\nbond_model = \"beam\"",
       {"pair[0].bond_model", "\"point\", \"flat_joint\""}},
      {"bond_model = \"flat_joint\"", {"pair[0].bond_model", "needs a bond_rule"}},
      {"bond_rule = \"pfc\"\nbond_model = \"flat_joint\"\nflat_joint_elements = 17",
       {"pair[0].flat_joint_elements", "17", "[1, 16]"}},
      {"bond_rule = \"pfc\"\nbond_model = \"flat_joint\"\nflat_joint_radius = 0",
       {"pair[0].flat_joint_radius", "(0, 2]"}},
      {"bond_rule = \"pfc\"\nflat_joint_elements = 4",
       {"pair[0].flat_joint_elements", "only with bond_model"}},
      {"bond_rule = \"pfc\"\nbond_diameter = \"mean\"",
       {"pair[0].bond_diameter", "\"pair\", \"sample\""}},
  };
  for (const auto& c : cases) {
    const std::string text =
        std::string(kBase) + "[[pair]]\nmaterials = [\"a\", \"a\"]\n" + c.keys + "\n";
    std::string e;
    try {
      io::read_scenario_text(text, "t.toml");
    } catch (const scenario::InputError& err) {
      e = err.what();
    }
    ASSERT_FALSE(e.empty()) << c.keys;
    for (const char* say : c.says) EXPECT_NE(e.find(say), std::string::npos) << c.keys << ": " << e;
  }
}

TEST(Reader, ClusterMassIsTheUnionOfItsDiscs) {
  const std::string text = std::string(kBase) + R"(
[[cluster]]
material = "b"
discs = [[1.0, 0.0, 0.01], [1.019, 0.0, 0.009]]
)";
  const auto sim = run::build_simulation(io::read_scenario_text(text, "t.toml"));
  ASSERT_EQ(sim.clusters.size(), 1u);
  const double A = 3.14159265358979 * (1e-4 + 0.81e-4);
  EXPECT_NEAR(sim.clusters.mass[0] / (2000.0 * A), 1.0, 1e-9);  // touching: no overlap
  EXPECT_EQ(sim.particles.size(), 3u);
}

// A misspelt key: the nearest known keys by edit distance ("did you mean"), and a required
// key missing beside a misspelling of it (another unit) names the misspelling.
TEST(Reader, MisspeltKeysGetTheNearestKnownOnes) {
  EXPECT_EQ(io::edit_distance("density_g_per_cm3", "density_kg_per_m3"), 2u);
  EXPECT_EQ(io::edit_distance("", "abc"), 3u);
  EXPECT_EQ(io::edit_distance("kitten", "sitting"), 3u);  // the textbook pair
  const std::vector<std::string> keys = {"density_kg_per_m3", "kn_N_per_m", "ks_N_per_m", "mu"};
  EXPECT_EQ(io::nearest_names("kn_N_per_mm", keys),
            (std::vector<std::string>{"kn_N_per_m", "ks_N_per_m"}));
  EXPECT_TRUE(io::nearest_names("friction", keys).empty());
  EXPECT_EQ(io::quoted_choices({"a", "b", "c"}), "'a', 'b' or 'c'");
  std::string base = kBase;
  const size_t at = base.find("density_kg_per_m3");
  ASSERT_NE(at, std::string::npos);
  base.replace(at, std::string("density_kg_per_m3").size(), "density_g_per_cm3");
  std::string e;
  try {
    io::read_scenario_text(base, "t.toml", ".", std::nullopt, {});
  } catch (const scenario::InputError& err) {
    e = err.what();
  }
  EXPECT_NE(e.find("missing required key 'material[0].density_kg_per_m3'"), std::string::npos) << e;
  EXPECT_NE(e.find("the table has 'density_g_per_cm3', which is not a key: did you mean "
                   "'density_kg_per_m3'?"),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace claydem
