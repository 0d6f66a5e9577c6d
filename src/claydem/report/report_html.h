// claydem::report report.html -- the report of a results folder that a person opens in a
// browser and shares: self-contained (no network; the pictures are the folder's own files,
// referenced beside it), written from the folder's files alone (summary.json, report.txt,
// scenario.toml and every PNG), so that `claydem plot DIR` writes it again the same.
//   inputs:   the scenario, its title, the seed, the overrides, claydem's version, threads,
//             wall time (what summary.json says of them);
//   results:  for a cap cover, its figures against the paper and the field (or, over a
//             settling base, against the centrifuge tests' limiting distortion), each load a
//             window's mean with its spread; the barrier's verdict with its margin;
//             for a lab series, its macro parameters; every other scalar of summary.json;
//   text:     report.txt, as the run printed it;
//   pictures: every PNG under the folder, those in sub-folders (frames/, a lab test's
//             folder) after the folder's own;
//   the scenario as run (scenario.toml: the file read, with its overrides).
// A small script checks, once the page has loaded, that every picture was drawn and no
// script failed, and says so in the element #check ("pictures drawn: N of N; script
// errors: 0"), which a headless browser's DOM dump reads (tests/integration).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace claydem::report {

// Writes `folder`/report.html from `summary` and the folder's files; returns the number
// of pictures it names. Without `nested_pictures` (a study: each run a folder of its own)
// the sub-folders' pictures are left out and their report.html files linked instead.
int write_report_html(const std::string& folder, const nlohmann::json& summary,
                      const std::string& heading = "", bool nested_pictures = true);

// "scenario.toml" for a results folder: the scenario's text, after a header naming its
// file and the overrides applied to it (--set, a study's or a calibration's).
std::string scenario_as_run(const std::string& file, const std::string& source_text,
                            const std::vector<std::string>& overrides);
// The scenario's text in a folder's "scenario.toml" (scenario_as_run's), its header left out:
// source_text, ended by a newline.
std::string scenario_text_as_run(const std::string& as_run);

}  // namespace claydem::report
