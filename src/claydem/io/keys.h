// claydem::io key table -- the single list of every scenario key: its section, type,
// whether it is required, its allowed range, default and meaning (the number and choice
// keys of materials, pair laws and their terms as scenario/law_keys.h and contact/terms/
// declare them). The reader validates
// against it (an unknown key is an error) and `claydem keys` prints it as the scenario
// reference (docs/scenario_reference.md is that output, checked by a test), so the
// reference cannot drift from the reader.
#pragma once
#include <limits>
#include <span>
#include <string>
#include <string_view>

namespace claydem::io {

enum class KeyType {
  kNumber,
  kInteger,
  kString,
  kBool,
  kVec2,
  kStringList,
  kTriples,
  kNameList,
  kNumberList,
  kIntegerList
};

struct KeySpec {
  std::string_view section;  // "simulation", "material", "stage.wall", ...
  std::string_view key;
  KeyType type;
  bool required;
  double lo, hi;              // allowed range for numbers / integers
  bool lo_open, hi_open;      // exclusive bounds
  double def;                 // default for numbers (when not required)
  std::string_view def_text;  // default as written in the reference ("" = none)
  std::string_view doc;
};

struct SectionSpec {
  std::string_view name;
  bool array;  // [[name]] (array of tables) or [name]
  bool required;
  std::string_view doc;
};

std::span<const KeySpec> key_table();
std::span<const SectionSpec> section_table();
const KeySpec* find_key(std::string_view section, std::string_view key);
// "(0, inf)", "[0, 1)", ...
std::string range_text(const KeySpec& k);
std::string key_reference_markdown();

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace claydem::io
