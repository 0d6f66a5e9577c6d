// claydem::contact term parameters by key -- the declared parameters of a law's terms
// (law_term.h, laws.h) looked up by their [[pair]] key, for the key table, the calibration's
// setters and the calibrated.toml writer.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "claydem/contact/laws.h"

namespace claydem::contact {

// f(term, param) for every declared parameter of every term of t, in the registry's order.
template <class Terms, class F>
void for_each_term_param(Terms& t, F&& f) {
  for_each_term(t, [&](auto& term) {
    for (const auto& p : term.params()) f(term, p);
  });
}

// The keys a lab calibration may free.
inline std::vector<std::string_view> calibratable_term_keys() {
  std::vector<std::string_view> keys;
  const LawTerms t;
  for_each_term_param(t, [&](const auto&, const auto& p) {
    if (p.calibratable) keys.push_back(p.key);
  });
  return keys;
}

// The value of the parameter `key` (a choice as its index), if a term declares it.
inline std::optional<double> term_param(const LawTerms& t, std::string_view key) {
  std::optional<double> v;
  for_each_term_param(t, [&](const auto& term, const auto& p) {
    if (p.key == key) v = p.get(term);
  });
  return v;
}

// Sets the parameter `key`; false if no term declares it.
inline bool set_term_param(LawTerms& t, std::string_view key, double v) {
  bool found = false;
  for_each_term_param(t, [&](auto& term, const auto& p) {
    if (p.key == key) {
      p.set(term, v);
      found = true;
    }
  });
  return found;
}

// What a calibration that frees `key` needs of the pair's law, in words ("flat joint
// needs bond_model = \"flat_joint\""), or "" when it has it: the term switched on, or,
// for the switch of a term that needs a bond, a bond_rule.
inline std::string term_param_requirement(const LawTerms& t, std::string_view key, bool bonds) {
  std::string need;
  for_each_term(t, [&](const auto& term) {
    using Term = std::remove_cvref_t<decltype(term)>;
    const auto params = term.params();
    for (size_t k = 0; k < params.size(); ++k) {
      if (params[k].key != key) continue;
      const bool by_bond = k == 0 && Term::kNeedsBond;
      if (by_bond ? !bonds : !term.active())
        need = std::string(Term::kName) + " needs " +
               std::string(by_bond ? "a bond_rule" : Term::kOnText);
    }
  });
  return need;
}

// The calibration hints of the active terms (law_term.h's SteeredTarget).
inline std::vector<SteeredTarget> steered_targets(const LawTerms& t) {
  std::vector<SteeredTarget> s;
  for_each_term(t, [&](const auto& term) {
    using Term = std::remove_cvref_t<decltype(term)>;
    if constexpr (requires { Term::kSteers; })
      if (term.active()) s.push_back(Term::kSteers);
  });
  return s;
}

}  // namespace claydem::contact
