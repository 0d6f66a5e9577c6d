#include "claydem/field/quasi_static.h"

#include <cmath>
#include <cstdio>

#include "claydem/io/number_text.h"

namespace claydem::field {

double particles_weight(const step::Simulation& sim) {
  const auto& p = sim.particles;
  double m = 0.0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.inv_mass[i] > 0.0) m += 1.0 / p.inv_mass[i];  // cluster members have none
  for (double mc : sim.clusters.mass) m += mc;
  return m * std::hypot(sim.settings.gravity.x, sim.settings.gravity.y);
}

double walls_reaction(const step::Simulation& sim) {
  double f = 0.0;
  for (const auto& w : sim.walls) f -= w.force.y;  // the particles push the walls down
  return f;
}

QuasiStaticWatch::QuasiStaticWatch(const scenario::Scenario& sc)
    : spec_(sc.cap_cover),
      tolerance_(sc.cap_cover.quasi_static_tolerance),
      slow_down_(sc.cover.enabled ? "cover.speed_m_per_s"
                                  : "the moving walls' velocity_m_per_s in stage." +
                                        sc.cap_cover.lift_stage + "'s [[stage.wall]]") {
  for (const auto& st : sc.stages)
    if (st.name == spec_.lift_stage) every_ = st.history_every;
}

double QuasiStaticWatch::displacement(const step::Simulation& sim) const {
  return std::abs(sim.walls[spec_.plate_wall].displacement.y - y0_);
}

void QuasiStaticWatch::stage_begins(run::StageView& v) {
  if (v.name != spec_.lift_stage) return;
  moving_ = true;
  if (weight_ > 0.0) return;  // (a resumed run: read at the movement's first start)
  weight_ = particles_weight(v.sim);
  y0_ = v.sim.walls[spec_.plate_wall].displacement.y;
}

void QuasiStaticWatch::stage_ends(run::StageView& v, const run::StopReason&) {
  if (v.name == spec_.lift_stage) moving_ = false;
}

std::string QuasiStaticWatch::after_step(run::StageView& v) {
  have_last_ = false;
  if (moving_ && every_ > 0 && v.n % every_ == 0) sample(v);
  return {};
}

std::pair<double, double> QuasiStaticWatch::Readings::largest_window() const {
  double best = 0.0, at = 0.0;
  for (int64_t min_rows : {3, 1}) {
    bool any = false;
    for (size_t k = 0; k < window_rows.size(); ++k) {
      if (window_rows[k] < min_rows) continue;
      const double m = window_sum[k] / static_cast<double>(window_rows[k]);
      if (!any || m > best) best = m, at = (static_cast<double>(k) + 0.5) * kWindow_m;
      any = true;
    }
    if (any) break;
  }
  return {best, at};
}

void QuasiStaticWatch::sample(run::StageView& v) {
  if (!(weight_ > 0.0)) return;
  const step::Energies& e = v.energies();
  last_force_error_ = std::abs(walls_reaction(v.sim) - weight_) / weight_;
  last_kinetic_ratio_ = e.strain > 0.0 ? e.kinetic / e.strain : 0.0;  // (bonds' included)
  have_last_ = true;
  ++r_.rows;
  r_.force_error_sum += last_force_error_;
  r_.force_error_peak = std::max(r_.force_error_peak, last_force_error_);
  r_.kinetic_ratio_max = std::max(r_.kinetic_ratio_max, last_kinetic_ratio_);
  const auto k = static_cast<size_t>(std::max(0.0, std::floor(displacement(v.sim) / kWindow_m)));
  if (k >= r_.window_rows.size()) {
    r_.window_rows.resize(k + 1, 0);
    r_.window_sum.resize(k + 1, 0.0);
  }
  r_.window_sum[k] += last_force_error_;
  ++r_.window_rows[k];
}

void QuasiStaticWatch::history_header(std::ostream& out) const {
  out << ",reaction_error,kinetic_over_strain";
}

void QuasiStaticWatch::history_row(std::ostream& out, const step::Simulation&) const {
  if (have_last_)
    out << "," << last_force_error_ << "," << last_kinetic_ratio_;
  else
    out << ",nan,nan";  // before the movement (or a row between its readings)
}

void QuasiStaticWatch::save_state(core::ByteWriter& w) const {
  w.pod(every_);
  w.pod<uint8_t>(moving_);
  for (double d : {weight_, y0_, r_.force_error_peak, r_.force_error_sum, r_.kinetic_ratio_max})
    w.pod(d);
  w.pod(r_.rows);
  w.pod<uint64_t>(r_.window_rows.size());
  for (size_t k = 0; k < r_.window_rows.size(); ++k) {
    w.pod(r_.window_sum[k]);
    w.pod(r_.window_rows[k]);
  }
}

void QuasiStaticWatch::load_state(core::ByteReader& r, const step::Simulation& sim,
                                  const std::string&, std::string&) {
  every_ = r.pod<int64_t>();
  moving_ = r.pod<uint8_t>() != 0;
  for (double* d :
       {&weight_, &y0_, &r_.force_error_peak, &r_.force_error_sum, &r_.kinetic_ratio_max})
    *d = r.pod<double>();
  r_.rows = r.pod<int64_t>();
  const uint64_t n = r.pod<uint64_t>();
  if (n > 1000000 || r_.rows < 0 || spec_.plate_wall < 0 ||
      static_cast<size_t>(spec_.plate_wall) >= sim.walls.size())
    throw core::TruncatedError("inconsistent quasi-static state");
  r_.window_sum.resize(n);
  r_.window_rows.resize(n);
  for (size_t k = 0; k < n; ++k) {
    r_.window_sum[k] = r.pod<double>();
    r_.window_rows[k] = r.pod<int64_t>();
  }
}

void QuasiStaticWatch::finish(const step::Simulation&, run::RunEnd& end) {
  auto& s = end.summary;
  const double mean = r_.rows ? r_.force_error_sum / static_cast<double>(r_.rows) : 0.0;
  const auto [worst, at] = r_.largest_window();
  s["quasi_static_error_max"] = worst;
  s["quasi_static_error_max_at_m"] = at;
  s["quasi_static_error_peak"] = r_.force_error_peak;
  s["quasi_static_error_mean"] = mean;
  s["quasi_static_kinetic_ratio_max"] = r_.kinetic_ratio_max;
  s["quasi_static_window_m"] = kWindow_m;
  s["quasi_static_tolerance"] = tolerance_;
  s["quasi_static_rows"] = r_.rows;
  const bool within = worst <= tolerance_;
  s["quasi_static_margin"] = tolerance_ - worst;  // < 0: beyond the tolerance
  char line[400];
  std::snprintf(line, sizeof line,
                "quasi-static: the walls carry the weight within %.2f %% (the worst %.0f cm "
                "window's mean, at %.1f cm; tolerance %.2f %%%s); all rows' mean %.2f %%, "
                "largest single row %.2f %%; kinetic / strain energy at most %.3g\n",
                100.0 * worst, 100.0 * kWindow_m, 100.0 * at, 100.0 * tolerance_,
                within ? "" : ": NOT QUASI-STATIC", 100.0 * mean, 100.0 * r_.force_error_peak,
                r_.kinetic_ratio_max);
  end.report_text += line;
  if (!s.contains("warnings")) s["warnings"] = nlohmann::json::array();
  if (!within)
    s["warnings"].push_back(
        "the movement is not quasi-static: the walls' reactions depart from the weight by " +
        io::human(100.0 * worst) + " % over a " + io::human(100.0 * kWindow_m) +
        " cm window (tolerance " + io::human(100.0 * tolerance_) +
        " %, cap_cover.quasi_static_tolerance): slow the base (" + slow_down_ +
        ") or read the loads as dynamic");
}

}  // namespace claydem::field
