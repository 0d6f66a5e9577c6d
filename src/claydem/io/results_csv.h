// claydem::io result tables of a run's end state, written as CSV:
//   events.csv          every bond failure (step, time, point, particles, mode, forces)
//   particles_final.csv every disc by stable id (position, velocity, rotation, material,
//                       cluster, the number of its bonds that broke)
// Both throw std::runtime_error naming the file when it cannot be written (a full disk).
#pragma once
#include <string>

#include "claydem/step/simulation.h"

namespace claydem::io {

void write_events(const step::Simulation& s, const std::string& path);
void write_particles(const step::Simulation& s, const std::string& path);

}  // namespace claydem::io
