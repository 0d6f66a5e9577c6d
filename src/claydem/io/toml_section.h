// claydem::io::toml_read -- the pieces of the TOML readers (scenario_reader.cpp,
// calibration_reader.cpp): a Section of a file that checks each key against the key table
// (io/keys.h) as it is read and fails with "FILE:LINE: key = value: problem; allowed ...",
// the iteration over arrays of tables, the formatting of values in messages, and the names
// of materials resolved to indices. Internal to io/.
#pragma once
#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "claydem/io/keys.h"
#include "claydem/io/nearest_name.h"
#include "claydem/scenario/scenario.h"
#include "claydem/scenario/summary_keys.h"

namespace claydem::io::toml_read {

using namespace claydem::scenario;

inline std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

inline std::string node_text(const toml::node& n) {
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
  } else if (n.is_integer())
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
inline double as_double(const toml::node& n) {
  if (const auto i = n.value_exact<int64_t>()) return static_cast<double>(*i);
  return n.value<double>().value();
}

// A value given on the command line (--set KEY=VALUE) is parsed with the source name
// "--set KEY=VALUE": messages about it name that, not a line of the file.
constexpr std::string_view kOverridePrefix = "--set ";
inline const std::string* override_of(const toml::node* n) {
  if (!n || !n->source().path) return nullptr;
  const std::string& p = *n->source().path;
  return p.compare(0, kOverridePrefix.size(), kOverridePrefix) == 0 ? &p : nullptr;
}

// Where the readers put warnings (a value far outside the physical range of its unit): the
// scenario being read (parse() points it at Scenario::warnings for the time it reads).
inline thread_local std::vector<std::string>* reader_warnings = nullptr;

// A number legal for its key but far outside the range its unit makes physical: the warning
// naming the unit ("" when none).
inline std::string unit_warning(std::string_view key, double v) {
  auto ends = [&](std::string_view suffix) {
    return key.size() >= suffix.size() && key.substr(key.size() - suffix.size()) == suffix;
  };
  if (ends("_kg_per_m3") && (v < 100.0 || v > 25000.0))
    return std::string("far ") + (v < 100.0 ? "below" : "above") +
           " the densities of soils, rocks and metals (100 to 25000 kg/m3): the unit is kg/m3" +
           (v < 100.0 && v > 0.5 ? " (a value in g/cm3 is 1000 times smaller)" : "");
  if ((key == "kn_N_per_m" || key == "ks_N_per_m") && v > 0.0 && v < 1.0)
    return "a contact stiffness under 1 N/m (per metre of thickness): the unit is N/m, "
           "a clay's is about 1e6 to 1e9";
  return {};
}

class Section {
 public:
  Section(const std::string& file, const toml::table& t, std::string section, std::string where,
          std::vector<std::string> subsections = {})
      : file_(file),
        t_(t),
        sec_(std::move(section)),
        where_(std::move(where)),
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
  // Keys of another section this table accepts too, as written there (a [[cover.layer]]
  // takes the generation keys of [[erdf]]).
  void borrow(std::string section, std::vector<std::string> keys) {
    borrowed_section_ = std::move(section);
    borrowed_ = std::move(keys);
  }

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
    if (reader_warnings) {
      const std::string w = unit_warning(key, v);
      if (!w.empty()) {
        const std::string* o = override_of(n);
        reader_warnings->push_back(file_ +
                                   (o ? ": " + *o : ":" + std::to_string(n->source().begin.line)) +
                                   ": key '" + path(key) + "' = " + fmt(v) + ": " + w);
      }
    }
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
      if constexpr (std::is_same_v<T, std::string>)
        return e.is_string();
      else if constexpr (std::is_same_v<T, int64_t>)
        return e.is_integer();
      else
        return e.is_number();
    };
    bool ok = a && !a->empty();
    if (ok)
      for (const auto& e : *a) ok = ok && fits(e);
    if (!ok) fail(key, std::string("must be a non-empty array of ") + what);
    for (const auto& e : *a) {
      const T v = e.value<T>().value();
      if constexpr (!std::is_same_v<T, std::string>) {
        const double d = static_cast<double>(v);
        if (!in_range(s, d))
          fail(key, "member " + fmt(d) + " out of range; allowed " + range_text(s));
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
      for (const auto& s : known_names()) allowed += (allowed.empty() ? "" : ", ") + s;
      if (find_key(sec_, key))
        fail_node(&v, "key '" + path(key) + "' does not apply here (see the other keys of " +
                          where_ + ")");
      const std::vector<std::string> near = nearest_names(key, known_names());
      fail_node(&v, "unknown key '" + path(key) + "'" +
                        (near.empty() ? "" : " (did you mean " + quoted_choices(near) + "?)") +
                        "; allowed keys: " + allowed);
    }
  }

 private:
  const KeySpec& spec(std::string_view key) const {
    const KeySpec* s = find_key(sec_, key);
    if (!s && std::find(borrowed_.begin(), borrowed_.end(), key) != borrowed_.end())
      s = find_key(borrowed_section_, key);
    if (!s) throw std::logic_error("key table lacks " + sec_ + "." + std::string(key));
    return *s;
  }
  const toml::node* get(std::string_view key, const KeySpec& s) {
    seen_.insert(std::string(key));
    const toml::node* n = t_.get(key);
    if (!n && s.required) {
      // a key of the table that is not a key and is close to the missing one: misspelt
      std::string hint;
      const std::vector<std::string> known = known_names();
      for (auto&& [k, v] : t_) {
        const std::string written(k.str());
        if (std::find(known.begin(), known.end(), written) != known.end()) continue;
        if (nearest_names(written, {std::string(key)}).empty()) continue;
        hint = "; the table has '" + written + "', which is not a key: did you mean '" +
               std::string(key) + "'?";
        break;
      }
      fail_at(table_line(),
              "missing required key '" + path(key) + "' (" + std::string(s.doc) + ")" + hint);
    }
    return n;
  }
  // the keys this table takes: its section's, its sub-sections, the borrowed ones
  std::vector<std::string> known_names() const {
    std::vector<std::string> out;
    for (const auto& s : key_table())
      if (s.section == sec_) out.emplace_back(s.key);
    for (const auto& s : subs_) out.push_back(s);
    for (const auto& s : borrowed_) out.push_back(s);
    return out;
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
  std::string borrowed_section_;
  std::vector<std::string> borrowed_;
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

inline int32_t material_index(const Scenario& sc, Section& s, std::string_view key,
                              const std::string& name) {
  for (size_t m = 0; m < sc.materials.size(); ++m)
    if (sc.materials[m].name == name) return static_cast<int32_t>(m);
  std::string known;
  for (const auto& m : sc.materials) known += (known.empty() ? "" : ", ") + m.name;
  s.fail(key, "no material of that name; defined: " + known);
}

// A TOML input file (a calibration targets or a study file) parsed; `what` names it in the
// message when it cannot be opened ("calibration file"), a syntax error gives its line.
inline toml::table parse_toml_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return toml::parse(ss.str(), path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) +
                     ": not valid TOML: " + std::string(e.description()));
  }
}

// The generation keys of an [[erdf]] sample (all but its box, count and material), read
// into `g`; a [[cover.layer]] reads them too.
inline void read_erdf_generation(Section& s, generate::ErdfSpec& g) {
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
}
inline const std::vector<std::string>& erdf_generation_keys() {
  static const std::vector<std::string> k = {
      "diameter_ratio", "clusters",       "cluster_ratio",      "cluster_size_ratio",
      "stress_Pa",      "max_steps",      "porosity_tolerance", "timestep_safety",
      "stable_ratio",   "stabilise_steps"};
  return k;
}
// (erdf_seed: scenario/scenario.h)

// A summary.json path of a study's output or a calibration's target (`key` of `s`): its
// first part must be a key the runs of `sc` write (scenario/summary_keys.h), else the nearest
// names; a calibration target (`number`) must lead to a number: not a text key, and into
// an object or array by a dotted path.
inline void check_summary_path(Section& s, std::string_view key, const std::string& path,
                               const scenario::Scenario& sc, bool number) {
  const std::string head = path.substr(0, path.find('.'));
  const std::vector<scenario::SummaryKey> keys = scenario::summary_keys(sc);
  const auto it = std::find_if(keys.begin(), keys.end(),
                               [&](const scenario::SummaryKey& k) { return k.name == head; });
  const std::string kind = sc.cap_cover.enabled ? (scenario::base_rises(sc.cap_cover.movement)
                                                       ? "a cap cover over a rising base"
                                                       : "a cover over a settling base")
                                                : "a stage run";
  if (it == keys.end()) {
    std::vector<std::string> names;
    for (const auto& k : keys) names.push_back(k.name);
    const std::vector<std::string> near = nearest_names(head, names);
    s.fail(key,
           "'" + head + "' is not a key of the summary.json that " + sc.file + " (" + kind +
               ") writes" +
               (near.empty() ? std::string("") : " (did you mean " + quoted_choices(near) + "?)") +
               "; its keys: claydem keys --summary " + sc.file);
  }
  if (!number) return;
  if (it->value == scenario::SummaryValue::kText)
    s.fail(key, "'" + head + "' is text, not a number: a target must be a number");
  if (it->value == scenario::SummaryValue::kContainer && path == head)
    s.fail(key, "'" + head +
                    "' is an object or an array: give a dotted path to a number in it (e.g. " +
                    "walls.1.force_N.1, energies_J.kinetic)");
}

// The opt-in terms of a [[pair]] (contact/extended_law.h): each checked against the rest.

}  // namespace claydem::io::toml_read
