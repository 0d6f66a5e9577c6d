// The materials' and pair laws' declared keys (scenario/law_keys.h, contact/terms/) read
// and written from one declaration: a scenario's [[material]] and [[pair]] blocks written by
// io/law_toml.h read back as the same values, bit for bit, for every law the reader
// accepts; the key table shows each declared key with its declared range.
#include <gtest/gtest.h>

#include <string>

#include "claydem/contact/term_params.h"
#include "claydem/io/keys.h"
#include "claydem/io/law_toml.h"
#include "claydem/io/scenario_reader.h"
#include "claydem/scenario/law_keys.h"

namespace claydem {
namespace {

const char* kScenario = R"(
[[material]]
name = "clay"
density_kg_per_m3 = 1870.5
kn_N_per_m = 3.3e8
ks_N_per_m = 1.1e8
mu = 0.53
[[material]]
name = "sand"
density_kg_per_m3 = 2650.0
kn_N_per_m = 1.0e8
ks_N_per_m = 0.0
mu = 0.3
[[material]]
name = "steel"
density_kg_per_m3 = 7800.0
kn_N_per_m = 1.0e9
ks_N_per_m = 1.0e9
mu = 0.1
[[pair]]
materials = ["clay", "clay"]
bond_rule = "law2"
an_N_per_m = 1.23456789e5
as_N_per_m = 2.0e5
mu = 0.61
damping_ratio = 0.05
rolling_friction = 0.21
rolling_stiffness = 2.5
rolling_contacts = "unbonded"
bond_model = "flat_joint"
flat_joint_elements = 6
flat_joint_radius = 0.8
bond_diameter = "sample"
[[pair]]
materials = ["sand", "steel"]
stiffness = "contact"
kn_N_per_m = 4.0e8
ks_N_per_m = 1.0e8
[[pair]]
materials = ["clay", "sand"]
[[disc]]
x_m = 0.0
y_m = 0.0
r_m = 0.01
material = "clay"
[[stage]]
name = "s"
max_steps = 1
[simulation]
gravity_m_per_s2 = [0.0, 0.0]
)";

const char* kTail = R"(
[[disc]]
x_m = 0.0
y_m = 0.0
r_m = 0.01
material = "clay"
[[stage]]
name = "s"
max_steps = 1
[simulation]
gravity_m_per_s2 = [0.0, 0.0]
)";

TEST(LawToml, EveryDeclaredKeyReadsBackAsTheSameValue) {
  const scenario::Scenario a = io::read_scenario_text(kScenario, "law.toml");
  std::string text;
  for (const auto& m : a.materials) text += io::material_toml(m);
  for (const auto& p : a.pairs) text += io::pair_toml(a, p);
  const scenario::Scenario b = io::read_scenario_text(text + kTail, "written.toml");
  ASSERT_EQ(b.materials.size(), a.materials.size());
  ASSERT_EQ(b.pairs.size(), 3u);
  int compared = 0;
  for (size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(b.materials[i].name, a.materials[i].name);
    for (const auto& k : scenario::material_keys()) {
      EXPECT_EQ(k.get(b.materials[i]), k.get(a.materials[i])) << k.key;
      ++compared;
    }
  }
  for (size_t i = 0; i < a.pairs.size(); ++i) {
    const auto &pa = a.pairs[i], &pb = b.pairs[i];
    EXPECT_EQ(pb.a, pa.a);
    EXPECT_EQ(pb.b, pa.b);
    for (const auto& k : scenario::pair_law_keys()) {
      EXPECT_EQ(k.held_by(pb), k.held_by(pa)) << k.key << " of pair " << i;
      EXPECT_EQ(k.get(pb), k.get(pa)) << k.key << " of pair " << i;
      ++compared;
    }
    contact::for_each_term_param(pa.terms, [&](const auto&, const auto& p) {
      EXPECT_EQ(contact::term_param(pb.terms, p.key), contact::term_param(pa.terms, p.key))
          << p.key << " of pair " << i;
      ++compared;
    });
  }
  EXPECT_GT(compared, 30);
  // the values the file gave, so that the round trip is not of defaults
  EXPECT_EQ(b.pairs[0].rule, contact::BondRule::kLaw2);
  EXPECT_EQ(b.pairs[0].an, 1.23456789e5);
  ASSERT_TRUE(b.pairs[0].mu.has_value());
  EXPECT_EQ(*b.pairs[0].mu, 0.61);
  EXPECT_TRUE(b.pairs[1].contact_stiffness);
  EXPECT_EQ(b.pairs[1].kn, 4.0e8);
  EXPECT_FALSE(b.pairs[2].mu.has_value()) << "an unset pair mu stays the materials' smaller";
  EXPECT_EQ(contact::term_param(b.pairs[0].terms, "flat_joint_elements"), 6.0);
  // a key the pair does not hold is not written: series stiffness has no kn_N_per_m
  EXPECT_EQ(io::pair_toml(a, a.pairs[2]).find("kn_N_per_m"), std::string::npos);
  EXPECT_EQ(io::pair_toml(a, a.pairs[2]).find("mu ="), std::string::npos);
}

TEST(LawToml, TheKeyTableShowsEachDeclaredKeyAsDeclared) {
  int n = 0;
  auto check = [&](std::string_view section, const auto& k) {
    const io::KeySpec* row = io::find_key(section, k.key);
    ASSERT_NE(row, nullptr) << section << "." << k.key;
    EXPECT_EQ(row->lo, k.lo) << k.key;
    EXPECT_EQ(row->hi, k.hi) << k.key;
    EXPECT_EQ(row->lo_open, k.lo_open) << k.key;
    EXPECT_EQ(row->required, k.required) << k.key;
    EXPECT_EQ(row->doc, k.doc) << k.key;
    EXPECT_EQ(row->type == io::KeyType::kString, k.kind == core::ParamKind::kChoice) << k.key;
    ++n;
  };
  for (const auto& k : scenario::material_keys()) check("material", k);
  for (const auto& k : scenario::pair_law_keys()) check("pair", k);
  EXPECT_EQ(n, 12);
}

TEST(LawToml, TheCalibrationNamesAreTheDeclaredOnes) {
  std::string names;
  for (const auto& k : scenario::material_keys())
    if (!k.calibration_name().empty()) names += std::string(k.calibration_name()) + " ";
  for (const auto& k : scenario::pair_law_keys())
    if (!k.calibration_name().empty()) names += std::string(k.calibration_name()) + " ";
  EXPECT_EQ(names, "kn ks mu mu an as ");  // mu: the material's and the pair's, set together
}

TEST(LawToml, AnOutOfRangeDeclaredValueIsRefusedByTheReader) {
  std::string text = kScenario;
  text.replace(text.find("damping_ratio = 0.05"), 20, "damping_ratio = 1.5");
  try {
    io::read_scenario_text(text, "bad.toml");
    FAIL() << "damping_ratio = 1.5 read";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("damping_ratio"), std::string::npos) << m;
    EXPECT_NE(m.find("[0, 1]"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace claydem
