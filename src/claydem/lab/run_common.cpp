#include "claydem/lab/run_common.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "claydem/lab/runner.h"

namespace claydem::lab {

Region model_region(const step::Simulation& s) {
  Region r{1e300, 1e300, -1e300, -1e300};
  const auto& p = s.particles;
  for (size_t i = 0; i < p.size(); ++i) {
    r.x0 = std::min(r.x0, p.x[i] - p.r[i]);
    r.y0 = std::min(r.y0, p.y[i] - p.r[i]);
    r.x1 = std::max(r.x1, p.x[i] + p.r[i]);
    r.y1 = std::max(r.y1, p.y[i] + p.r[i]);
  }
  const double L = std::max(r.x1 - r.x0, r.y1 - r.y0);
  return {r.x0 - 10 * L, r.y0 - 10 * L, r.x1 + 10 * L, r.y1 + 10 * L};
}

void check_sane(const step::Simulation& s, const io::Scenario& sc, double stable_dt,
                const Region& region, const step::Energies* energies) {
  const step::Energies e = energies ? *energies : s.energies();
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
  m << sc.file << ": the run blew up at step " << s.step_count << " (" << what << "). ";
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

void write_events(const step::Simulation& s, const std::string& path) {
  std::ofstream o(path);
  o << "step,time_s,x_m,y_m,id_i,id_j,material_i,material_j,mode,fn_N,fs_N\n";
  o << std::setprecision(10);
  for (const auto& e : s.events)
    o << e.step << "," << e.time << "," << e.x << "," << e.y << "," << e.id_i << "," << e.id_j
      << "," << s.materials[e.material_i].name << "," << s.materials[e.material_j].name << ","
      << (e.mode == step::FailureMode::kTensile ? "tensile" : "shear") << "," << e.fn << "," << e.fs
      << "\n";
  o.close();  // flushes: a full disk shows here
  if (!o) throw std::runtime_error("cannot write " + path + " (disk full?)");
}

void write_particles(const step::Simulation& s, const std::string& path) {
  const auto& p = s.particles;
  std::vector<int32_t> order(p.size());
  for (size_t i = 0; i < p.size(); ++i) order[p.id[i]] = static_cast<int32_t>(i);
  std::vector<int> broken(p.size(), 0);
  for (const auto& e : s.events) {
    ++broken[e.id_i];
    ++broken[e.id_j];
  }
  std::ofstream o(path);
  o << "id,x_m,y_m,r_m,vx_m_per_s,vy_m_per_s,theta_rad,omega_rad_per_s,material,cluster,"
       "broken_bonds\n";
  o << std::setprecision(12);
  for (size_t k = 0; k < p.size(); ++k) {
    const int32_t i = order[k];
    o << k << "," << p.x[i] << "," << p.y[i] << "," << p.r[i] << "," << p.vx[i] << "," << p.vy[i]
      << "," << p.theta[i] << "," << p.omega[i] << "," << s.materials[p.material[i]].name << ","
      << p.body[i] << "," << broken[k] << "\n";
  }
  o.close();  // flushes: a full disk shows here
  if (!o) throw std::runtime_error("cannot write " + path + " (disk full?)");
}

std::string human(double v) {
  std::ostringstream s;
  s << std::setprecision(3) << v;
  return s.str();
}

void progress_line(std::chrono::steady_clock::time_point& last,
                   std::chrono::steady_clock::time_point stage_start, const std::string& stage,
                   int64_t n, double t, const step::Simulation& sim) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last <= std::chrono::seconds(1)) return;
  last = now;
  const double el = std::chrono::duration<double>(now - stage_start).count();
  std::fprintf(stderr, "\r[%s] step %lld  t = %s s  %s particle-steps/s  broken bonds %lld   ",
               stage.c_str(), static_cast<long long>(n), human(t).c_str(),
               human(static_cast<double>(n) * sim.particles.size() / el).c_str(),
               static_cast<long long>(sim.broken_tensile + sim.broken_shear));
  std::fflush(stderr);
}

}  // namespace claydem::lab
