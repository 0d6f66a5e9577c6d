#include "claydem/io/scenario_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>
#include <toml++/toml.h>

#include "claydem/contact/neighbours.h"
#include "claydem/generate/lattice.h"
#include "claydem/io/keys.h"

namespace claydem::io {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string node_text(const toml::node& n) {
  // (recursive for arrays)
  std::ostringstream s;
  if (n.is_string())
    s << '"' << n.value<std::string>().value_or("") << '"';
  else if (n.is_table())
    s << "{...}";
  else if (n.is_array()) {
    s << "[";
    const toml::array& a = *n.as_array();
    for (size_t k = 0; k < a.size(); ++k) s << (k ? ", " : "") << node_text(a[k]);
    s << "]";
  }
  else if (n.is_integer())
    s << n.value<int64_t>().value();
  else if (n.is_floating_point())
    s << fmt(n.value<double>().value());
  else if (n.is_boolean())
    s << (n.value<bool>().value() ? "true" : "false");
  else
    s << "(value)";
  return s.str();
}

// A number node as a double. toml++ refuses value<double>() for an integer that a double
// cannot hold exactly (above 2^53), so integers are converted here; the range checks that
// follow then judge the value (found by fuzzing: density_kg_per_m3 = 780033333333333333).
double as_double(const toml::node& n) {
  if (const auto i = n.value_exact<int64_t>()) return static_cast<double>(*i);
  return n.value<double>().value();
}

// A value given on the command line (--set KEY=VALUE) is parsed with the source name
// "--set KEY=VALUE": messages about it name that, not a line of the file.
constexpr std::string_view kOverridePrefix = "--set ";
const std::string* override_of(const toml::node* n) {
  if (!n || !n->source().path) return nullptr;
  const std::string& p = *n->source().path;
  return p.compare(0, kOverridePrefix.size(), kOverridePrefix) == 0 ? &p : nullptr;
}

class Section {
 public:
  Section(const std::string& file, const toml::table& t, std::string section, std::string where,
          std::vector<std::string> subsections = {})
      : file_(file), t_(t), sec_(std::move(section)), where_(std::move(where)),
        subs_(std::move(subsections)) {}

  [[noreturn]] void fail_at(int line, const std::string& msg) const {
    throw InputError(file_ + ":" + std::to_string(line) + ": " + msg);
  }
  // at the node's line, or its --set argument
  [[noreturn]] void fail_node(const toml::node* n, const std::string& msg) const {
    if (const std::string* o = override_of(n)) throw InputError(file_ + ": " + *o + ": " + msg);
    if (n && n->source().begin.line == 0 && !n->source().path)  // a table a --set made
      throw InputError(file_ + ": (made by a --set override): " + msg);
    fail_at(n ? static_cast<int>(n->source().begin.line) : table_line(), msg);
  }
  [[noreturn]] void fail(std::string_view key, const std::string& msg) const {
    const toml::node* n = t_.get(key);
    std::string what = "key '" + path(key) + "'";
    if (n) what += " = " + node_text(*n);
    fail_node(n, what + ": " + msg);
  }
  int table_line() const { return static_cast<int>(t_.source().begin.line); }
  std::string path(std::string_view key) const {
    return where_.empty() ? std::string(key) : where_ + "." + std::string(key);
  }
  const std::string& where() const { return where_; }
  const std::string& file() const { return file_; }
  bool has(std::string_view key) const { return t_.get(key) != nullptr; }

  bool boolean(std::string_view key) {
    const KeySpec& s = spec(key);
    const toml::node* n = get(key, s);
    if (!n) return s.def != 0.0;
    if (!n->is_boolean()) fail(key, "must be true or false");
    return n->value<bool>().value();
  }

  double number(std::string_view key) {
    const KeySpec& s = spec(key);
    const toml::node* n = get(key, s);
    if (!n) return s.def;
    if (!n->is_number()) fail(key, "must be a number");
    const double v = as_double(*n);
    check_range(key, s, v);
    return v;
  }
  std::optional<double> opt_number(std::string_view key) {
    if (!has(key)) {
      seen_.insert(std::string(key));
      return std::nullopt;
    }
    return number(key);
  }
  int64_t integer(std::string_view key) {
    const KeySpec& s = spec(key);
    const toml::node* n = get(key, s);
    if (!n) return static_cast<int64_t>(s.def);
    if (!n->is_integer()) fail(key, "must be an integer");
    const int64_t v = n->value<int64_t>().value();
    check_range(key, s, static_cast<double>(v));
    return v;
  }
  std::string string(std::string_view key, std::string def = "") {
    const KeySpec& s = spec(key);
    const toml::node* n = get(key, s);
    if (!n) return def;
    if (!n->is_string()) fail(key, "must be a string");
    return n->value<std::string>().value();
  }
  std::optional<core::Vec2> vec2(std::string_view key) {
    const KeySpec& s = spec(key);
    const toml::node* n = get(key, s);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
      fail(key, "must be an array of two numbers [x, y]");
    const core::Vec2 v{as_double((*a)[0]), as_double((*a)[1])};
    check_range(key, s, v.x);
    check_range(key, s, v.y);
    return v;
  }
  std::vector<std::string> string_list(std::string_view key, size_t count) {
    const KeySpec& s = spec(key);
    const toml::node* n = get(key, s);
    if (!n) return {};
    const toml::array* a = n->as_array();
    bool ok = a && a->size() == count;
    if (ok)
      for (const auto& e : *a) ok = ok && e.is_string();
    if (!ok) fail(key, "must be an array of " + std::to_string(count) + " strings");
    std::vector<std::string> out;
    for (const auto& e : *a) out.push_back(e.value<std::string>().value());
    return out;
  }
  // A non-empty array of T (std::string, int64_t or double); numbers each within the
  // key's range.
  template <class T>
  std::vector<T> list(std::string_view key, const char* what) {
    const KeySpec& s = spec(key);
    const toml::node* n = get(key, s);
    std::vector<T> out;
    if (!n) return out;
    const toml::array* a = n->as_array();
    auto fits = [](const toml::node& e) {
      if constexpr (std::is_same_v<T, std::string>) return e.is_string();
      else if constexpr (std::is_same_v<T, int64_t>) return e.is_integer();
      else return e.is_number();
    };
    bool ok = a && !a->empty();
    if (ok)
      for (const auto& e : *a) ok = ok && fits(e);
    if (!ok) fail(key, std::string("must be a non-empty array of ") + what);
    for (const auto& e : *a) {
      const T v = e.value<T>().value();
      if constexpr (!std::is_same_v<T, std::string>) {
        const double d = static_cast<double>(v);
        if (!in_range(s, d)) fail(key, "member " + fmt(d) + " out of range; allowed " + range_text(s));
      }
      out.push_back(v);
    }
    return out;
  }
  std::vector<std::string> name_list(std::string_view key) {
    return list<std::string>(key, "strings");
  }
  std::vector<int64_t> integer_list(std::string_view key) { return list<int64_t>(key, "integers"); }
  std::vector<double> number_list(std::string_view key) { return list<double>(key, "numbers"); }
  std::vector<std::array<double, 3>> triples(std::string_view key) {
    const KeySpec& s = spec(key);
    const toml::node* n = get(key, s);
    std::vector<std::array<double, 3>> out;
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a || a->empty()) fail(key, "must be a non-empty array of [x, y, r] arrays");
    for (const auto& e : *a) {
      const toml::array* t = e.as_array();
      bool ok = t && t->size() == 3;
      if (ok)
        for (const auto& x : *t) ok = ok && x.is_number();
      if (!ok) fail(key, "every member must be [x_m, y_m, r_m] (three numbers)");
      std::array<double, 3> v{};
      for (int k = 0; k < 3; ++k) v[k] = as_double((*t)[k]);
      for (double x : v) check_range(key, s, x);
      if (!(v[2] > 0.0)) fail(key, "member radius " + fmt(v[2]) + " must be > 0");
      out.push_back(v);
    }
    return out;
  }
  // Every key of the table must have been read (or be a known sub-section).
  void finish() const {
    for (auto&& [k, v] : t_) {
      const std::string key(k.str());
      if (seen_.count(key)) continue;
      if (std::find(subs_.begin(), subs_.end(), key) != subs_.end()) continue;
      std::string allowed;
      for (const auto& s : key_table())
        if (s.section == sec_) allowed += (allowed.empty() ? "" : ", ") + std::string(s.key);
      for (const auto& s : subs_) allowed += ", " + s;
      if (find_key(sec_, key))
        fail_node(&v, "key '" + path(key) + "' does not apply here (see the other keys of " +
                          where_ + ")");
      fail_node(&v, "unknown key '" + path(key) + "'; allowed keys: " + allowed);
    }
  }

 private:
  const KeySpec& spec(std::string_view key) const {
    const KeySpec* s = find_key(sec_, key);
    if (!s) throw std::logic_error("key table lacks " + sec_ + "." + std::string(key));
    return *s;
  }
  const toml::node* get(std::string_view key, const KeySpec& s) {
    seen_.insert(std::string(key));
    const toml::node* n = t_.get(key);
    if (!n && s.required)
      fail_at(table_line(), "missing required key '" + path(key) + "' (" + std::string(s.doc) +
                                ")");
    return n;
  }
  static bool in_range(const KeySpec& s, double v) {
    return std::isfinite(v) && (s.lo_open ? v > s.lo : v >= s.lo) &&
           (s.hi_open ? v < s.hi : v <= s.hi);
  }
  void check_range(std::string_view key, const KeySpec& s, double v) const {
    if (!in_range(s, v)) fail(key, "out of range; allowed " + range_text(s));
  }

  const std::string& file_;
  const toml::table& t_;
  std::string sec_, where_;
  std::vector<std::string> subs_;
  std::set<std::string> seen_;
};

// Iterates an optional array of tables `name` of `parent`.
template <class F>
void each_table(const Section& parent, const toml::table& t, const std::string& name,
                const std::string& section, F&& f, std::vector<std::string> subs = {}) {
  const toml::node* n = t.get(name);
  if (!n) return;
  const toml::array* a = n->as_array();
  const std::string prefix = parent.where().empty() ? name : parent.where() + "." + name;
  if (!a || !a->is_array_of_tables())
    parent.fail_at(static_cast<int>(n->source().begin.line),
                   "'" + prefix + "' must be an array of tables ([[" + section + "]])");
  for (size_t k = 0; k < a->size(); ++k) {
    const toml::table& sub = *(*a)[k].as_table();
    Section s(parent.file(), sub, section, prefix + "[" + std::to_string(k) + "]", subs);
    f(s, sub, k);
    s.finish();
  }
}

int32_t material_index(const Scenario& sc, Section& s, std::string_view key,
                       const std::string& name) {
  for (size_t m = 0; m < sc.materials.size(); ++m)
    if (sc.materials[m].name == name) return static_cast<int32_t>(m);
  std::string known;
  for (const auto& m : sc.materials) known += (known.empty() ? "" : ", ") + m.name;
  s.fail(key, "no material of that name; defined: " + known);
}

// The opt-in terms of a [[pair]] (contact/extended_law.h): each checked against the rest.
void read_extended_terms(Section& s, PairSpec& p) {
  const bool bonds = p.rule != contact::BondRule::kNone;
  p.rolling_friction = s.number("rolling_friction");
  p.rolling_stiffness = s.number("rolling_stiffness");
  const std::string on = s.string("rolling_contacts", "all");
  if (on != "all" && on != "unbonded") s.fail("rolling_contacts", "allowed values: \"all\", \"unbonded\"");
  p.rolling_on = on == "all" ? contact::RollingOn::kAll : contact::RollingOn::kUnbonded;
  for (const char* k : {"rolling_stiffness", "rolling_contacts"})
    if (s.has(k) && !(p.rolling_friction > 0.0)) s.fail(k, "only with rolling_friction > 0");
  p.bond_range = s.number("bond_range");
  if (p.bond_range > 0.0 && !bonds) s.fail("bond_range", "an interaction range needs a bond_rule");
  const std::string model = s.string("bond_model", "point");
  if (model != "point" && model != "flat_joint")
    s.fail("bond_model", "allowed values: \"point\", \"flat_joint\"");
  if (model == "flat_joint" && !bonds) s.fail("bond_model", "a flat joint needs a bond_rule");
  if (model == "flat_joint") {
    p.flat_joint_elements = static_cast<int32_t>(s.integer("flat_joint_elements"));
    p.flat_joint_radius = s.number("flat_joint_radius");
  } else {
    for (const char* k : {"flat_joint_elements", "flat_joint_radius"})
      if (s.has(k)) s.fail(k, "only with bond_model = \"flat_joint\"");
  }
  const std::string dmin = s.string("bond_diameter", "pair");
  if (dmin != "pair" && dmin != "sample") s.fail("bond_diameter", "allowed values: \"pair\", \"sample\"");
  p.bond_sample_diameter = dmin == "sample";
}

contact::BondRule parse_rule(Section& s, const std::string& v) {
  if (v == "none") return contact::BondRule::kNone;
  if (v == "pfc") return contact::BondRule::kPfc;
  if (v == "law1") return contact::BondRule::kLaw1;
  if (v == "law2") return contact::BondRule::kLaw2;
  if (v == "law3") return contact::BondRule::kLaw3;
  s.fail("bond_rule", "unknown rule; allowed: none, pfc, law1, law2, law3");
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
    throw InputError(name + ":" + std::to_string(ln) + ": " + msg + " (referenced by " +
                     s.file() + ", " + s.path("file") + ")");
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
      size_t used = 0;
      try {
        v[k] = std::stod(f[k], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || f[k].find_first_not_of(" \t", used) != std::string::npos ||
          !std::isfinite(v[k]))
        bad(std::string("field ") + "xyr"[k] + " = '" + f[k] + "' is not a finite number");
    }
    for (int k = 0; k < 2; ++k)
      if (std::abs(v[k]) > 1e9)
        bad(std::string("field ") + "xy"[k] + " = " + f[k] + " m out of range; allowed [-1e9, 1e9]");
    if (!(v[2] > 0.0) || v[2] > 1e6)
      bad("radius r = " + f[2] + " m out of range; allowed (0, 1e6]");
    std::string mat = f[3];
    mat.erase(std::remove(mat.begin(), mat.end(), ' '), mat.end());
    int32_t m = -1;
    for (size_t k = 0; k < sc.materials.size(); ++k)
      if (sc.materials[k].name == mat) m = static_cast<int32_t>(k);
    if (m < 0) bad("unknown material '" + mat + "'");
    DiscSpec d{v[0], v[1], v[2], m, 0.0, 0.0, 0.0, {}};
    d.origin = name + ":" + std::to_string(ln) + ": row of " + s.path("file") + " (" + s.file() +
               ")";
    sc.discs.push_back(d);
  }
}

void check_overlaps(const Scenario& sc) {
  // Discs overlapping by more than half the smaller radius are almost surely a mistake
  // (a duplicated row, wrong units): they would explode at the first step.
  core::Particles p;
  std::vector<std::string> origin;
  for (const auto& d : sc.discs) {
    p.add_disc(d.x, d.y, d.r, 1.0, 0);
    origin.push_back(d.origin);
  }
  for (size_t c = 0; c < sc.clusters.size(); ++c)
    for (size_t k = 0; k < sc.clusters[c].r.size(); ++k) {
      const size_t i = p.add_disc(sc.clusters[c].x[k], sc.clusters[c].y[k], sc.clusters[c].r[k],
                                  1.0, 0);
      p.body[i] = static_cast<int32_t>(c);
      origin.push_back(sc.file + ": cluster[" + std::to_string(c) + "]");
    }
  contact::NeighbourFinder f;
  std::vector<int32_t> pi, pj;
  f.build(p, 0.0, pi, pj);
  for (size_t k = 0; k < pi.size(); ++k) {
    const int32_t i = pi[k], j = pj[k];
    const double d = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
    const double ov = p.r[i] + p.r[j] - d;
    const double allowed = 0.5 * std::min(p.r[i], p.r[j]);
    if (ov > allowed * (1.0 + 1e-9))
      throw InputError(origin[j] + " at (" + fmt(p.x[j]) + ", " + fmt(p.y[j]) + "), r " +
                       fmt(p.r[j]) + " m, overlaps " + origin[i] + " at (" + fmt(p.x[i]) +
                       ", " + fmt(p.y[i]) + "), r " + fmt(p.r[i]) + " m, by " + fmt(ov) +
                       " m; allowed overlap: up to half the smaller radius, " + fmt(allowed) +
                       " m (duplicate definition?)");
  }
}

// Does a disc at c (radius r) moving along the unit direction u meet a wall? A line wall
// that faces against u holds everything on its side; a segment holds the disc when it
// crosses the strip of half-width r swept ahead of the disc.
bool held_by_a_wall(const std::vector<core::Wall>& walls, core::Vec2 c, double r, core::Vec2 u) {
  using core::dot;
  const core::Vec2 v{-u.y, u.x};
  const double w = r + 1e-9 * (1.0 + std::abs(c.x) + std::abs(c.y));
  for (const auto& wall : walls) {
    if (wall.kind == core::WallKind::kLine) {
      if (dot(wall.normal, u) < 0.0 && dot(c - wall.p0, wall.normal) >= -w) return true;
      continue;
    }
    const double sa = dot(wall.p0 - c, v), sb = dot(wall.p1 - c, v);
    const double ta = dot(wall.p0 - c, u), tb = dot(wall.p1 - c, u);
    // the part of the segment (parameter l in [0, 1]) with |s(l)| <= w
    double l0 = 0.0, l1 = 1.0;
    if (sa == sb) {
      if (std::abs(sa) > w) continue;
    } else {
      double la = (-w - sa) / (sb - sa), lb = (w - sa) / (sb - sa);
      if (la > lb) std::swap(la, lb);
      l0 = std::max(l0, la);
      l1 = std::min(l1, lb);
      if (l0 > l1) continue;
    }
    if (std::max(ta + l0 * (tb - ta), ta + l1 * (tb - ta)) > -w) return true;
  }
  return false;
}

// Under gravity, every particle (and every point of an ERDF box) must have a wall ahead
// of it in the direction of gravity: otherwise it falls for ever (walls that do not close
// the sample), which the run would only find out when the particle leaves the model.
void check_supported(const Scenario& sc) {
  const double g = std::hypot(sc.gravity.x, sc.gravity.y);
  if (g == 0.0 || sc.lab.enabled) return;
  const core::Vec2 u{sc.gravity.x / g, sc.gravity.y / g};
  const std::string gravity = "[" + fmt(sc.gravity.x) + ", " + fmt(sc.gravity.y) + "]";
  const std::string advice = "; add a [[wall]] under it, or set [simulation] gravity_m_per_s2 = "
                             "[0, 0] (walls that do not close the sample)";
  for (const auto& d : sc.discs)
    if (!held_by_a_wall(sc.walls, {d.x, d.y}, d.r, u))
      throw InputError(d.origin + " at (" + fmt(d.x) + ", " + fmt(d.y) +
                       ") m meets no wall when it falls along gravity_m_per_s2 = " + gravity +
                       advice);
  for (size_t c = 0; c < sc.clusters.size(); ++c)
    for (size_t k = 0; k < sc.clusters[c].r.size(); ++k)
      if (!held_by_a_wall(sc.walls, {sc.clusters[c].x[k], sc.clusters[c].y[k]}, sc.clusters[c].r[k], u))
        throw InputError(sc.file + ": cluster[" + std::to_string(c) + "] at (" +
                         fmt(sc.clusters[c].x[k]) + ", " + fmt(sc.clusters[c].y[k]) +
                         ") m meets no wall when it falls along gravity_m_per_s2 = " + gravity +
                         advice);
  for (const auto& e : sc.erdf) {
    const core::Vec2 lo = e.spec.lo, hi = e.spec.hi;
    const core::Vec2 corner[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
    for (int side = 0; side < 4; ++side)
      for (int k = 0; k <= 64; ++k) {
        const core::Vec2 a = corner[side], b = corner[(side + 1) % 4];
        const core::Vec2 q = a + (k / 64.0) * (b - a);
        if (!held_by_a_wall(sc.walls, q, 0.0, u))
          throw InputError(e.where + ": the particles generated in its box, at (" + fmt(q.x) +
                           ", " + fmt(q.y) + ") m, meet no wall when they fall along "
                           "gravity_m_per_s2 = " + gravity + advice);
      }
  }
}

void read_lab(Scenario& sc, Section& s) {
  LabSpec& L = sc.lab;
  L.enabled = true;
  sc.gravity = {0.0, 0.0};
  for (const auto& t : s.name_list("tests")) {
    LabTest k;
    if (t == "biaxial") k = LabTest::kBiaxial;
    else if (t == "unconfined") k = LabTest::kUnconfined;
    else if (t == "tension") k = LabTest::kTension;
    else if (t == "brazilian") k = LabTest::kBrazilian;
    else s.fail("tests", "unknown test \"" + t +
                             "\"; allowed: \"biaxial\", \"unconfined\", \"tension\", \"brazilian\"");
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
    s.fail_at(s.table_line(), "[lab] tests one sample: exactly one [[erdf]] and no other "
                              "particles (found " + std::to_string(sc.erdf.size()) +
                              " [[erdf]], " + std::to_string(sc.discs.size() + sc.clusters.size()) +
                              " other particles)");
  const bool needs_discs =
      std::find(L.tests.begin(), L.tests.end(), LabTest::kTension) != L.tests.end() ||
      std::find(L.tests.begin(), L.tests.end(), LabTest::kBrazilian) != L.tests.end();
  if (needs_discs && sc.erdf[0].spec.clusters)
    s.fail("tests", "\"tension\" and \"brazilian\" need a sample of discs (a cohesive "
                    "material); the [[erdf]] sample is of clusters");
  const auto& g = sc.erdf[0].spec;
  if (std::find(L.tests.begin(), L.tests.end(), LabTest::kBrazilian) != L.tests.end() &&
      std::abs((g.hi.x - g.lo.x) - (g.hi.y - g.lo.y)) > 1e-9 * (g.hi.x - g.lo.x))
    s.fail("tests", "\"brazilian\" carves a disc from a square sample: the [[erdf]] box is " +
                        fmt(g.hi.x - g.lo.x) + " x " + fmt(g.hi.y - g.lo.y) + " m");
}

Scenario parse(const toml::table& root, const std::string& file, const std::string& base_dir,
               std::optional<uint64_t> seed) {
  Scenario sc;
  sc.file = file;
  Section top(file, root, "", "",
              {"simulation", "material", "pair", "disc", "particles_csv", "cluster", "hex_block",
               "erdf", "wall", "stage", "cap_cover", "lab"});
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
        s.fail("gravity_m_per_s2", "a [lab] test runs without gravity (an element test of the "
                                   "material): remove the key or give [0, 0]");
    }
    sc.reorder_every = static_cast<int>(s.integer("reorder_every"));
    s.finish();
  }
  if (seed) sc.seed = *seed;
  if (!root.get("material")) top.fail_at(1, "missing required section [[material]]");
  each_table(top, root, "material", "material", [&](Section& s, const toml::table&, size_t) {
    core::Material m;
    m.name = s.string("name");
    for (const auto& o : sc.materials)
      if (o.name == m.name) s.fail("name", "duplicate material name");
    m.density = s.number("density_kg_per_m3");
    m.kn = s.number("kn_N_per_m");
    m.ks = s.number("ks_N_per_m");
    m.mu = s.number("mu");
    sc.materials.push_back(m);
  });
  each_table(top, root, "pair", "pair", [&](Section& s, const toml::table& t, size_t) {
    PairSpec p;
    p.line = static_cast<int>(t.source().begin.line);
    const auto names = s.string_list("materials", 2);
    p.a = material_index(sc, s, "materials", names[0]);
    p.b = material_index(sc, s, "materials", names[1]);
    for (const auto& o : sc.pairs)
      if ((o.a == p.a && o.b == p.b) || (o.a == p.b && o.b == p.a))
        s.fail("materials", "this pair is already defined at line " + std::to_string(o.line));
    const std::string stiff = s.string("stiffness", "series");
    if (stiff != "series" && stiff != "contact")
      s.fail("stiffness", "allowed values: \"series\", \"contact\"");
    p.contact_stiffness = stiff == "contact";
    if (p.contact_stiffness) {
      if (!s.has("kn_N_per_m") || !s.has("ks_N_per_m"))
        s.fail("stiffness", "\"contact\" needs kn_N_per_m and ks_N_per_m");
      p.kn = s.number("kn_N_per_m");
      p.ks = s.number("ks_N_per_m");
    } else if (s.has("kn_N_per_m") || s.has("ks_N_per_m")) {
      s.fail(s.has("kn_N_per_m") ? "kn_N_per_m" : "ks_N_per_m",
             "only with stiffness = \"contact\" (series stiffness comes from the materials)");
    }
    p.mu = s.opt_number("mu");
    p.rule = parse_rule(s, s.string("bond_rule", "none"));
    p.an = s.number("an_N_per_m");
    p.as = s.number("as_N_per_m");
    if (p.rule == contact::BondRule::kNone && (p.an > 0.0 || p.as > 0.0))
      s.fail(p.an > 0.0 ? "an_N_per_m" : "as_N_per_m",
             "bond strengths need a bond_rule (pfc, law1, law2, law3)");
    p.damping_ratio = s.number("damping_ratio");
    read_extended_terms(s, p);
    sc.pairs.push_back(p);
  });
  each_table(top, root, "disc", "disc", [&](Section& s, const toml::table& t, size_t) {
    DiscSpec d{s.number("x_m"), s.number("y_m"), s.number("r_m"),
               material_index(sc, s, "material", s.string("material")), 0.0, 0.0, 0.0, {}};
    d.origin = file + ":" + std::to_string(t.source().begin.line) + ": " + s.where();
    d.vx = s.number("vx_m_per_s");
    d.vy = s.number("vy_m_per_s");
    d.omega = s.number("omega_rad_per_s");
    sc.discs.push_back(d);
  });
  each_table(top, root, "particles_csv", "particles_csv",
             [&](Section& s, const toml::table&, size_t) {
               read_csv(sc, s, s.string("file"), base_dir);
             });
  each_table(top, root, "hex_block", "hex_block", [&](Section& s, const toml::table&, size_t k) {
    const int32_t m = material_index(sc, s, "material", s.string("material"));
    const core::Vec2 o = s.vec2("origin_m").value_or(core::Vec2{});
    const auto nx = s.integer("nx"), ny = s.integer("ny");
    if (nx * ny > 50'000'000) s.fail("ny", "nx * ny above 5e7 discs");
    const std::string where = file + ":" + std::to_string(s.table_line()) + ": " + s.where();
    for (const auto& d : generate::hex_block(o, static_cast<int>(nx), static_cast<int>(ny),
                                             s.number("r_m"), s.number("jitter"),
                                             sc.seed * 1000003ull + k)) {
      sc.discs.push_back({d.centre.x, d.centre.y, d.r, m, 0.0, 0.0, 0.0, where});
    }
  });
  each_table(top, root, "cluster", "cluster", [&](Section& s, const toml::table&, size_t) {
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
  });
  each_table(top, root, "erdf", "erdf", [&](Section& s, const toml::table&, size_t k) {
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
    g.diameter_ratio = s.number("diameter_ratio");
    g.clusters = s.boolean("clusters");
    g.cluster_ratio = s.number("cluster_ratio");
    g.cluster_size_ratio = s.number("cluster_size_ratio");
    g.stress_Pa = s.number("stress_Pa");
    g.max_steps = s.integer("max_steps");
    g.porosity_tolerance = s.number("porosity_tolerance");
    if (g.porosity_tolerance >= g.porosity)
      s.fail("porosity_tolerance",
             "must be below the target porosity (porosity = " + fmt(g.porosity) + ")");
    g.timestep_safety = s.number("timestep_safety");
    g.stable_ratio = s.number("stable_ratio");
    g.stabilise_steps = s.integer("stabilise_steps");
    g.seed = sc.seed * 1000003ull + 7919ull * (k + 1);
    sc.erdf.push_back(e);
  });
  each_table(top, root, "wall", "wall", [&](Section& s, const toml::table&, size_t) {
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
  });
  const bool lab = root.get("lab") != nullptr;
  if (!root.get("stage") && !lab) top.fail_at(1, "missing required section [[stage]]");
  if (lab && root.get("stage"))
    top.fail_at(static_cast<int>(root.get("stage")->source().begin.line),
                "[[stage]] with [lab]: the laboratory builds its own stages (remove [[stage]])");
  if (lab && root.get("wall"))
    top.fail_at(static_cast<int>(root.get("wall")->source().begin.line),
                "[[wall]] with [lab]: the laboratory places its own platens on the [[erdf]] box "
                "(remove [[wall]])");
  each_table(
      top, root, "stage", "stage",
      [&](Section& s, const toml::table& t, size_t) {
        StageSpec st;
        st.name = s.string("name");
        st.local_damping = s.number("local_damping");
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
      },
      {"bond", "wall"});
  if (const toml::node* n = root.get("cap_cover")) {
    if (!n->is_table()) top.fail("cap_cover", "must be a table [cap_cover]");
    Section s(file, *n->as_table(), "cap_cover", "cap_cover");
    auto& c = sc.cap_cover;
    c.enabled = true;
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
    c.crack_min_bonds = s.integer("crack_min_bonds");
    c.crack_link_diameters = s.number("crack_link_diameters");
    c.frame_every = s.number("frame_every_m");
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
    throw InputError(file + ":1: no particles: give [[disc]], [[particles_csv]], [[hex_block]], "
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
  sc.source_text = text;
  sc.base_dir = base_dir;
  sc.seed_override = seed;
  sc.overrides = overrides;
  return sc;
}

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
    const fs::path sp = fs::path(rel).is_absolute() ? fs::path(rel)
                                                    : fs::path(path).parent_path() / rel;
    if (!fs::exists(sp)) s.fail("scenario", "no such file: " + sp.string());
    c.scenario = read_scenario_file(sp.string());
    if (!c.scenario.lab.enabled) s.fail("scenario", "not a [lab] scenario: nothing to measure");
    c.material = material_index(c.scenario, s, "material", s.string("material"));
    auto names = s.string_list("pair", 2);
    if (names.empty()) names = {c.scenario.materials[c.material].name,
                                c.scenario.materials[c.material].name};
    const int32_t a = material_index(c.scenario, s, "pair", names[0]);
    const int32_t b = material_index(c.scenario, s, "pair", names[1]);
    for (size_t k = 0; k < c.scenario.pairs.size(); ++k) {
      const auto& p = c.scenario.pairs[k];
      if ((p.a == a && p.b == b) || (p.a == b && p.b == a)) c.pair = static_cast<int32_t>(k);
    }
    c.max_evaluations = s.integer("max_evaluations");
    if (s.has("check_seeds")) {
      c.check_seeds.clear();
      for (int64_t v : s.integer_list("check_seeds")) c.check_seeds.push_back(static_cast<uint64_t>(v));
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
      s.fail("quantity", "unknown; allowed: young_modulus_MPa, poisson_ratio, peak_stress_kPa, "
                         "tensile_strength_kPa, brazilian_tensile_strength_kPa, cohesion_kPa, "
                         "friction_angle_deg");
    if (!measurable)
      s.fail("quantity", "the scenario's [lab] tests do not measure it (add the test to "
                         "lab.tests of " + c.scenario.file + ")");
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
    static const char* const kFree[] = {"kn", "ks", "an", "as", "mu", "rolling_friction",
                                        "rolling_stiffness", "bond_range", "flat_joint_radius"};
    if (std::find(std::begin(kFree), std::end(kFree), f.parameter) == std::end(kFree))
      s.fail("parameter", "unknown; allowed: kn, ks, an, as, mu, rolling_friction, "
                          "rolling_stiffness, bond_range, flat_joint_radius");
    // a pair key: the calibrated pair must have it switched on (its range is the key's own)
    const io::PairSpec* pr = c.pair >= 0 ? &c.scenario.pairs[c.pair] : nullptr;
    if (f.parameter == "rolling_friction" || f.parameter == "rolling_stiffness") {
      if (!pr || !(pr->rolling_friction > 0.0))
        s.fail("parameter", "rolling resistance needs rolling_friction > 0 in the calibrated "
                            "[[pair]] of " + c.scenario.file);
    }
    if (f.parameter == "bond_range" && (!pr || pr->rule == contact::BondRule::kNone))
      s.fail("parameter", "an interaction range needs a [[pair]] with a bond_rule for the "
                          "calibrated pair in " + c.scenario.file);
    if (f.parameter == "flat_joint_radius" && (!pr || pr->flat_joint_elements == 0))
      s.fail("parameter", "a flat joint's radius needs bond_model = \"flat_joint\" in the "
                          "calibrated [[pair]] of " + c.scenario.file);
    if ((f.parameter == "an" || f.parameter == "as") &&
        (c.pair < 0 || c.scenario.pairs[c.pair].rule == contact::BondRule::kNone))
      s.fail("parameter", "a bond strength needs a [[pair]] with a bond_rule for the "
                          "calibrated pair in " + c.scenario.file);
    if ((f.parameter == "kn" || f.parameter == "ks") && c.pair >= 0 &&
        c.scenario.pairs[c.pair].contact_stiffness)
      s.fail("parameter", "the pair gives contact stiffnesses (stiffness = \"contact\"): "
                          "calibrating the material's kn would not change them");
    f.lo = s.number("lo");
    f.hi = s.number("hi");
    if (!(f.hi > f.lo)) s.fail("hi", "must be above lo = " + fmt(f.lo));
    if (const KeySpec* k = find_key("pair", f.parameter); k && f.hi > k->hi)
      s.fail("hi", "above the largest " + f.parameter + " of a [[pair]]; allowed " + range_text(*k));
    for (const auto& o : c.free)
      if (o.parameter == f.parameter) s.fail("parameter", "given twice");
    c.free.push_back(f);
  });
  top.finish();
  return c;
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
