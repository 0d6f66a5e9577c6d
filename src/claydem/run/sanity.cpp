#include "claydem/run/sanity.h"

#include <cmath>
#include <sstream>

#include "claydem/run/run_types.h"

namespace claydem::run {

Region model_region(const step::Simulation& s) {
  const core::Box r = core::bounding_box(s.particles);
  const double L = std::max(r.x1 - r.x0, r.y1 - r.y0);
  return {r.x0 - 10 * L, r.y0 - 10 * L, r.x1 + 10 * L, r.y1 + 10 * L};
}

void check_sane(const step::Simulation& s, const std::string& where, double stable_dt,
                const Region& region, const step::Energies& e) {
  std::string what;
  bool bad = !std::isfinite(e.kinetic) || !std::isfinite(e.strain);
  for (size_t i = 0; i < s.particles.size() && !bad; ++i)
    bad = !std::isfinite(s.particles.x[i]) || !std::isfinite(s.particles.y[i]);
  if (bad) what = "non-finite positions or energies";
  const auto& p = s.particles;
  // Overlaps first: a disc pushed through a soft contact or wall ends outside the model
  // too, and the overlap names the cause.
  const auto& c = s.contacts;
  bool overlap_case = false, thrown = false;
  double overlap_force = 0.0;
  for (size_t k = 0; k < c.size() && what.empty(); ++k) {
    if (!(c.flags[k] & contact::kTouching)) continue;
    const int32_t i = c.i[k], j = c.j[k];
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    // (sqrt, not hypot: a check against half a radius needs no guard against overflow,
    // and hypot made this scan of every touching contact 0.8 ms per check on the cap cover)
    const double overlap = p.r[i] + p.r[j] - std::sqrt(dx * dx + dy * dy);
    const double rmin = std::min(p.r[i], p.r[j]);
    if (overlap > 0.5 * rmin) {
      std::ostringstream m;
      m << "particles " << p.id[i] << " and " << p.id[j] << " overlap by " << 100.0 * overlap / rmin
        << "% of the smaller radius";
      what = m.str();
      overlap_case = true;
      overlap_force = c.fn[k];
    }
  }
  const auto& wc = s.wall_contacts;
  for (size_t k = 0; k < wc.size() && what.empty(); ++k) {
    if (!(wc.flags[k] & contact::kTouching)) continue;
    const int32_t i = wc.p[k];
    const core::Wall& w = s.walls[wc.w[k]];
    const double overlap = p.r[i] - contact::wall_gap(w, {p.x[i], p.y[i]}).dist;
    if (overlap > 0.5 * p.r[i]) {
      std::ostringstream m;
      m << "particle " << p.id[i] << " overlaps wall '" << w.name << "' by "
        << 100.0 * overlap / p.r[i] << "% of its radius";
      what = m.str();
      overlap_case = true;
      overlap_force = wc.fn[k];
    }
  }
  for (size_t i = 0; i < p.size() && what.empty(); ++i)
    if (p.x[i] < region.x0 || p.x[i] > region.x1 || p.y[i] < region.y0 || p.y[i] > region.y1) {
      std::ostringstream m;
      m << "particle " << p.id[i] << " was thrown out of the model, at (" << p.x[i] << ", "
        << p.y[i] << ") m with speed " << std::hypot(p.vx[i], p.vy[i]) << " m/s";
      what = m.str();
      thrown = true;
    }
  if (what.empty()) return;
  std::ostringstream m;
  m << where << ": the run blew up at step " << s.step_count << " (" << what << "). ";
  if (overlap_case && s.settings.dt <= stable_dt) {
    // a stable timestep and yet discs pass through each other: the springs are too soft
    // for the forces applied (overlap = fn / kn)
    m << "Likely cause: the contact stiffness is too low for the load applied (this contact "
         "carries "
      << overlap_force
      << " N/m; overlap = force / kn): lower the applied stress (confining pressure, "
         "platen load) or raise kn; or a stiffness or density is mistyped (units N/m and "
         "kg/m^3).";
  } else if (thrown && s.settings.dt <= stable_dt) {
    m << "Likely cause: a velocity or a force too large for the model (an initial velocity, a "
         "wall speed, a servo target), or a particle that passed through a wall; the timestep "
      << s.settings.dt << " s is within its stable estimate " << stable_dt << " s.";
  } else {
    m << "Likely cause: the timestep " << s.settings.dt
      << " s is too large for the stiffness (stable estimate " << stable_dt
      << " s), or a stiffness or density is mistyped (units N/m and kg/m^3).";
  }
  throw RunError(m.str());
}

void SanityWatch::check(StageView& v) const {
  try {
    check_sane(v.sim, where_, stable_dt_, region_, v.energies());
  } catch (const RunError& e) {
    throw RunError(std::string(e.what()) + " (in stage " + v.name + ")");
  }
}

}  // namespace claydem::run
