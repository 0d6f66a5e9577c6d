// claydem::field cover report -- report.txt of a cover run (the bursting test's plate, or a
// trapdoor or trough settling), written from the figures of its summary.json against the
// paper and the field (plate) or the centrifuge tests' limiting distortion (settlement).
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace claydem::field {

// `summary` the cover analysis' figures (CapCoverReport::finish), `barrier_line` the
// barrier tightness' line.
std::string cover_report_text(const nlohmann::json& summary, const std::string& barrier_line);

}  // namespace claydem::field
