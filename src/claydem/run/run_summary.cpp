#include "claydem/run/run_summary.h"
#include "claydem/contact/pair_kernel.h"

#include <omp.h>

#include "claydem/core/version.h"

namespace claydem::run {

nlohmann::json run_summary(const RunFacts& f, const nlohmann::json& stages) {
  const step::Simulation& sim = f.sim;
  const step::Energies e = sim.energies();
  nlohmann::json generation = nlohmann::json::array();
  for (const auto& g : sim.generation_reports)
    generation.push_back({{"where", g.where},
                          {"material", g.material},
                          {"count", g.count},
                          {"porosity", g.porosity},
                          {"target_porosity", g.target_porosity},
                          {"d_min_m", g.d_min},
                          {"d_max_m", g.d_max},
                          {"steps", g.steps},
                          {"lowest_mu", g.lowest_mu},
                          {"wall_time_s", g.wall_seconds}});
  nlohmann::json walls = nlohmann::json::array();
  for (const auto& w : sim.walls)
    walls.push_back({{"name", w.name},
                     {"force_N", {w.force.x, w.force.y}},
                     {"displacement_m", {w.displacement.x, w.displacement.y}},
                     {"contacts", w.contacts}});
  const double wall = f.wall_seconds;
  nlohmann::json summary = {
      {"claydem_version", core::kVersion},
      {"scenario", f.sc.file},
      {"title", f.sc.title},
      {"seed", f.sc.seed},
      {"overrides", f.sc.overrides},
      {"threads", omp_get_max_threads()},
      {"vector_path", std::string(contact::vector_path())},
      {"particles", sim.particles.size()},
      {"clusters", sim.clusters.size()},
      {"steps", f.steps},
      {"simulated_time_s", sim.time},
      {"wall_time_s", wall},
      {"run_parts", f.parts},
      {"resumed_from",
       f.resumed_from.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.resumed_from)},
      {"particle_steps_per_s", wall > 0 ? f.steps * double(sim.particles.size()) / wall : 0},
      {"neighbour_rebuilds", sim.rebuilds},
      {"contacts_touching", sim.contacts_touching()},
      {"bonds_intact", sim.bonds_intact()},
      {"broken_bonds_tensile", sim.broken_tensile},
      {"broken_bonds_shear", sim.broken_shear},
      {"bonds_yielded_in_shear", sim.bonds_yielded()},
      {"energies_J",
       {{"kinetic", e.kinetic},
        {"strain", e.strain},
        {"potential", e.potential},
        {"damping_dissipated", e.damping},
        {"friction_dissipated", e.friction},
        {"wall_work", e.wall_work},
        {"applied_work", e.applied_work},
        {"bond_strain", e.bond_strain},
        {"bond_released", e.bond_released},
        {"balance_error", f.balance.last_error},
        {"balance_error_relative", f.balance.relative_error()}}},
      {"walls", walls},
      {"generation", generation},
      {"stages", stages},
      {"state_hash", std::to_string(sim.state_hash())},
      {"files", {"history.csv", "events.csv", "particles_final.csv", "checkpoint.bin"}}};
  if (f.sc.cover.enabled) {  // the cover as generated: its layers bottom-up
    const scenario::CoverSpec& c = f.sc.cover;
    nlohmann::json layers = nlohmann::json::array();
    for (const auto& l : c.layers)
      layers.push_back({{"name", l.name},
                        {"material", f.sc.materials[l.material].name},
                        {"bottom_m", l.bottom},
                        {"thickness_m", l.thickness},
                        {"particles", l.count},
                        {"bonded", l.bonded},
                        {"barrier", l.barrier}});
    const char* modes[] = {"plate", "trapdoor", "trough", "heave"};
    summary["cover"] = {{"mode", modes[static_cast<int>(c.movement)]},
                        {"width_m", c.width},
                        {"movement_width_m", c.movement_width},
                        {"movement_m", c.movement_end},
                        {"speed_m_per_s", c.speed},
                        {"surcharge_kPa", 1e-3 * c.surcharge_Pa},
                        {"layers", layers}};
    if (scenario::movement_mode(c.movement).profiled) {
      summary["cover"]["profile"] = c.profile;
      summary["cover"]["segments"] = c.segments;
    }
  }
  return summary;
}

}  // namespace claydem::run
