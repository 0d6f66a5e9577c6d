#include "claydem/io/law_toml.h"

#include <charconv>
#include <cstdint>
#include <sstream>

#include "claydem/contact/term_params.h"
#include "claydem/scenario/law_keys.h"

namespace claydem::io {

namespace {

// "key = value\n" of a declared key the value holds (core/key_decl.h).
template <class Owner>
void write_declared(std::ostream& t, const Owner& o, const core::KeyDecl<Owner>& k) {
  if (!k.held_by(o)) return;
  const double v = k.get(o);
  t << k.key << " = ";
  if (k.kind == core::ParamKind::kChoice)
    t << '"' << k.choices[static_cast<size_t>(v)] << "\"\n";
  else if (k.kind == core::ParamKind::kInteger)
    t << static_cast<int64_t>(v) << "\n";
  else
    t << shortest_double(v) << "\n";
}

}  // namespace

std::string shortest_double(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string material_toml(const core::Material& m) {
  std::ostringstream t;
  t << "[[material]]\nname = \"" << m.name << "\"\n";
  for (const auto& k : scenario::material_keys()) write_declared(t, m, k);
  return t.str();
}

std::string pair_toml(const scenario::Scenario& sc, const scenario::PairSpec& p) {
  std::ostringstream t;
  t << "[[pair]]\nmaterials = [\"" << sc.materials[p.a].name << "\", \"" << sc.materials[p.b].name
    << "\"]\n";
  for (const auto& k : scenario::pair_law_keys()) write_declared(t, p, k);
  contact::for_each_term(p.terms, [&](const auto& term) {
    if (!term.active()) return;
    for (const auto& k : term.params()) write_declared(t, term, k);
  });
  return t.str();
}

}  // namespace claydem::io
