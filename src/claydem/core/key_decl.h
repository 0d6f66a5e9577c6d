// claydem::core declared keys -- a number, integer or choice that a scenario sets on a
// value type (a material, a pair's law, a law's term), declared once: its key, its type
// and allowed range, its default, its line in the scenario reference, how it is read from
// and written to the value, and whether a lab calibration may free it. The key table and
// `claydem keys`, the scenario reader, the calibration's setters and the calibrated.toml
// writer all read these declarations (io/keys.cpp, io/scenario_reader.cpp,
// calibrate/run_calibration.cpp), so a key is written in one place.
#pragma once
#include <cstdint>
#include <span>
#include <string_view>

namespace claydem::core {

enum class ParamKind : uint8_t { kNumber, kInteger, kChoice };

template <class Owner>
struct KeyDecl {
  std::string_view key;
  ParamKind kind;
  double lo, hi;  // the allowed range (numbers and integers)
  bool lo_open, hi_open;
  double def;                 // the default when the key is not given
  std::string_view def_text;  // the default as the reference writes it
  std::string_view doc;
  std::span<const std::string_view> choices;  // kChoice: the allowed values
  double (*get)(const Owner&);                // a choice as the index of its value
  void (*set)(Owner&, double);
  bool calibratable;  // a [[free]] parameter of a lab calibration may vary it
  // Below: what a few keys need beyond the above (defaults fit a term's keys).
  bool required = false;
  // its name as a [[free]] parameter when not the key itself ("kn" for kn_N_per_m)
  std::string_view free_name = {};
  // whether the value holds it (an optional key: given, or left to a rule); nullptr:
  // always. A key the value does not hold is neither set by default nor written.
  bool (*holds)(const Owner&) = nullptr;

  std::string_view calibration_name() const {
    return calibratable ? (free_name.empty() ? key : free_name) : std::string_view{};
  }
  bool held_by(const Owner& o) const { return holds == nullptr || holds(o); }
};

}  // namespace claydem::core
