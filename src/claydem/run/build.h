// claydem::run::build_simulation -- turns a validated Scenario into a ready Simulation:
// materials, pair laws (series or contact stiffness, friction, bond rule and strengths,
// damping), particles, clusters, walls, gravity, skin (default 0.5 x smallest radius).
// The timestep is set per stage by the stage loop's callers (estimate or forced value).
#pragma once
#include "claydem/scenario/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::run {

// Runs the scenario's ERDF generations (progress on stderr unless quiet); an unreachable
// porosity is bad input (scenario::InputError naming the [[erdf]] entry).
step::Simulation build_simulation(const scenario::Scenario& sc, bool quiet = true);
// Sets the simulation's materials and pair laws from the scenario's (default laws, then
// the [[pair]] overrides); particles keep their masses (densities are not re-read).
void install_laws(const scenario::Scenario& sc, step::Simulation& s);
// The timestep the scenario asks for: forced value, or safety x estimate.
double scenario_timestep(const scenario::Scenario& sc, const step::Simulation& sim);

}  // namespace claydem::run
