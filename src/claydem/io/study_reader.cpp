// claydem::io::read_study_file (io/study_reader.h): the [study] table, its [[study.axis]]
// tables, then every grid point of the stage scenario read once.
#include "claydem/io/study_reader.h"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "claydem/io/scenario_reader.h"
#include "claydem/io/toml_section.h"

namespace claydem::io {

using namespace toml_read;

namespace {

// A TOML number as the text of a --set value: an integer as written, a float as the
// shortest text that reads back as the same double, and still a float (1.0, not 1).
std::string value_text(const toml::node& n) {
  if (const auto i = n.value_exact<int64_t>(); i && n.is_integer()) return std::to_string(*i);
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, n.value<double>().value());
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// Each axis' label: the shortest tail of its key (whole dotted parts) that no other
// axis' key ends with, so that run names stay short and unique.
void label_axes(std::vector<StudyAxisSpec>& axes) {
  auto tail = [](const std::string& key, size_t parts) {
    size_t at = key.size();
    for (size_t k = 0; k < parts && at != std::string::npos && at > 0; ++k)
      at = key.rfind('.', at - 1);
    return at == std::string::npos ? key : key.substr(at + 1);
  };
  for (auto& a : axes)
    for (size_t parts = 1;; ++parts) {
      a.label = tail(a.key, parts);
      bool unique = a.label == a.key;
      if (!unique) {
        unique = true;
        for (const auto& o : axes)
          if (&o != &a && tail(o.key, parts) == a.label) unique = false;
      }
      if (unique) break;
    }
}

// The axis whose --set argument the scenario's message names (-1: none of them).
int axis_named(const StudySpec& st, size_t p, const std::string& msg) {
  const std::vector<std::string> ov = st.overrides(p);
  for (size_t a = 0; a < ov.size(); ++a)
    if (msg.find(std::string(kOverridePrefix) + ov[a]) != std::string::npos)
      return static_cast<int>(a);
  return -1;
}

}  // namespace

StudySpec read_study_file(const std::string& path) {
  toml::table root = parse_toml_file(path, "study file");
  StudySpec st;
  st.file = path;
  Section top(path, root, "", "", {"study"});
  const toml::node* n = root.get("study");
  if (!n) top.fail_at(1, "missing required section [study]");
  if (!n->is_table()) top.fail("study", "must be a table [study]");
  toml::table& t = *root.get_as<toml::table>("study");
  // `seeds = []` is the default: taken out before the keys are read
  if (const toml::array* a = t.get_as<toml::array>("seeds"); a && a->empty()) t.erase("seeds");
  Section s(path, t, "study", "study", {"axis"});
  namespace fs = std::filesystem;
  const std::string rel = s.string("scenario");
  const fs::path sp =
      fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(path).parent_path() / rel;
  if (!fs::is_regular_file(sp)) s.fail("scenario", "no such file: " + sp.string());
  st.scenario = sp.lexically_normal().string();
  if (s.has("set")) {
    st.sets = s.name_list("set");
    for (const auto& o : st.sets)
      if (o.find('=') == std::string::npos || o.front() == '=')
        s.fail("set", "\"" + o + "\" is not KEY=VALUE");
  }
  Scenario sc;
  try {
    sc = read_scenario_file(st.scenario, std::nullopt, st.sets);
  } catch (const InputError& e) {
    s.fail("scenario", std::string("the scenario is not valid: ") + e.what());
  }
  if (sc.lab.enabled)
    s.fail("scenario", "a [lab] scenario: a study runs a stage scenario ([[stage]] list)");
  // seeds: none (or []) is the scenario's own seed
  if (s.has("seeds")) {
    for (int64_t v : s.integer_list("seeds")) {
      if (std::find(st.seeds.begin(), st.seeds.end(), static_cast<uint64_t>(v)) != st.seeds.end())
        s.fail("seeds", "seed " + std::to_string(v) + " given twice");
      st.seeds.push_back(static_cast<uint64_t>(v));
    }
  }
  if (st.seeds.empty()) {
    st.seeds = {sc.seed};
    st.own_seed = true;
  }
  st.outputs = s.name_list("outputs");
  for (size_t k = 0; k < st.outputs.size(); ++k) {
    if (st.outputs[k].empty() || st.outputs[k].front() == '.' || st.outputs[k].back() == '.')
      s.fail("outputs", "\"" + st.outputs[k] + "\" is not a summary.json key");
    for (size_t j = 0; j < k; ++j)
      if (st.outputs[j] == st.outputs[k]) s.fail("outputs", st.outputs[k] + " given twice");
    check_summary_path(s, "outputs", st.outputs[k], sc, false);
  }
  st.chart = s.has("chart") ? s.name_list("chart") : st.outputs;
  for (const auto& c : st.chart)
    if (std::find(st.outputs.begin(), st.outputs.end(), c) == st.outputs.end())
      s.fail("chart", "\"" + c + "\" is not one of the outputs");
  if (!t.get("axis")) s.fail_at(s.table_line(), "missing required [[study.axis]] (one to three)");
  each_table(s, t, "axis", "study.axis", [&](Section& a, const toml::table& at, size_t k) {
    if (k >= 3)
      a.fail_at(a.table_line(), "study.axis[" + std::to_string(k) +
                                    "]: a fourth [[study.axis]]; allowed one to three axes");
    StudyAxisSpec ax;
    ax.line = a.table_line();
    ax.key = a.string("key");
    if (ax.key.empty() || ax.key.find_first_of("= \t") != std::string::npos)
      a.fail("key", "not a --set address (dotted keys, e.g. stage.lift.max_steps)");
    if (ax.key == "simulation.seed")
      a.fail("key", "the seed is not an axis: give [study] seeds = [...]");
    for (const auto& o : st.axes)
      if (o.key == ax.key) a.fail("key", "the same key as another axis");
    ax.values = a.number_list("values");
    for (const auto& e : *at.get("values")->as_array()) ax.text.push_back(value_text(e));
    for (size_t i = 0; i < ax.values.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (ax.values[i] == ax.values[j]) a.fail("values", "value " + ax.text[i] + " given twice");
    st.axes.push_back(std::move(ax));
  });
  s.finish();
  top.finish();
  label_axes(st.axes);
  // every grid point, read once (with the first seed): nothing runs before all of them read
  for (size_t p = 0; p < st.points(); ++p) {
    try {
      read_scenario_file(st.scenario, st.seeds[0], st.run_overrides(p));
    } catch (const InputError& e) {
      const int a = axis_named(st, p, e.what());
      std::string point;
      for (const auto& o : st.overrides(p)) point += (point.empty() ? "" : ", ") + o;
      if (a >= 0) {
        const StudyAxisSpec& ax = st.axes[a];
        throw InputError(path + ":" + std::to_string(ax.line) + ": study.axis[" +
                         std::to_string(a) + "] key = \"" + ax.key + "\", value " +
                         st.overrides(p)[a].substr(ax.key.size() + 1) +
                         ": the scenario refuses it: " + e.what());
      }
      throw InputError(path + ":" + std::to_string(s.table_line()) + ": grid point (" + point +
                       "): the scenario refuses it: " + e.what());
    }
  }
  return st;
}

}  // namespace claydem::io
