#include "claydem/io/scenario_reader.h"

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>

#include "claydem/contact/neighbours.h"
#include "claydem/generate/lattice.h"
#include "claydem/io/cover_reader.h"
#include "claydem/io/keys.h"
#include "claydem/io/number_text.h"
#include "claydem/io/reference_curve.h"
#include "claydem/io/scenario_checks.h"
#include "claydem/io/toml_section.h"
#include "claydem/scenario/lab_test_kinds.h"
#include "claydem/scenario/law_keys.h"

namespace claydem::io {

using namespace claydem::scenario;  // the types the reader fills

namespace {

using namespace toml_read;

// One declared key (core/key_decl.h: a material's, a pair law's or a law term's): its
// range and default from the key table, which holds the declarations. An optional key
// (one with `holds`) not given is left as the value has it.
template <class Owner>
void read_declared(Section& s, Owner& t, const core::KeyDecl<Owner>& p) {
  if (p.holds && !p.required && !s.has(p.key)) return;
  switch (p.kind) {
    case contact::ParamKind::kNumber:
      p.set(t, s.number(p.key));
      return;
    case contact::ParamKind::kInteger:
      p.set(t, static_cast<double>(s.integer(p.key)));
      return;
    case contact::ParamKind::kChoice: {
      std::string def(p.def_text);
      if (def.size() >= 2 && def.front() == '"') def = def.substr(1, def.size() - 2);
      const std::string v = s.string(p.key, def);
      std::string allowed;
      for (size_t k = 0; k < p.choices.size(); ++k) {
        if (v == p.choices[k]) {
          p.set(t, static_cast<double>(k));
          return;
        }
        allowed += (k ? ", \"" : "\"") + std::string(p.choices[k]) + "\"";
      }
      s.fail(p.key, "allowed values: " + allowed);
    }
  }
}

// A term of the pair's law: its switch (the first key), then its other keys while it is
// active.
template <class Term>
void read_term(Section& s, Term& t, bool bonds) {
  const auto params = Term::params();
  read_declared(s, t, params[0]);
  const bool on = t.active();
  if (on && Term::kNeedsBond && !bonds)
    s.fail(params[0].key, "a " + std::string(Term::kName) + " needs a bond_rule");
  for (size_t k = 1; k < params.size(); ++k) {
    if (on)
      read_declared(s, t, params[k]);
    else if (s.has(params[k].key))
      s.fail(params[k].key, "only with " + std::string(Term::kOnText));
  }
}

void read_extended_terms(Section& s, PairSpec& p) {
  const bool bonds = p.rule != contact::BondRule::kNone;
  contact::for_each_term(p.terms, [&](auto& t) { read_term(s, t, bonds); });
  // (both keep their state in the contact's kExtOpening slot; a flat joint has its own
  // elements' tensile strengths)
  if (p.terms.softening.active() && p.terms.flat_joint.active())
    s.fail("softening_ratio", "a bond softening is not for a flat joint's bonds");
  if (p.terms.confinement.active() && p.terms.flat_joint.active())
    s.fail("bond_confinement_gain",
           "a confined bond strength is not for a flat joint's bonds "
           "(its elements have their own)");
}

void read_csv(Scenario& sc, Section& s, const std::string& rel, const std::string& base_dir) {
  namespace fs = std::filesystem;
  const fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(base_dir) / rel;
  std::ifstream in(p);
  if (!in) s.fail("file", "cannot open " + p.string());
  std::string line;
  int ln = 0;
  const std::string name = p.string();
  auto bad = [&](const std::string& msg) {
    throw InputError(name + ":" + std::to_string(ln) + ": " + msg + " (referenced by " + s.file() +
                     ", " + s.path("file") + ")");
  };
  if (!std::getline(in, line)) {
    ln = 1;
    bad("empty file; expected the header x,y,r,material");
  }
  ++ln;
  line.erase(std::remove(line.begin(), line.end(), '\r'), line.end());
  line.erase(std::remove(line.begin(), line.end(), ' '), line.end());
  if (line != "x,y,r,material") bad("header must be x,y,r,material, found '" + line + "'");
  while (std::getline(in, line)) {
    ++ln;
    line.erase(std::remove(line.begin(), line.end(), '\r'), line.end());
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::stringstream ss(line);
    std::string f[4], extra;
    for (auto& x : f)
      if (!std::getline(ss, x, ',')) bad("expected 4 fields x,y,r,material: '" + line + "'");
    if (std::getline(ss, extra, ',')) bad("more than 4 fields: '" + line + "'");
    double v[3];
    for (int k = 0; k < 3; ++k) {
      if (!parse_finite(f[k], v[k]))
        bad(std::string("field ") + "xyr"[k] + " = '" + f[k] + "' is not a finite number");
    }
    for (int k = 0; k < 2; ++k)
      if (std::abs(v[k]) > 1e9)
        bad(std::string("field ") + "xy"[k] + " = " + f[k] +
            " m out of range; allowed [-1e9, 1e9]");
    if (!(v[2] > 0.0) || v[2] > 1e6)
      bad("radius r = " + f[2] + " m out of range; allowed (0, 1e6]");
    std::string mat = f[3];
    mat.erase(std::remove(mat.begin(), mat.end(), ' '), mat.end());
    int32_t m = -1;
    for (size_t k = 0; k < sc.materials.size(); ++k)
      if (sc.materials[k].name == mat) m = static_cast<int32_t>(k);
    if (m < 0) bad("unknown material '" + mat + "'");
    DiscSpec d{v[0], v[1], v[2], m, 0.0, 0.0, 0.0, {}};
    d.origin =
        name + ":" + std::to_string(ln) + ": row of " + s.path("file") + " (" + s.file() + ")";
    sc.discs.push_back(d);
  }
}

void read_lab(Scenario& sc, Section& s) {
  LabSpec& L = sc.lab;
  L.enabled = true;
  sc.gravity = {0.0, 0.0};
  for (const auto& t : s.name_list("tests")) {
    const LabTestKind* kind = find_lab_test(t);
    if (!kind) {
      std::string allowed;
      for (const LabTestKind& x : kLabTestKinds)
        allowed += (allowed.empty() ? "\"" : ", \"") + std::string(x.name) + "\"";
      s.fail("tests", "unknown test \"" + t + "\"; allowed: " + allowed);
    }
    const LabTest k = kind->test;
    if (std::find(L.tests.begin(), L.tests.end(), k) != L.tests.end())
      s.fail("tests", "test \"" + t + "\" listed twice");
    L.tests.push_back(k);
  }
  L.platen = material_index(sc, s, "platen_material", s.string("platen_material"));
  for (double p : s.number_list("confining_pressures_kPa")) L.pressures_Pa.push_back(1e3 * p);
  const bool biaxial =
      std::find(L.tests.begin(), L.tests.end(), LabTest::kBiaxial) != L.tests.end();
  if (biaxial && L.pressures_Pa.empty())
    s.fail("tests", "\"biaxial\" needs confining_pressures_kPa (one test per pressure)");
  if (!biaxial && !L.pressures_Pa.empty())
    s.fail("confining_pressures_kPa", "applies to the \"biaxial\" test only");
  L.strain_rate = s.number("strain_rate_per_s");
  L.inertial_number = s.number("inertial_number");
  L.max_axial_strain = s.number("max_axial_strain");
  L.max_tensile_strain = s.number("max_tensile_strain");
  L.max_brazilian_strain = s.number("max_brazilian_strain");
  L.stop_below_peak_fraction = s.number("stop_below_peak_fraction");
  L.grip_band_diameters = s.number("grip_band_diameters");
  L.seating_stress_Pa = 1e3 * s.number("seating_stress_kPa");
  L.modulus_fit_fraction = s.number("modulus_fit_fraction");
  L.failure_strain = s.number("failure_strain");
  L.brazilian_crack_drop = s.number("brazilian_crack_drop");
  L.local_damping = s.number("local_damping");
  L.rows = s.integer("rows");
  L.max_prepare_steps = s.integer("max_prepare_steps");
  if (sc.erdf.size() != 1 || !sc.discs.empty() || !sc.clusters.empty())
    s.fail_at(s.table_line(),
              "[lab] tests one sample: exactly one [[erdf]] and no other "
              "particles (found " +
                  std::to_string(sc.erdf.size()) + " [[erdf]], " +
                  std::to_string(sc.discs.size() + sc.clusters.size()) + " other particles)");
  const bool needs_discs =
      std::find(L.tests.begin(), L.tests.end(), LabTest::kTension) != L.tests.end() ||
      std::find(L.tests.begin(), L.tests.end(), LabTest::kBrazilian) != L.tests.end();
  if (needs_discs && sc.erdf[0].spec.clusters)
    s.fail("tests",
           "\"tension\" and \"brazilian\" need a sample of discs (a cohesive "
           "material); the [[erdf]] sample is of clusters");
  const auto& g = sc.erdf[0].spec;
  if (std::find(L.tests.begin(), L.tests.end(), LabTest::kBrazilian) != L.tests.end() &&
      std::abs((g.hi.x - g.lo.x) - (g.hi.y - g.lo.y)) > 1e-9 * (g.hi.x - g.lo.x))
    s.fail("tests", "\"brazilian\" carves a disc from a square sample: the [[erdf]] box is " +
                        fmt(g.hi.x - g.lo.x) + " x " + fmt(g.hi.y - g.lo.y) + " m");
}

// One entry of each array of tables, read into the scenario (its materials already read).
void read_material(Scenario& sc, Section& s) {
  core::Material m;
  m.name = s.string("name");
  for (const auto& o : sc.materials)
    if (o.name == m.name) s.fail("name", "duplicate material name");
  for (const auto& k : scenario::material_keys()) read_declared(s, m, k);
  sc.materials.push_back(m);
}

void read_pair(Scenario& sc, Section& s, const toml::table& t) {
  PairSpec p;
  p.line = static_cast<int>(t.source().begin.line);
  const auto names = s.string_list("materials", 2);
  p.a = material_index(sc, s, "materials", names[0]);
  p.b = material_index(sc, s, "materials", names[1]);
  for (const auto& o : sc.pairs)
    if ((o.a == p.a && o.b == p.b) || (o.a == p.b && o.b == p.a))
      s.fail("materials", "this pair is already defined at line " + std::to_string(o.line));
  for (const auto& k : scenario::pair_law_keys()) read_declared(s, p, k);
  if (p.contact_stiffness && (!s.has("kn_N_per_m") || !s.has("ks_N_per_m")))
    s.fail("stiffness", "\"contact\" needs kn_N_per_m and ks_N_per_m");
  if (!p.contact_stiffness && (s.has("kn_N_per_m") || s.has("ks_N_per_m")))
    s.fail(s.has("kn_N_per_m") ? "kn_N_per_m" : "ks_N_per_m",
           "only with stiffness = \"contact\" (series stiffness comes from the materials)");
  if (p.rule == contact::BondRule::kNone && (p.an > 0.0 || p.as > 0.0))
    s.fail(p.an > 0.0 ? "an_N_per_m" : "as_N_per_m",
           "bond strengths need a bond_rule (pfc, law1, law2, law3)");
  read_extended_terms(s, p);
  sc.pairs.push_back(p);
}

void read_disc(Scenario& sc, Section& s, const toml::table& t, const std::string& file) {
  DiscSpec d{s.number("x_m"),
             s.number("y_m"),
             s.number("r_m"),
             material_index(sc, s, "material", s.string("material")),
             0.0,
             0.0,
             0.0,
             {}};
  d.origin = file + ":" + std::to_string(t.source().begin.line) + ": " + s.where();
  d.vx = s.number("vx_m_per_s");
  d.vy = s.number("vy_m_per_s");
  d.omega = s.number("omega_rad_per_s");
  sc.discs.push_back(d);
}

void read_hex_block(Scenario& sc, Section& s, size_t k, const std::string& file) {
  const int32_t m = material_index(sc, s, "material", s.string("material"));
  const core::Vec2 o = s.vec2("origin_m").value_or(core::Vec2{});
  const auto nx = s.integer("nx"), ny = s.integer("ny");
  if (nx * ny > 50'000'000) s.fail("ny", "nx * ny above 5e7 discs");
  const std::string where = file + ":" + std::to_string(s.table_line()) + ": " + s.where();
  for (const auto& d :
       generate::hex_block(o, static_cast<int>(nx), static_cast<int>(ny), s.number("r_m"),
                           s.number("jitter"), sc.seed * 1000003ull + k)) {
    sc.discs.push_back({d.centre.x, d.centre.y, d.r, m, 0.0, 0.0, 0.0, where});
  }
}

void read_cluster(Scenario& sc, Section& s) {
  ClusterSpec c;
  c.material = material_index(sc, s, "material", s.string("material"));
  for (const auto& t : s.triples("discs")) {
    c.x.push_back(t[0]);
    c.y.push_back(t[1]);
    c.r.push_back(t[2]);
  }
  std::vector<core::DiscShape> shape;
  for (size_t k = 0; k < c.r.size(); ++k) shape.push_back({{c.x[k], c.y[k]}, c.r[k]});
  try {
    core::union_of_discs(shape);
  } catch (const std::invalid_argument& e) {
    s.fail("discs", e.what());
  }
  c.vx = s.number("vx_m_per_s");
  c.vy = s.number("vy_m_per_s");
  c.omega = s.number("omega_rad_per_s");
  sc.clusters.push_back(c);
}

void read_erdf(Scenario& sc, Section& s, size_t k, const std::string& file) {
  ErdfLayerSpec e;
  e.where = file + ":" + std::to_string(s.table_line()) + ": " + s.where();
  e.material = material_index(sc, s, "material", s.string("material"));
  auto& g = e.spec;
  g.lo = *s.vec2("box_lo_m");
  g.hi = *s.vec2("box_hi_m");
  if (!(g.hi.x > g.lo.x && g.hi.y > g.lo.y))
    s.fail("box_hi_m", "must be above and to the right of box_lo_m");
  g.count = s.integer("count");
  g.porosity = s.number("porosity");
  read_erdf_generation(s, g);
  g.seed = erdf_seed(sc.seed, k);
  sc.erdf.push_back(e);
}

void read_wall(Scenario& sc, Section& s) {
  core::Wall w;
  w.name = s.string("name");
  for (const auto& o : sc.walls)
    if (o.name == w.name) s.fail("name", "duplicate wall name");
  const std::string type = s.string("type");
  if (type == "segment") {
    const auto p0 = s.vec2("p0_m"), p1 = s.vec2("p1_m");
    if (!p0 || !p1) s.fail("type", "a segment needs p0_m and p1_m");
    if (core::norm(*p1 - *p0) <= 0.0) s.fail("p1_m", "segment of zero length (p1_m = p0_m)");
    w = core::segment_wall(w.name, *p0, *p1, 0);
  } else if (type == "line") {
    const auto pt = s.vec2("point_m"), n = s.vec2("normal");
    if (!pt || !n) s.fail("type", "a line needs point_m and normal");
    if (core::norm(*n) <= 0.0) s.fail("normal", "zero normal");
    w = core::line_wall(w.name, *pt, *n, 0);
  } else {
    s.fail("type", "allowed values: \"segment\", \"line\"");
  }
  w.material = material_index(sc, s, "material", s.string("material"));
  w.velocity = s.vec2("velocity_m_per_s").value_or(core::Vec2{});
  sc.walls.push_back(w);
}

void read_stage(Scenario& sc, Section& s, const toml::table& t) {
  StageSpec st;
  st.name = s.string("name");
  st.local_damping = s.number("local_damping");
  st.damping_mean_time = s.number("damping_mean_time_s");
  st.max_steps = s.integer("max_steps");
  st.max_time = s.number("max_time_s");
  if (st.max_steps == 0 && st.max_time == 0.0)
    s.fail_at(s.table_line(), "stage '" + st.name + "' (" + s.where() +
                                  ") needs max_steps or max_time_s: it would never end");
  st.min_steps = s.integer("min_steps");
  st.stop_unbalanced_ratio = s.number("stop_unbalanced_ratio");
  st.check_every = s.integer("check_every");
  st.history_every = s.integer("history_every");
  each_table(s, t, "bond", "stage.bond", [&](Section& b, const toml::table&, size_t) {
    BondSpec bs;
    const auto names = b.string_list("materials", 2);
    if (!names.empty()) {
      bs.a = material_index(sc, b, "materials", names[0]);
      bs.b = material_index(sc, b, "materials", names[1]);
    }
    bs.gap_tolerance = b.number("gap_tolerance_m");
    st.bonds.push_back(bs);
  });
  each_table(s, t, "wall", "stage.wall", [&](Section& w, const toml::table&, size_t) {
    WallControlSpec wc;
    const std::string name = w.string("name");
    wc.wall = -1;
    for (size_t k = 0; k < sc.walls.size(); ++k)
      if (sc.walls[k].name == name) wc.wall = static_cast<int32_t>(k);
    if (wc.wall < 0) w.fail("name", "no wall of that name");
    const auto v = w.vec2("velocity_m_per_s");
    const auto f = w.opt_number("servo_force_N");
    if (v.has_value() == f.has_value())
      w.fail_at(w.table_line(), w.where() +
                                    ": give exactly one of velocity_m_per_s and "
                                    "servo_force_N");
    if (v) wc.velocity = *v;
    wc.ramp = w.number("ramp_s");
    if (wc.ramp > 0.0 && !v) w.fail("ramp_s", "applies to velocity_m_per_s only");
    if (f) {
      wc.servo = true;
      wc.servo_force = *f;
      const auto vmax = w.opt_number("servo_max_speed_m_per_s");
      if (!vmax) w.fail("servo_force_N", "a servo needs servo_max_speed_m_per_s");
      wc.servo_max_speed = *vmax;
      wc.servo_gain = w.number("servo_gain");
    }
    st.walls.push_back(wc);
  });
  sc.stages.push_back(st);
}

void read_cap_cover(Scenario& sc, Section& s, const std::string& base_dir) {
  auto& c = sc.cap_cover;
  c.enabled = true;
  if (sc.cover.enabled) {  // the cover set the geometry: only the analysis keys here
    for (const char* k :
         {"plate_wall", "plate_width_m", "clay_material", "sand_material", "lift_stage"})
      if (s.has(k))
        s.fail(k,
               "set by [cover] (its moving wall, movement_width_m and barrier layer): remove it");
  } else {
    for (const char* k : {"plate_wall", "plate_width_m", "clay_material", "lift_stage"})
      if (!s.has(k))
        s.fail_at(s.table_line(), "missing required key 'cap_cover." + std::string(k) +
                                      "' (a [cap_cover] without [cover] names its geometry)");
    const std::string plate = s.string("plate_wall");
    for (size_t k = 0; k < sc.walls.size(); ++k)
      if (sc.walls[k].name == plate) c.plate_wall = static_cast<int32_t>(k);
    if (c.plate_wall < 0) s.fail("plate_wall", "no wall of that name");
    c.plate_width = s.number("plate_width_m");
    c.clay = material_index(sc, s, "clay_material", s.string("clay_material"));
    if (s.has("sand_material"))
      c.sand = material_index(sc, s, "sand_material", s.string("sand_material"));
    c.lift_stage = s.string("lift_stage");
    bool found = false;
    for (const auto& st : sc.stages) found = found || st.name == c.lift_stage;
    if (!found) s.fail("lift_stage", "no stage of that name");
  }
  c.crack_min_bonds = s.integer("crack_min_bonds");
  c.crack_link_diameters = s.number("crack_link_diameters");
  c.frame_every = s.number("frame_every_m");
  c.clay_conductivity = s.number("clay_conductivity_m_per_s");
  c.tightness_threshold = s.number("tightness_threshold_m_per_s");
  if (c.tightness_threshold == 0.0) c.tightness_threshold = 10.0 * c.clay_conductivity;
  if (!(c.tightness_threshold > c.clay_conductivity))
    s.fail("tightness_threshold_m_per_s",
           "must be above clay_conductivity_m_per_s = " + fmt(c.clay_conductivity) +
               " (the intact clay seals; allowed range (" + fmt(c.clay_conductivity) + ", 1])");
  c.flow_cell_diameters = s.number("flow_cell_diameters");
  c.below_conductivity = s.number("below_conductivity_m_per_s");
  c.interface_conductivity = s.number("interface_conductivity_m_per_s");
  c.aperture.ratio = s.number("hydraulic_aperture_ratio");
  c.aperture.max_m = s.number("hydraulic_aperture_max_m");
  c.aperture.closure_stress_Pa = 1e3 * s.number("aperture_closure_stress_kPa");
  c.crack_join_diameters = s.number("crack_join_diameters");
  c.quasi_static_tolerance = s.number("quasi_static_tolerance");
  c.seal_min_grains = s.number("seal_min_grains");
  const std::vector<std::string> files = s.name_list("reference_curves");
  std::vector<std::string> labels = s.name_list("reference_curve_labels");
  if (!labels.empty() && labels.size() != files.size())
    s.fail("reference_curve_labels", "has " + std::to_string(labels.size()) + " labels for " +
                                         std::to_string(files.size()) +
                                         " reference_curves: one label per curve");
  namespace fs = std::filesystem;
  for (size_t k = 0; k < files.size(); ++k) {
    const fs::path p =
        fs::path(files[k]).is_absolute() ? fs::path(files[k]) : fs::path(base_dir) / files[k];
    try {
      c.reference_curves.push_back(read_reference_curve(
          p.string(), labels.empty() ? fs::path(files[k]).stem().string() : labels[k]));
    } catch (const InputError& e) {
      s.fail("reference_curves", std::string(e.what()));
    }
    c.reference_curves.back().file = files[k];
  }
}

Scenario parse(const toml::table& root, const std::string& file, const std::string& base_dir,
               std::optional<uint64_t> seed) {
  Scenario sc;
  struct Warnings {  // the reader's warnings go to this scenario while it is read
    std::vector<std::string>* before;
    explicit Warnings(std::vector<std::string>* w) : before(reader_warnings) {
      reader_warnings = w;
    }
    ~Warnings() { reader_warnings = before; }
  } warnings(&sc.warnings);
  sc.file = file;
  Section top(file, root, "", "",
              {"simulation", "material", "pair", "disc", "particles_csv", "cluster", "hex_block",
               "erdf", "wall", "stage", "cap_cover", "cover", "lab", "water"});
  sc.title = top.string("title");
  if (const toml::node* n = root.get("simulation")) {
    if (!n->is_table()) top.fail("simulation", "must be a table [simulation]");
    Section s(file, *n->as_table(), "simulation", "simulation");
    sc.seed = static_cast<uint64_t>(s.integer("seed"));
    sc.timestep_safety = s.number("timestep_safety");
    sc.timestep = s.number("timestep_s");
    sc.skin = s.number("skin_m");
    if (auto g = s.vec2("gravity_m_per_s2")) {
      sc.gravity = *g;
      if (root.get("lab") && (g->x != 0.0 || g->y != 0.0))
        s.fail("gravity_m_per_s2",
               "a [lab] test runs without gravity (an element test of the "
               "material): remove the key or give [0, 0]");
    }
    sc.reorder_every = static_cast<int>(s.integer("reorder_every"));
    s.finish();
  }
  if (seed) sc.seed = *seed;
  if (!root.get("material")) top.fail_at(1, "missing required section [[material]]");
  each_table(top, root, "material", "material",
             [&](Section& s, const toml::table&, size_t) { read_material(sc, s); });
  each_table(top, root, "pair", "pair",
             [&](Section& s, const toml::table& t, size_t) { read_pair(sc, s, t); });
  each_table(top, root, "disc", "disc",
             [&](Section& s, const toml::table& t, size_t) { read_disc(sc, s, t, file); });
  each_table(
      top, root, "particles_csv", "particles_csv",
      [&](Section& s, const toml::table&, size_t) { read_csv(sc, s, s.string("file"), base_dir); });
  each_table(top, root, "hex_block", "hex_block",
             [&](Section& s, const toml::table&, size_t k) { read_hex_block(sc, s, k, file); });
  each_table(top, root, "cluster", "cluster",
             [&](Section& s, const toml::table&, size_t) { read_cluster(sc, s); });
  each_table(top, root, "erdf", "erdf",
             [&](Section& s, const toml::table&, size_t k) { read_erdf(sc, s, k, file); });
  each_table(top, root, "wall", "wall",
             [&](Section& s, const toml::table&, size_t) { read_wall(sc, s); });
  const bool lab = root.get("lab") != nullptr;
  if (const toml::node* n = root.get("cover")) {
    if (!n->is_table()) top.fail("cover", "must be a table [cover]");
    for (const char* own : {"erdf", "wall", "stage", "lab"})
      if (const toml::node* o = root.get(own))
        top.fail_at(static_cast<int>(o->source().begin.line),
                    std::string("[[") + own + "]] with [cover]: the cover generates its layers, " +
                        "walls and stages (remove [[" + own + "]] or [cover])");
    Section s(file, *n->as_table(), "cover", "cover", {"layer"});
    read_cover(sc, s, *n->as_table());
    s.finish();
  }
  if (!root.get("stage") && !lab && !sc.cover.enabled)
    top.fail_at(1, "missing required section [[stage]] (or a [cover])");
  if (lab && root.get("stage"))
    top.fail_at(static_cast<int>(root.get("stage")->source().begin.line),
                "[[stage]] with [lab]: the laboratory builds its own stages (remove [[stage]])");
  if (lab && root.get("wall"))
    top.fail_at(static_cast<int>(root.get("wall")->source().begin.line),
                "[[wall]] with [lab]: the laboratory places its own platens on the [[erdf]] box "
                "(remove [[wall]])");
  each_table(top, root, "stage", "stage",
             [&](Section& s, const toml::table& t, size_t) { read_stage(sc, s, t); },
             {"bond", "wall"});
  if (const toml::node* n = root.get("cap_cover")) {
    if (!n->is_table()) top.fail("cap_cover", "must be a table [cap_cover]");
    Section s(file, *n->as_table(), "cap_cover", "cap_cover");
    read_cap_cover(sc, s, base_dir);
    s.finish();
  } else if (sc.cover.enabled) {  // the cover's analysis with its defaults
    const toml::table none;
    Section s(file, none, "cap_cover", "cap_cover");
    read_cap_cover(sc, s, base_dir);
  }
  if (const toml::node* n = root.get("water")) {
    if (!n->is_table()) top.fail("water", "must be a table [water]");
    Section s(file, *n->as_table(), "water", "water");
    if (!sc.cap_cover.enabled)
      s.fail_at(s.table_line(),
                "[water] loads the barrier's cracks: it needs a [cover] or a [cap_cover] analysis");
    if (!(sc.gravity.y < 0.0))
      s.fail_at(s.table_line(),
                "[water] needs gravity pointing down (simulation.gravity_m_per_s2)");
    sc.water.enabled = true;
    sc.water.head = s.number("head_m");
    sc.water.load_cracks = s.boolean("load_cracks");
    const std::string pressure = s.string("pressure", "hydrostatic");
    if (pressure == "seepage")
      sc.water.pressure = scenario::WaterPressure::kSeepage;
    else if (pressure != "hydrostatic")
      s.fail("pressure", "\"" + pressure +
                             "\" is not allowed; allowed values: \"hydrostatic\", "
                             "\"seepage\"");
    sc.water.update_every = s.integer("update_every");
    sc.water.density = s.number("density_kg_per_m3");
    s.finish();
  }
  if (const toml::node* n = root.get("lab")) {
    if (!n->is_table()) top.fail("lab", "must be a table [lab]");
    Section s(file, *n->as_table(), "lab", "lab");
    read_lab(sc, s);
    s.finish();
  }
  top.finish();
  if (sc.discs.empty() && sc.clusters.empty() && sc.erdf.empty())
    throw InputError(file +
                     ":1: no particles: give [[disc]], [[particles_csv]], [[hex_block]], "
                     "[[cluster]] or [[erdf]]");
  check_overlaps(sc);
  check_supported(sc);
  return sc;
}

// One --set KEY=VALUE on the parsed file: KEY a dotted path from the top of the file
// (simulation.timestep_safety, cap_cover.frame_every_m, title); an entry of an array of
// tables ([[stage]], [[material]], [[wall]], ...) is chosen by its name or by its index from
// 0 (stage.lift.max_time_s, material.0.mu, stage.lift.wall.plate.velocity_m_per_s). VALUE is
// a TOML value (a string in quotes). The key is replaced, or added to its table (missing
// tables are made); the reader then checks it as any key of the file, its messages naming
// the --set argument.
void apply_override(toml::table& root, const std::string& arg, const std::string& file) {
  const std::string where = file + ": --set " + arg + ": ";
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(where + "expected KEY=VALUE, e.g. simulation.timestep_safety=0.3");
  const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, std::string(kOverridePrefix) + arg);
  } catch (const toml::parse_error& e) {
    throw InputError(where + "'" + value + "' is not a TOML value (" +
                     std::string(e.description()) +
                     "); a string needs quotes, e.g. title='\"my run\"'");
  }
  std::vector<std::string> part;
  for (size_t a = 0;;) {
    const size_t b = key.find('.', a);
    part.push_back(key.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  for (const auto& p : part)
    if (p.empty()) throw InputError(where + "empty part in the key '" + key + "'");
  toml::table* t = &root;
  std::string done;  // the path walked so far, for messages
  for (size_t c = 0; c + 1 < part.size(); ++c) {
    const std::string& name = part[c];
    done += (done.empty() ? "" : ".") + name;
    toml::node* n = t->get(name);
    if (!n && c == 0) {  // a section that makes another kind of scenario: where it is
      if (name == "cover")
        throw InputError(
            where +
            "this scenario has no [cover]: it lists its own particles, walls and stages "
            "(set those keys; claydem keys lists them). The scenarios of a cover described by "
            "its layers over a base that moves, which [cover] keys set: "
            "scenarios/cover_plate.toml (the bursting test of scenarios/cap_cover.toml in that "
            "form), cover_trough.toml, cover_plate_small.toml, cover_trough_small.toml "
            "(docs/cover.md)");
      if (name == "lab")
        throw InputError(where +
                         "this scenario has no [lab]: a laboratory series is a scenario of its "
                         "own, e.g. scenarios/paper/clay_table4.toml (docs/laboratory.md)");
    }
    if (!n) {
      t->insert(name, toml::table{});
      n = t->get(name);
    }
    if (toml::table* sub = n->as_table()) {
      t = sub;
      continue;
    }
    toml::array* arr = n->as_array();
    if (!arr || !arr->is_array_of_tables())
      throw InputError(where + "'" + done + "' is a value, not a table");
    if (c + 2 >= part.size())
      throw InputError(where + "'" + done + "' is an array of tables ([[" + name +
                       "]]): name one entry, by its name or index, then its key (" + done +
                       ".<name or index>.<key>)");
    const std::string& pick = part[++c];
    toml::table* found = nullptr;
    std::string names;
    const bool index =
        std::all_of(pick.begin(), pick.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
    for (size_t k = 0; k < arr->size(); ++k) {
      toml::table* e = (*arr)[k].as_table();
      const std::string ename = (*e)["name"].value_or(std::string());
      names += (names.empty() ? "" : ", ") + (ename.empty() ? std::to_string(k) : ename);
      if ((index && std::to_string(k) == pick) || (!index && ename == pick)) found = e;
    }
    if (!found)
      throw InputError(where + "no [[" + done + "]] entry '" + pick + "' (" +
                       (names.empty() ? std::string("none in the file") : "entries: " + names) +
                       ")");
    done += "." + pick;
    t = found;
  }
  const std::string& last = part.back();
  if (const toml::node* old = t->get(last);
      old && (old->is_table() || (old->is_array() && old->as_array()->is_array_of_tables())))
    throw InputError(where + "'" + key + "' is a section, not a value: set one of its keys");
  parsed["v"].node()->visit([&](auto&& v) { t->insert_or_assign(last, std::move(v)); });
}

}  // namespace

Scenario read_scenario_text(const std::string& text, const std::string& name,
                            const std::string& base_dir, std::optional<uint64_t> seed,
                            const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(name + ":" + std::to_string(e.source().begin.line) +
                     ": not valid TOML: " + std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(root, o, name);
  Scenario sc = parse(root, name, base_dir, seed);
  // a varied scenario says what it is: its title names the keys the command line changed
  std::string changed;
  for (const auto& o : overrides)
    if (o.rfind("title=", 0) != 0) changed += (changed.empty() ? "" : ", ") + o;
  if (!changed.empty())
    sc.title += (sc.title.empty() ? "with " : " (with ") + changed + (sc.title.empty() ? "" : ")");
  sc.source_text = text;
  sc.base_dir = base_dir;
  sc.seed_override = seed;
  sc.overrides = overrides;
  return sc;
}

Scenario read_scenario_file(const std::string& path, std::optional<uint64_t> seed,
                            const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find('\0') != std::string::npos)
    throw InputError(path + ":1: not a TOML text file (contains NUL bytes)");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return read_scenario_text(text, path, dir.empty() ? "." : dir, seed, overrides);
}

}  // namespace claydem::io