// claydem::io::read_calibration_file (io/scenario_reader.h): a calibration targets file and
// the [lab] scenario it names, every key checked like a scenario's.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "claydem/io/scenario_reader.h"
#include "claydem/io/toml_section.h"

namespace claydem::io {

using namespace toml_read;

CalibrationSpec read_calibration_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the calibration file");
  std::stringstream ss;
  ss << in.rdbuf();
  toml::table root;
  try {
    root = toml::parse(ss.str(), path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) +
                     ": not valid TOML: " + std::string(e.description()));
  }
  CalibrationSpec c;
  c.file = path;
  Section top(path, root, "", "", {"calibration", "target", "free"});
  const toml::node* n = root.get("calibration");
  if (!n) top.fail_at(1, "missing required section [calibration]");
  if (!n->is_table()) top.fail("calibration", "must be a table [calibration]");
  {
    Section s(path, *n->as_table(), "calibration", "calibration");
    const std::string rel = s.string("scenario");
    namespace fs = std::filesystem;
    const fs::path sp =
        fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(path).parent_path() / rel;
    if (!fs::exists(sp)) s.fail("scenario", "no such file: " + sp.string());
    c.scenario = read_scenario_file(sp.string());
    if (!c.scenario.lab.enabled) s.fail("scenario", "not a [lab] scenario: nothing to measure");
    c.material = material_index(c.scenario, s, "material", s.string("material"));
    auto names = s.string_list("pair", 2);
    if (names.empty())
      names = {c.scenario.materials[c.material].name, c.scenario.materials[c.material].name};
    const int32_t a = material_index(c.scenario, s, "pair", names[0]);
    const int32_t b = material_index(c.scenario, s, "pair", names[1]);
    for (size_t k = 0; k < c.scenario.pairs.size(); ++k) {
      const auto& p = c.scenario.pairs[k];
      if ((p.a == a && p.b == b) || (p.a == b && p.b == a)) c.pair = static_cast<int32_t>(k);
    }
    c.max_evaluations = s.integer("max_evaluations");
    if (s.has("check_seeds")) {
      c.check_seeds.clear();
      for (int64_t v : s.integer_list("check_seeds"))
        c.check_seeds.push_back(static_cast<uint64_t>(v));
    }
    s.finish();
  }
  const auto& tests = c.scenario.lab.tests;
  auto has = [&](LabTest t) { return std::find(tests.begin(), tests.end(), t) != tests.end(); };
  if (!root.get("target")) top.fail_at(1, "missing required section [[target]]");
  each_table(top, root, "target", "target", [&](Section& s, const toml::table&, size_t) {
    CalibrationTargetSpec t;
    t.quantity = s.string("quantity");
    bool measurable = false;
    if (t.quantity == "young_modulus_MPa" || t.quantity == "poisson_ratio" ||
        t.quantity == "peak_stress_kPa")
      measurable = has(LabTest::kUnconfined) || has(LabTest::kBiaxial);
    else if (t.quantity == "tensile_strength_kPa")
      measurable = has(LabTest::kTension) || has(LabTest::kBrazilian);
    else if (t.quantity == "brazilian_tensile_strength_kPa")
      measurable = has(LabTest::kBrazilian);
    else if (t.quantity == "cohesion_kPa" || t.quantity == "friction_angle_deg")
      measurable = has(LabTest::kBiaxial);
    else
      s.fail("quantity",
             "unknown; allowed: young_modulus_MPa, poisson_ratio, peak_stress_kPa, "
             "tensile_strength_kPa, brazilian_tensile_strength_kPa, cohesion_kPa, "
             "friction_angle_deg");
    if (!measurable)
      s.fail("quantity",
             "the scenario's [lab] tests do not measure it (add the test to "
             "lab.tests of " +
                 c.scenario.file + ")");
    t.value = s.number("value");
    if (t.value == 0.0) s.fail("value", "must not be 0 (the misfit is relative)");
    t.weight = s.number("weight");
    t.tolerance = s.number("tolerance");
    for (const auto& o : c.targets)
      if (o.quantity == t.quantity) s.fail("quantity", "given twice");
    c.targets.push_back(t);
  });
  if (!root.get("free")) top.fail_at(1, "missing required section [[free]]");
  each_table(top, root, "free", "free", [&](Section& s, const toml::table&, size_t) {
    CalibrationFreeSpec f;
    f.parameter = s.string("parameter");
    static const char* const kFree[] = {"kn",
                                        "ks",
                                        "an",
                                        "as",
                                        "mu",
                                        "rolling_friction",
                                        "rolling_stiffness",
                                        "bond_range",
                                        "flat_joint_radius"};
    if (std::find(std::begin(kFree), std::end(kFree), f.parameter) == std::end(kFree))
      s.fail("parameter",
             "unknown; allowed: kn, ks, an, as, mu, rolling_friction, "
             "rolling_stiffness, bond_range, flat_joint_radius");
    // a pair key: the calibrated pair must have it switched on (its range is the key's own)
    const spec::PairSpec* pr = c.pair >= 0 ? &c.scenario.pairs[c.pair] : nullptr;
    if (f.parameter == "rolling_friction" || f.parameter == "rolling_stiffness") {
      if (!pr || !(pr->rolling_friction > 0.0))
        s.fail("parameter",
               "rolling resistance needs rolling_friction > 0 in the calibrated "
               "[[pair]] of " +
                   c.scenario.file);
    }
    if (f.parameter == "bond_range" && (!pr || pr->rule == contact::BondRule::kNone))
      s.fail("parameter",
             "an interaction range needs a [[pair]] with a bond_rule for the "
             "calibrated pair in " +
                 c.scenario.file);
    if (f.parameter == "flat_joint_radius" && (!pr || pr->flat_joint_elements == 0))
      s.fail("parameter",
             "a flat joint's radius needs bond_model = \"flat_joint\" in the "
             "calibrated [[pair]] of " +
                 c.scenario.file);
    if ((f.parameter == "an" || f.parameter == "as") &&
        (c.pair < 0 || c.scenario.pairs[c.pair].rule == contact::BondRule::kNone))
      s.fail("parameter",
             "a bond strength needs a [[pair]] with a bond_rule for the "
             "calibrated pair in " +
                 c.scenario.file);
    if ((f.parameter == "kn" || f.parameter == "ks") && c.pair >= 0 &&
        c.scenario.pairs[c.pair].contact_stiffness)
      s.fail("parameter",
             "the pair gives contact stiffnesses (stiffness = \"contact\"): "
             "calibrating the material's kn would not change them");
    f.lo = s.number("lo");
    f.hi = s.number("hi");
    if (!(f.hi > f.lo)) s.fail("hi", "must be above lo = " + fmt(f.lo));
    if (const KeySpec* k = find_key("pair", f.parameter); k && f.hi > k->hi)
      s.fail("hi",
             "above the largest " + f.parameter + " of a [[pair]]; allowed " + range_text(*k));
    for (const auto& o : c.free)
      if (o.parameter == f.parameter) s.fail("parameter", "given twice");
    c.free.push_back(f);
  });
  top.finish();
  return c;
}

}  // namespace claydem::io
