// claydem::io::read_calibration_file (io/scenario_reader.h): a calibration targets file and
// the scenario it names, every key checked like a scenario's. The scenario decides the mode:
// a [lab] scenario (micro parameters of a material and pair), or a stage scenario ([[stage]]
// list or [cover]): a back-analysis whose free parameters are --set addresses and whose
// targets are summary.json keys; its scenario is read at the start point and at both
// corners of the bounds before anything runs.
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "claydem/contact/term_params.h"
#include "claydem/io/override_text.h"
#include "claydem/io/scenario_reader.h"
#include "claydem/io/toml_section.h"
#include "claydem/scenario/lab_test_kinds.h"
#include "claydem/scenario/law_keys.h"

namespace claydem::io {

using namespace toml_read;

namespace {

namespace fs = std::filesystem;

const char* const kStageKeys = "scenario, seeds, set, max_evaluations";
const char* const kLabKeys = "scenario, material, pair, max_evaluations, seeds, check_seeds";

// A summary.json key (a dotted path) or a --set address: letters, digits, '_', '-' and
// '.' between parts (no comma: they head the columns of evaluations.csv).
bool dotted_path(const std::string& p) {
  if (p.empty() || p.front() == '.' || p.back() == '.' || p.find("..") != std::string::npos)
    return false;
  for (char ch : p)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.'))
      return false;
  return true;
}

// A [[free]] of a back-analysis: a --set address of the scenario, its bounds and start.
void read_stage_free(Section& f, const toml::table& ft, size_t k, CalibrationSpec& c) {
  CalibrationFreeSpec x;
  x.line = f.table_line();
  x.parameter = f.string("parameter");
  if (!dotted_path(x.parameter))
    f.fail("parameter",
           "not a --set address; allowed: dotted keys of the scenario (an array of tables' "
           "entry by its name or index), e.g. cover.layer.sand.thickness_m");
  if (x.parameter == "simulation.seed")
    f.fail("parameter", "the seed is not a free parameter: give [calibration] seeds = [...]");
  for (const auto& o : c.sets)
    if (o.compare(0, x.parameter.size() + 1, x.parameter + "=") == 0)
      f.fail("parameter", "fixed by [calibration] set (\"" + o + "\"); allowed: a key not set");
  if (const toml::node* lo = ft.get("lo"); lo && lo->is_number() && !(as_double(*lo) > 0.0))
    f.fail("lo",
           "must be > 0: a free parameter is searched in the logarithm of its value; "
           "allowed (0, 1e+15]");
  x.lo = f.number("lo");
  x.hi = f.number("hi");
  if (!(x.hi > x.lo)) f.fail("hi", "must be above lo = " + fmt(x.lo));
  if (!f.has("start"))
    f.fail_at(f.table_line(), "missing required key 'free[" + std::to_string(k) +
                                  "].start' (a stage scenario's calibration starts from it; "
                                  "allowed [lo, hi] = [" +
                                  fmt(x.lo) + ", " + fmt(x.hi) + "])");
  x.start = f.number("start");
  if (!(x.start >= x.lo && x.start <= x.hi))
    f.fail("start",
           "outside the bounds; allowed [lo, hi] = [" + fmt(x.lo) + ", " + fmt(x.hi) + "]");
  for (const auto& o : c.free)
    if (o.parameter == x.parameter) f.fail("parameter", "given twice");
  c.free.push_back(x);
}

// The scenario at the start point and at both corners of the bounds, before any run: the
// first the scenario refuses names the free parameter it refuses (at its line).
void check_corners(const std::string& path, int cal_line, const CalibrationSpec& c) {
  const std::string scen = c.scenario.file;
  for (const char* which : {"start", "lo", "hi"}) {
    std::vector<double> x;
    for (const auto& f : c.free)
      x.push_back(which[0] == 's' ? f.start : which[0] == 'l' ? f.lo : f.hi);
    const std::vector<std::string> ov = calibration_overrides(c, x);
    try {
      read_scenario_file(scen, c.seeds[0], ov);
    } catch (const InputError& e) {
      const std::string msg = e.what();
      int named = -1;
      for (size_t k = 0; k < c.free.size(); ++k)
        if (msg.find(std::string(kOverridePrefix) + c.free[k].parameter + "=") != std::string::npos)
          named = static_cast<int>(k);
      if (named < 0 && c.free.size() == 1) named = 0;
      const std::string point =
          std::string(which[0] == 's' ? "the start point" : "the corner of ") +
          (which[0] == 's' ? "" : std::string("all ") + which);
      if (named >= 0) {
        const CalibrationFreeSpec& f = c.free[named];
        throw InputError(path + ":" + std::to_string(f.line) + ": free[" + std::to_string(named) +
                         "] parameter = \"" + f.parameter + "\", " + which + " " +
                         override_number(x[named]) + " (" + point +
                         "): the scenario refuses it: " + msg);
      }
      std::string all;
      for (size_t k = c.sets.size(); k < ov.size(); ++k) all += (all.empty() ? "" : ", ") + ov[k];
      throw InputError(path + ":" + std::to_string(cal_line) + ": " + point + " (" + all +
                       "): the scenario refuses it: " + msg);
    }
  }
}

// The rest of a targets file whose scenario is a stage scenario: [calibration]'s stage keys,
// the [[target]] summary keys, the [[free]] --set addresses, then the scenario read at the
// start point and at both corners of the bounds.
void read_stage_mode(const std::string& path, toml::table& root, Section& top, toml::table& ct,
                     const fs::path& sp, CalibrationSpec& c) {
  // `seeds = []` is the default: taken out before the keys are read
  if (const toml::array* a = ct.get_as<toml::array>("seeds"); a && a->empty()) ct.erase("seeds");
  Section s(path, ct, "calibration", "calibration");
  s.string("scenario");
  const int cal_line = s.table_line();
  for (const char* k : {"material", "pair", "check_seeds"})
    if (s.has(k))
      s.fail(k, "applies to a [lab] scenario only; " + sp.string() +
                    " is a stage scenario (a back-analysis of its --set keys): allowed keys " +
                    kStageKeys);
  c.stage = true;
  c.max_evaluations = s.integer("max_evaluations");
  if (s.has("set")) {
    c.sets = s.name_list("set");
    for (const auto& o : c.sets)
      if (o.find('=') == std::string::npos || o.front() == '=')
        s.fail("set", "\"" + o + "\" is not KEY=VALUE");
  }
  try {
    c.scenario = read_scenario_file(sp.lexically_normal().string(), std::nullopt, c.sets);
  } catch (const InputError& e) {
    s.fail(c.sets.empty() ? "scenario" : "set",
           std::string("the scenario refuses it: ") + e.what());
  }
  if (c.scenario.lab.enabled) s.fail("set", "makes the scenario a [lab] scenario");
  if (c.scenario.stages.empty())
    s.fail("scenario", "neither a [lab] scenario nor a stage scenario: no [[stage]] or [cover]");
  if (s.has("seeds")) {
    for (int64_t v : s.integer_list("seeds")) {
      if (std::find(c.seeds.begin(), c.seeds.end(), static_cast<uint64_t>(v)) != c.seeds.end())
        s.fail("seeds", "seed " + std::to_string(v) + " given twice");
      c.seeds.push_back(static_cast<uint64_t>(v));
    }
  }
  if (c.seeds.empty()) {
    c.seeds = {c.scenario.seed};
    c.own_seed = true;
  }
  c.check_seeds.clear();
  s.finish();

  if (!root.get("target")) top.fail_at(1, "missing required section [[target]]");
  each_table(top, root, "target", "target", [&](Section& t, const toml::table&, size_t) {
    CalibrationTargetSpec x;
    x.line = t.table_line();
    x.quantity = t.string("quantity");
    if (!dotted_path(x.quantity))
      t.fail("quantity",
             "not a summary.json key; allowed: a dotted path into its objects and arrays "
             "(letters, digits, _ and -), e.g. final_load_kPa, walls.1.displacement_m.1");
    check_summary_path(t, "quantity", x.quantity, c.scenario, true);
    x.value = t.number("value");
    x.weight = t.number("weight");
    x.tolerance = t.number("tolerance");
    if (const auto sc = t.opt_number("scale")) x.scale = *sc;
    if (x.value == 0.0 && !(x.scale > 0.0))
      t.fail("value",
             "is 0 and the misfit is relative; allowed: a value other than 0, or give scale "
             "(the misfit is then ((f - value) / scale)^2)");
    for (const auto& o : c.targets)
      if (o.quantity == x.quantity) t.fail("quantity", "given twice");
    c.targets.push_back(x);
  });
  if (!root.get("free")) top.fail_at(1, "missing required section [[free]]");
  each_table(top, root, "free", "free",
             [&](Section& f, const toml::table& ft, size_t k) { read_stage_free(f, ft, k, c); });
  top.finish();
  check_corners(path, cal_line, c);
}

// A [[target]] of a [lab] calibration: a macro parameter its tests measure.
void read_lab_target(Section& s, CalibrationSpec& c) {
  const auto& tests = c.scenario.lab.tests;
  auto has = [&](LabTest t) { return std::find(tests.begin(), tests.end(), t) != tests.end(); };
  CalibrationTargetSpec t;
  t.line = s.table_line();
  if (s.has("scale"))
    s.fail("scale", "applies to a stage scenario only; a [lab] calibration's misfit is relative");
  t.quantity = s.string("quantity");
  // measurable: some test of the scenario measures it (scenario/lab_test_kinds.h)
  bool known = false, measurable = false;
  for (const scenario::LabTestKind& k : scenario::kLabTestKinds)
    for (std::string_view m : k.measures)
      if (m == t.quantity) {
        known = true;
        measurable = measurable || has(k.test);
      }
  if (!known) {
    std::string allowed;
    for (std::string_view f : scenario::lab_figures())
      allowed += (allowed.empty() ? "" : ", ") + std::string(f);
    s.fail("quantity", "unknown; allowed: " + allowed);
  }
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
}

// A [[free]] of a [lab] calibration: a micro parameter the calibrated pair has switched on.
void read_lab_free(Section& s, CalibrationSpec& c) {
  CalibrationFreeSpec f;
  f.line = s.table_line();
  if (s.has("start"))
    s.fail("start",
           "applies to a stage scenario only; a [lab] calibration starts from the "
           "scenario's values");
  f.parameter = s.string("parameter");
  std::vector<std::string> allowed;
  auto allow = [&](std::string_view n) {
    if (!n.empty() && std::find(allowed.begin(), allowed.end(), n) == allowed.end())
      allowed.emplace_back(n);
  };
  for (const auto& k : scenario::material_keys()) allow(k.calibration_name());
  for (const auto& k : scenario::pair_law_keys()) allow(k.calibration_name());
  const std::vector<std::string_view> term_keys = contact::calibratable_term_keys();
  allowed.insert(allowed.end(), term_keys.begin(), term_keys.end());
  if (std::find(allowed.begin(), allowed.end(), f.parameter) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    s.fail("parameter", "unknown; allowed: " + list);
  }
  // a term's key: the calibrated pair must have the term switched on (its range is the
  // key's own)
  const scenario::PairSpec* pr = c.pair >= 0 ? &c.scenario.pairs[c.pair] : nullptr;
  if (std::find(term_keys.begin(), term_keys.end(), f.parameter) != term_keys.end()) {
    const std::string need =
        pr ? contact::term_param_requirement(pr->terms, f.parameter,
                                             pr->rule != contact::BondRule::kNone)
           : contact::term_param_requirement(contact::LawTerms{}, f.parameter, false);
    if (!need.empty())
      s.fail("parameter", need + " in the calibrated [[pair]] of " + c.scenario.file);
  }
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
    s.fail("hi", "above the largest " + f.parameter + " of a [[pair]]; allowed " + range_text(*k));
  for (const auto& o : c.free)
    if (o.parameter == f.parameter) s.fail("parameter", "given twice");
  c.free.push_back(f);
}

}  // namespace

CalibrationSpec read_calibration_file(const std::string& path) {
  toml::table root = parse_toml_file(path, "calibration file");
  CalibrationSpec c;
  c.file = path;
  Section top(path, root, "", "", {"calibration", "target", "free"});
  const toml::node* n = root.get("calibration");
  if (!n) top.fail_at(1, "missing required section [calibration]");
  if (!n->is_table()) top.fail("calibration", "must be a table [calibration]");
  // `seeds = []` is the default (the scenario's own seed): taken out before the keys are read
  if (toml::table* ct = root.get_as<toml::table>("calibration"))
    if (const toml::array* a = ct->get_as<toml::array>("seeds"); a && a->empty())
      ct->erase("seeds");
  {
    Section s(path, *n->as_table(), "calibration", "calibration");
    const std::string rel = s.string("scenario");
    const fs::path sp =
        fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(path).parent_path() / rel;
    if (!fs::exists(sp)) s.fail("scenario", "no such file: " + sp.string());
    c.scenario = read_scenario_file(sp.string());
    if (!c.scenario.lab.enabled) {  // a stage scenario: a back-analysis
      read_stage_mode(path, root, top, *root.get_as<toml::table>("calibration"), sp, c);
      return c;
    }
    if (s.has("set"))
      s.fail("set", "applies to a stage scenario only (a back-analysis); " + sp.string() +
                        " is a [lab] scenario: allowed keys " + kLabKeys);
    if (!s.has("material"))
      s.fail_at(s.table_line(),
                "missing required key 'calibration.material' ([lab] scenario: material whose "
                "kn, ks (and mu) are calibrated)");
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
    // the calibration samples (none: the scenario's own seed, one sample); a check sample
    // must be fresh, none of them
    if (s.has("seeds"))
      for (int64_t v : s.integer_list("seeds")) {
        const auto u = static_cast<uint64_t>(v);
        if (std::find(c.seeds.begin(), c.seeds.end(), u) != c.seeds.end())
          s.fail("seeds", "seed " + std::to_string(v) + " given twice");
        if (std::find(c.check_seeds.begin(), c.check_seeds.end(), u) != c.check_seeds.end())
          s.fail("seeds", "seed " + std::to_string(v) +
                              " is also a check seed; allowed: seeds other than check_seeds "
                              "(a check sample is one the calibration has not seen)");
        c.seeds.push_back(u);
      }
    s.finish();
  }
  if (!root.get("target")) top.fail_at(1, "missing required section [[target]]");
  each_table(top, root, "target", "target",
             [&](Section& s, const toml::table&, size_t) { read_lab_target(s, c); });
  if (!root.get("free")) top.fail_at(1, "missing required section [[free]]");
  each_table(top, root, "free", "free",
             [&](Section& s, const toml::table&, size_t) { read_lab_free(s, c); });
  top.finish();
  return c;
}

}  // namespace claydem::io
