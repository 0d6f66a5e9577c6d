// claydem::lab run helpers shared by the scenario runner and the laboratory: blow-up
// checks, event and particle CSV writers, number formatting.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

#include "claydem/io/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::lab {

// The model's region: bounding box of the particles at the start, grown by ten times its
// size. A particle beyond it has been thrown out of the model.
struct Region {
  double x0, y0, x1, y1;
};
Region model_region(const step::Simulation& s);

// Throws RunError (naming the step and the likely cause) when the state is no longer
// physical: non-finite values, a particle thrown out of `region`, or an overlap beyond
// half the smaller radius (springs that soft let particles pass through each other).
// energies: s.energies() where the caller has them for this step (else computed here).
void check_sane(const step::Simulation& s, const io::Scenario& sc, double stable_dt,
                const Region& region, const step::Energies* energies = nullptr);

// events.csv: every bond failure (step, time, point, particles, mode, forces).
void write_events(const step::Simulation& s, const std::string& path);
// particles_final.csv: every disc by stable id.
void write_particles(const step::Simulation& s, const std::string& path);

// The progress line of a running stage on stderr (overwritten in place), printed when a
// second has passed since `last` (updated): stage, step n, time t, particle-steps/s since
// `stage_start`, broken bonds.
void progress_line(std::chrono::steady_clock::time_point& last,
                   std::chrono::steady_clock::time_point stage_start, const std::string& stage,
                   int64_t n, double t, const step::Simulation& sim);

// Three significant digits.
std::string human(double v);

}  // namespace claydem::lab
