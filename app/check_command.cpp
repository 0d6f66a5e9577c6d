#include "check_command.h"

#include <toml++/toml.h>

#include <cstdio>
#include <optional>

#include "claydem/io/number_text.h"
#include "claydem/io/scenario_reader.h"
#include "claydem/io/study_reader.h"
#include "claydem/scenario/input_error.h"
#include "claydem/scenario/summary_keys.h"

namespace claydem::app {

namespace {

enum class FileKind { kScenario, kStudy, kCalibration };

// What a file is, from its sections (a file TOML cannot parse: a scenario, whose reader
// says where it is broken).
FileKind kind_of(const std::string& path) {
  try {
    const toml::table root = toml::parse_file(path);
    if (root.get("study")) return FileKind::kStudy;
    if (root.get("calibration") || root.get("target")) return FileKind::kCalibration;
  } catch (const std::exception&) {
  }
  return FileKind::kScenario;
}

void check_scenario(const std::string& path, const std::vector<std::string>& sets) {
  const scenario::Scenario sc = io::read_scenario_file(path, std::nullopt, sets);
  for (const auto& w : sc.warnings) std::fprintf(stderr, "claydem: warning: %s\n", w.c_str());
  if (sc.cover.enabled) {
    const char* modes[] = {"plate", "trapdoor", "trough", "heave"};
    std::string layers;
    for (const auto& l : sc.cover.layers)
      layers += (layers.empty() ? "" : ", ") + l.name + " " + io::human(l.thickness) + " m (" +
                std::to_string(l.count) + ")";
    std::printf("%s: valid (cover, %s: layers bottom-up %s; %zu walls, %zu stages)\n", path.c_str(),
                modes[static_cast<int>(sc.cover.movement)], layers.c_str(), sc.walls.size(),
                sc.stages.size());
  } else if (sc.lab.enabled)
    std::printf("%s: valid (laboratory: %zu test kinds on one ERDF sample of %lld %s)\n",
                path.c_str(), sc.lab.tests.size(), static_cast<long long>(sc.erdf[0].spec.count),
                sc.erdf[0].spec.clusters ? "clusters" : "discs");
  else
    std::printf(
        "%s: valid (%zu discs, %zu clusters, %zu ERDF samples, %zu walls, %zu "
        "stages)\n",
        path.c_str(), sc.discs.size(), sc.clusters.size(), sc.erdf.size(), sc.walls.size(),
        sc.stages.size());
}

}  // namespace

void check_file(const std::string& path, const std::vector<std::string>& sets) {
  const FileKind kind = kind_of(path);
  if (kind != FileKind::kScenario && !sets.empty())
    throw scenario::InputError(path +
                               ": --set applies to a scenario; a study or calibration file "
                               "sets its scenario's keys with its own set = [...]");
  if (kind == FileKind::kStudy) {
    const scenario::StudySpec st = io::read_study_file(path);
    std::printf(
        "%s: valid (study of %s: %zu axes, %zu grid points x %zu seeds = %zu runs, "
        "%zu outputs)\n",
        path.c_str(), st.scenario.c_str(), st.axes.size(), st.points(), st.seeds.size(), st.runs(),
        st.outputs.size());
    return;
  }
  if (kind == FileKind::kCalibration) {
    const scenario::CalibrationSpec c = io::read_calibration_file(path);
    std::printf(
        "%s: valid (%s of %s: %zu targets, %zu free parameters, at most %lld "
        "evaluations)\n",
        path.c_str(), c.stage ? "back-analysis" : "laboratory calibration", c.scenario.file.c_str(),
        c.targets.size(), c.free.size(), static_cast<long long>(c.max_evaluations));
    return;
  }
  check_scenario(path, sets);
}

void print_summary_keys(const std::string& scenario, const std::vector<std::string>& sets) {
  const scenario::Scenario sc = io::read_scenario_file(scenario, std::nullopt, sets);
  if (sc.lab.enabled)
    throw scenario::InputError(scenario +
                               ": a [lab] scenario; its summary's macro parameters are listed in "
                               "docs/laboratory.md (a calibration's targets are checked against "
                               "its tests)");
  for (const auto& k : scenario::summary_keys(sc))
    std::printf("%-42s %s\n", k.name.c_str(),
                k.value == scenario::SummaryValue::kNumber ? "number"
                : k.value == scenario::SummaryValue::kText
                    ? "text"
                    : "object or array (a dotted path into it)");
}

}  // namespace claydem::app
