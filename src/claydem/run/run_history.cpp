#include "claydem/run/run_history.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "claydem/io/number_text.h"
#include "claydem/run/run_types.h"

namespace claydem::run {

namespace {
// Energy created beyond this fraction of the energy exchanged: a blow-up.
constexpr double kCreatedEnergyFraction = 0.25;
}  // namespace

double Balance::relative_error() const {
  return last_scale > 0.0 ? std::abs(last_error) / last_scale : 0.0;
}

void Balance::update(const step::Energies& e) {
  const double total = e.kinetic + e.strain + e.potential + e.damping + e.friction +
                       e.bond_released - e.wall_work - e.applied_work;
  if (!have_e0) {
    e0 = total;
    p0 = e.potential;
    have_e0 = true;
  }
  last_error = total - e0;
  last_scale = e.kinetic + e.strain + std::abs(e.potential - p0) + e.damping + e.friction +
               e.bond_released + std::abs(e.wall_work) + std::abs(e.applied_work);
}

void History::open(const std::string& path, const step::Simulation& sim,
                   const std::string& earlier) {
  path_ = path;
  out_.open(path, std::ios::binary);
  out_ << std::setprecision(10);
  if (earlier.empty())
    header(sim);
  else
    out_ << earlier;
}

void History::header(const step::Simulation& s) {
  out_ << "step,time_s,stage,dt_s,kinetic_J,strain_J,potential_J,damping_J,friction_J,"
          "wall_work_J,bond_strain_J,bond_released_J,energy_error_J,unbalanced_ratio,contacts,"
          "bonds_intact,broken_tensile,broken_shear";
  for (const auto& w : s.walls)
    out_ << "," << w.name << "_fx_N," << w.name << "_fy_N," << w.name << "_dx_m," << w.name
         << "_dy_m";
  for (const HistoryColumns* c : extra_) c->history_header(out_);
  out_ << "\n";
}

void History::row(const step::Simulation& s, const std::string& stage, const step::Energies& e) {
  if (!out_.is_open()) return;  // (the balance check alone: no file)
  balance.update(e);
  out_ << s.step_count << "," << s.time << "," << stage << "," << s.settings.dt << "," << e.kinetic
       << "," << e.strain << "," << e.potential << "," << e.damping << "," << e.friction << ","
       << e.wall_work << "," << e.bond_strain << "," << e.bond_released << "," << balance.last_error
       << "," << s.unbalanced_ratio() << "," << s.contacts_touching() << "," << s.bonds_intact()
       << "," << s.broken_tensile << "," << s.broken_shear;
  for (const auto& w : s.walls)
    out_ << "," << w.force.x << "," << w.force.y << "," << w.displacement.x << ","
         << w.displacement.y;
  for (const HistoryColumns* c : extra_) c->history_row(out_, s);
  out_ << "\n";
}

std::string History::after_step(StageView& v) {
  const bool row_due = v.n % every_ == 0, check_due = v.n % check_every_ == 0;
  if (row_due) row(v.sim, v.name, v.energies());
  if (check_due) check_energy(v.sim, v.energies());
  return {};
}

void History::check_energy(const step::Simulation& s, const step::Energies& e) {
  balance.update(e);
  if (!(balance.last_error > kCreatedEnergyFraction * balance.last_scale) ||
      balance.last_scale <= 0.0)
    return;
  std::ostringstream m;
  m << where_ << ": the run blew up at step " << s.step_count
    << " (energy is created: the energy balance gained " << balance.last_error << " J/m, "
    << io::human(100.0 * balance.last_error / balance.last_scale)
    << " % of the energy exchanged, with no work to account for it; kinetic energy " << e.kinetic
    << " J/m). Likely cause: the timestep " << s.settings.dt
    << " s is too large for the stiffness (stable estimate " << stable_dt_
    << " s), or a stiffness or density is mistyped (units N/m and kg/m^3).";
  throw RunError(m.str());
}

std::string History::text_so_far() {
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write " + path_ + " (disk full?)");
  std::ifstream in(path_, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void History::close(bool check) {
  out_.close();
  if (check && !out_) throw std::runtime_error("cannot write " + path_ + " (disk full?)");
}

}  // namespace claydem::run
