// claydem::io scenario reader -- TOML (toml++) to a validated Scenario.
//
// Every key is checked against the key table (io/keys.h): unknown keys, missing required
// keys, wrong types, values outside their allowed range, unknown names, duplicate
// definitions and discs overlapping by more than half the smaller radius all throw
// InputError with a message "FILE:LINE: key = value: problem; allowed ..." naming the
// file, line, key, value and allowed range. Nothing is written by the reader.
#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "claydem/scenario/scenario.h"

namespace claydem::io {

// `seed`, when given, replaces [simulation].seed (every random draw derives from it).
// `overrides` are the command line's --set KEY=VALUE, applied in order to the parsed file
// before it is checked (a key replaced or added; KEY a dotted path, an entry of an array of
// tables named by its name or index: stage.lift.max_time_s=2), so that they are checked
// as the file's own keys; messages about them name the --set argument.
scenario::Scenario read_scenario_file(const std::string& path, std::optional<uint64_t> seed = {},
                                      const std::vector<std::string>& overrides = {});
// `name` is used in messages; relative CSV paths are resolved against `base_dir`.
scenario::Scenario read_scenario_text(const std::string& text, const std::string& name,
                                      const std::string& base_dir = ".",
                                      std::optional<uint64_t> seed = {},
                                      const std::vector<std::string>& overrides = {});

// A calibration targets file; its scenario is read too (relative to the file).
scenario::CalibrationSpec read_calibration_file(const std::string& path);

}  // namespace claydem::io
