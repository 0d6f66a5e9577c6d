// claydem::run run checkpoints -- the payload of a stage run's checkpoint.bin
// (io/checkpoint.h wraps it with a magic, a format version and a checksum), in this order:
//   "claydem-run", the scenario (its TOML text, file name, base folder, --seed, --set
//   overrides: a resumed run parses the very same scenario), the results folder, Progress,
//   the stage records so far (JSON), history.csv so far, the model (Simulation::save_state),
//   the run parts' states (run/run_part.h: their count, then each part's name and
//   RunPart::save_state), the VTK series (VtkSeries::save_state), "end".
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "claydem/core/bytes.h"
#include "claydem/run/run_history.h"
#include "claydem/run/sanity.h"
#include "claydem/scenario/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::run {

// Where a run is.
struct Progress {
  uint64_t stage = 0;        // the current stage
  bool in_stage = false;     // its start actions (controls, timestep, bonds) are done
  int64_t step0 = 0;         // step count at the stage's start
  double t0 = 0.0;           // time at the stage's start
  int64_t bonds = 0;         // bonds installed at the stage's start
  double stage_wall = 0.0;   // wall seconds of the stage in earlier parts of the run
  int64_t total_steps = 0;   // stage steps of the finished stages
  double wall_before = 0.0;  // wall seconds of the earlier parts
  int parts = 1;             // 1 + number of resumes
  Region region{};
  Balance balance;
};
void save_progress(core::ByteWriter& w, const Progress& p);
void load_progress(core::ByteReader& r, Progress& p);

// The scenario a checkpoint carries, as it was read.
struct SavedScenario {
  std::string text, file, base_dir;
  std::optional<uint64_t> seed;
  std::vector<std::string> overrides;
};
void save_scenario(core::ByteWriter& w, const scenario::Scenario& sc);
SavedScenario load_scenario(core::ByteReader& r, uint32_t version);

// Parses a scenario again from what a checkpoint saved (io::read_scenario_text: lab/ knows
// no file format, its callers hand it the reader).
using ScenarioParser = std::function<scenario::Scenario(const SavedScenario&)>;

// The model saved in a checkpoint (io::CheckpointError when the file is damaged).
step::Simulation checkpoint_model(const std::string& checkpoint);

}  // namespace claydem::run
